"""Time-optimal timing (toppra) of joint paths: every sample within the joint speed,
acceleration and torque limits (torques by acdm's RNEA, recomputed here), on the time
grid, at rest at the goals, not slower than a conservative trapezoid."""

from __future__ import annotations

import itertools
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import acdm
from acdm.dynamics import rne
from acdm.errors import ModelError
from acdm.motion.drives import drives_of
from acdm.motion.limits import MotionLimits, check_motion
from acdm.motion.timing import TimingError, time_parameterise

ROOT = Path(__file__).resolve().parents[2]
ROBOT = acdm.load(ROOT / "examples" / "improv-6dof.yaml")
BODIES = ROBOT.bodies
DRIVES = drives_of(ROBOT.description)
LIMITS = MotionLimits.from_joint_limits(ROBOT.limits, acceleration=DRIVES.max_acceleration)
DT = 0.01
PATH = np.array([[0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
                 [1.0, 0.5, -0.5, 1.0, 0.3, 0.2],
                 [1.5, 1.0, 0.2, 0.0, -0.3, 0.8]])


def tau(q: np.ndarray, dq: np.ndarray, ddq: np.ndarray) -> np.ndarray:
    return np.asarray(rne(BODIES, q, dq, ddq))


def trapezoid_time(waypoints: np.ndarray, limits: MotionLimits) -> float:
    """Stop at every waypoint; along each straight piece ``q = a + s·(b − a)`` a
    trapezoid (or triangle) in ``s`` whose speed and acceleration are the largest every
    joint allows — all joints synchronised, which is the fastest motion along a line."""
    total = 0.0
    for a, b in itertools.pairwise(waypoints):
        d = np.abs(b - a)
        moving = d > 0
        v = float(np.min(limits.velocity[moving] / d[moving]))
        acc = float(np.min(limits.acceleration[moving] / d[moving]))
        total += 1 / v + v / acc if v * v / acc <= 1 else 2 * np.sqrt(1 / acc)
    return total


def assert_within(tr, limits: MotionLimits) -> None:  # type: ignore[no-untyped-def]
    """Every sample, torques recomputed by the robot's own RNEA."""
    torques = ROBOT.rne(tr.q, tr.dq, tr.ddq)
    assert np.allclose(torques, tr.tau)
    assert np.all(np.abs(tr.dq) <= limits.velocity * (1 + 1e-9))
    assert np.all(np.abs(tr.ddq) <= limits.acceleration * (1 + 1e-9))
    assert np.all(np.abs(torques) <= limits.torque * (1 + 1e-9))
    assert np.all(tr.q >= limits.lower) and np.all(tr.q <= limits.upper)
    assert np.allclose(np.diff(tr.t), tr.dt) and tr.t[0] == 0.0


def test_corners_within_every_limit_and_no_slower_than_a_trapezoid() -> None:
    tr = time_parameterise([PATH], LIMITS, DT, tau=tau)
    assert_within(tr, LIMITS)
    assert tr.segments[0].path == "corners" and tr.segments[0].pieces == 2
    assert np.allclose(tr.q[0], PATH[0]) and np.allclose(tr.q[-1], PATH[-1])
    assert np.allclose(tr.dq[[0, -1]], 0.0)
    # the corner is a sample at rest
    corner = np.flatnonzero(np.all(np.isclose(tr.q, PATH[1], atol=1e-12), axis=1))
    assert corner.size and np.allclose(tr.dq[corner], 0.0)
    assert tr.duration <= trapezoid_time(PATH, LIMITS) + 2 * DT
    assert tr.check.ok and tr.check.ratios["dq"] > 0.95   # time-optimal: at a limit


def test_samples_are_one_motion() -> None:
    """Speeds are the derivative of the positions, accelerations that of the speeds."""
    tr = time_parameterise([PATH], LIMITS, DT, tau=tau, is_free=lambda q: True)
    assert tr.segments[0].path == "spline"
    fd = np.gradient(tr.q, DT, axis=0)
    assert np.max(np.abs(fd - tr.dq)[1:-1]) < 0.03 * LIMITS.velocity.max()
    position = tr.q[0] + np.cumsum((tr.dq[1:] + tr.dq[:-1]) / 2 * DT, axis=0)
    assert np.allclose(position[-1], tr.q[-1], atol=5e-3)


def test_torque_limits_bind() -> None:
    """With torque limits below what the fastest motion needs (70 % of its peak torques,
    above what holding the arm needs), the motion is slower and still within them at
    every sample."""
    fast = time_parameterise([PATH[:2]], LIMITS, DT, tau=tau)
    line = np.linspace(PATH[0], PATH[1], 50)
    static = np.abs(tau(line, np.zeros_like(line), np.zeros_like(line))).max(axis=0)
    peak = np.abs(fast.tau).max(axis=0)
    weak = MotionLimits(LIMITS.lower, LIMITS.upper, LIMITS.velocity, LIMITS.acceleration,
                        np.maximum(0.7 * peak, 1.1 * static + 0.01))
    assert np.any(peak > weak.torque)
    slow = time_parameterise([PATH[:2]], weak, DT, tau=tau)
    assert_within(slow, weak)
    assert slow.check.ratios["tau"] > 0.9
    assert slow.duration > fast.duration


def test_goals_in_order_with_pauses() -> None:
    back = PATH[::-1]
    tr = time_parameterise([PATH[:2], PATH[1:], back], LIMITS, DT, tau=tau, pauses=0.25)
    assert_within(tr, LIMITS)
    assert len(tr.segments) == 3
    for seg, goal in zip(tr.segments, (PATH[1], PATH[2], PATH[0]), strict=True):
        assert np.allclose(tr.q[seg.end], goal) and np.allclose(tr.dq[seg.end], 0.0)
        held = tr.q[seg.end:seg.end + 26]
        # exactly at rest, as Timor's Pause goal checks (q equal, dq and ddq all zero)
        assert np.array_equal(held, np.repeat(held[:1], 26, axis=0))
        assert not tr.dq[seg.end:seg.end + 26].any() and not tr.ddq[seg.end:seg.end + 26].any()
        assert np.allclose(held[0], goal, rtol=0, atol=1e-12)
    times = tr.goal_times
    assert times[0] < times[1] < times[2] == pytest.approx(tr.duration - 0.25)
    assert all(abs(t / DT - round(t / DT)) < 1e-9 for t in times)


def test_spline_that_leaves_the_free_space_falls_back_to_corners() -> None:
    """``is_free`` that only allows the straight lines between waypoints: the spline is
    refused (also when densified), the motion stops at the corner instead."""
    def on_lines(q: np.ndarray) -> bool:
        for a, b in itertools.pairwise(PATH):
            s = np.clip(np.dot(q - a, b - a) / np.dot(b - a, b - a), 0, 1)
            if np.linalg.norm(q - (a + s * (b - a))) < 1e-9:
                return True
        return False

    tr = time_parameterise([PATH], LIMITS, DT, is_free=on_lines)
    assert tr.segments[0].path == "corners" and tr.tau is None
    assert all(on_lines(q) for q in tr.q[::7])


def test_gravity_beyond_the_torque_limits_is_a_clear_failure() -> None:
    weak = LIMITS.scaled(torque=0.01)
    with pytest.raises(TimingError, match="no motion within the limits"):
        time_parameterise([[[0.0, 1.2, 0, 0, 0, 0], [0.5, 1.2, 0, 0, 0, 0]]], weak, DT,
                          tau=tau)


def test_bad_arguments() -> None:
    with pytest.raises(ModelError, match="dt must be a positive"):
        time_parameterise([PATH], LIMITS, 0.0)
    with pytest.raises(ModelError, match="segment 1 starts at"):
        time_parameterise([PATH[:2], PATH[:2]], LIMITS, DT)
    with pytest.raises(ModelError, match="segment 0 must be K >= 2 rows of 6"):
        time_parameterise([PATH[:, :3]], LIMITS, DT)
    with pytest.raises(ModelError, match="pauses must be"):
        time_parameterise([PATH], LIMITS, DT, pauses=-1.0)
    with pytest.raises(ModelError, match="lower < upper"):
        MotionLimits.of([0.0], [0.0])
    with pytest.raises(ModelError, match="velocity limits must be positive"):
        MotionLimits.of([0.0], [1.0], velocity=[0.0])


def test_check_motion_reports_the_worst_sample() -> None:
    limits = MotionLimits.of([-1, -1], [1, 1], velocity=[1, 2], torque=[10, 10])
    check = check_motion(limits, [[0, 0], [0, 0]], [[0.5, 1.0], [0.2, 3.0]],
                         [[0, 0], [0, 0]], [[1, 1], [9, 2]])
    assert (check.kind, check.sample, check.joint) == ("dq", 1, 1)
    assert check.worst == 1.5 and not check.ok
    assert check.ratios["tau"] == 0.9 and check.ratios["ddq"] == 0.0


def test_drive_torques_within_the_limits() -> None:
    """With ``drives``, the limits hold for the drive torques (rotor inertia and
    friction added: what Timor checks). Here a motion timed on the link-side torques
    would need more than the drives have; the motion timed with them does not."""
    weak = LIMITS.scaled(torque=0.36)
    link_only = time_parameterise([PATH[:2]], weak, DT, tau=tau)
    needed = DRIVES.torques(link_only.tau, link_only.dq, link_only.ddq)
    assert np.any(np.abs(needed) > weak.torque)
    tr = time_parameterise([PATH[:2]], weak, DT, tau=tau, drives=DRIVES)
    drive = DRIVES.torques(ROBOT.rne(tr.q, tr.dq, tr.ddq), tr.dq, tr.ddq)
    assert np.allclose(drive, tr.tau_drive)
    assert np.all(np.abs(drive) <= weak.torque * (1 + 1e-9))
    assert tr.check.ratios["tau"] > 0.9
    assert tr.duration > link_only.duration
    with pytest.raises(ModelError, match="drives= needs"):
        time_parameterise([PATH[:2]], weak, DT, drives=DRIVES)


def test_spline_checked_by_segment_free() -> None:
    """With ``segment_free``, the spline's chords are checked by it: refused -> corners."""
    chords: list[float] = []

    def refuse(a: np.ndarray, b: np.ndarray) -> bool:
        chords.append(float(np.abs(b - a).max()))
        return False

    tr = time_parameterise([PATH], LIMITS, DT, is_free=lambda q: True, segment_free=refuse,
                           max_step=0.05)
    assert tr.segments[0].path == "corners" and chords and max(chords) <= 0.05
    ok = time_parameterise([PATH], LIMITS, DT, is_free=lambda q: True,
                           segment_free=lambda a, b: True)
    assert ok.segments[0].path == "spline"


@settings(max_examples=20)
@given(st.lists(st.floats(-2.5, 2.5), min_size=4, max_size=4),
       st.lists(st.floats(-2.5, 2.5), min_size=4, max_size=4),
       st.floats(0.2, 3.0), st.floats(0.5, 10.0), st.sampled_from([0.004, 0.01, 0.05]))
def test_straight_moves_within_limits(a: list[float], b: list[float], v: float, acc: float,
                                      dt: float) -> None:
    """Any straight move of a 2-joint toy: on the grid, within the limits at every
    sample, from rest to rest, and within 1 % (plus one step) of the fastest motion along
    a line, the synchronised trapezoid (toppra's grid costs a few tenths of a percent)."""
    qa, qb = np.array(a[:2]), np.array(b[:2])
    if np.abs(qb - qa).max() < 1e-3:
        return
    limits = MotionLimits.of([-3, -3], [3, 3], velocity=[v, 2 * v], acceleration=[acc, acc])
    tr = time_parameterise([np.stack([qa, qb])], limits, dt)
    assert tr.check.ok
    assert np.all(np.abs(tr.dq) <= limits.velocity * (1 + 1e-9))
    assert np.all(np.abs(tr.ddq) <= limits.acceleration * (1 + 1e-9))
    assert np.allclose(tr.q[[0, -1]], [qa, qb], rtol=0, atol=1e-12)
    assert not tr.dq[[0, -1]].any()
    assert tr.duration <= 1.01 * trapezoid_time(np.stack([qa, qb]), limits) + dt


def test_a_piece_over_a_limit_is_timed_again(monkeypatch: pytest.MonkeyPatch) -> None:
    """toppra's samples come within 0.5 % of the speed limit; demanding 0.5 % of margin
    makes every piece go over once, and the retry lowers the limit by the excess."""
    import acdm.motion.timing as timing

    monkeypatch.setattr(timing, "RTOL", -0.005)
    tr = time_parameterise([PATH], LIMITS, DT)
    assert all(seg.retries >= 1 for seg in tr.segments)
    assert tr.check.ratios["dq"] <= 0.995 and tr.check.ratios["ddq"] <= 0.995
    monkeypatch.setattr(timing, "RETRIES", 0)
    with pytest.raises(TimingError, match="after 0 retries"):
        time_parameterise([PATH], LIMITS, DT)


def test_joints_without_speed_or_acceleration_limits() -> None:
    limits = MotionLimits.of([-1, -1], [1, 1], velocity=[1.0, np.inf])
    with pytest.raises(ModelError, match=r"joint\(s\) \[1\] have neither"):
        time_parameterise([[[0, 0], [0.5, 0.5]]], limits, DT)


def test_spline_leaving_the_joint_range_is_refused() -> None:
    """The spline through these waypoints overshoots joint 0's upper limit (to about
    1.065 > 1): the motion takes the corners and stays in range."""
    waypoints = np.array([[0.0, 0.0], [0.99, 0.1], [0.0, 1.5]])
    limits = MotionLimits.of([-1, -1], [1, 2], velocity=[1, 1], acceleration=[2, 2])
    tr = time_parameterise([waypoints], limits, DT, is_free=lambda q: True)
    assert tr.segments[0].path == "corners"
    assert tr.q[:, 0].max() == pytest.approx(0.99)
