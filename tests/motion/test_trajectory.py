"""Joint-space profiles: boundary conditions, speed and acceleration limits, timing."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from acdm.dynamics.speed import accel_limits
from acdm.errors import ModelError
from acdm.motion.trajectory import jtraj, quintic, sample_times, trapezoid
from tests.dynamics.helpers import example

ROBOT = example("paper-6dof")
VMAX = np.array([lim.max_speed for lim in ROBOT.limits])
goals = st.lists(st.floats(-3, 3), min_size=6, max_size=6).map(np.array)


def _derivative_consistent(tr, atol: float) -> None:  # type: ignore[no-untyped-def]
    """q̇ is the time derivative of q (trapezoid rule between samples, within its
    error bound ``atol`` per step)."""
    dt = np.diff(tr.t)[:, None]
    assert np.all(np.abs(np.diff(tr.q, axis=0) - (tr.qd[1:] + tr.qd[:-1]) / 2 * dt) <= atol)


@settings(max_examples=40, deadline=None)
@given(goals, goals)
def test_quintic(q0: np.ndarray, q1: np.ndarray) -> None:
    tr = ROBOT.jtraj(q0, q1, rate=400)
    assert np.array_equal(tr.q[0], q0) and np.allclose(tr.q[-1], q1, atol=1e-12)
    assert np.all(tr.qd[[0, -1]] == 0) and np.all(tr.qdd[[0, -1]] == 0)
    ratio = np.abs(tr.qd) / VMAX
    assert ratio.max() <= 1 + 1e-12
    if np.any(np.abs(q1 - q0) >= np.finfo(np.float64).tiny):  # a subnormal move is none
        # the slowest joint reaches its limit: the peak at T/2 is at most half a sample
        # spacing e = 1/(2(N−1)) (in τ) from a sample, where ṡ ≥ (15/8)(1 − 8e²)
        assert ratio.max() >= 1 - 2 / (len(tr) - 1) ** 2 - 1e-12
        assert tr.duration == pytest.approx(ROBOT.fastest_time(q0, q1))
    # monotone: every joint stays between its end points, so inside its range
    lo, hi = np.minimum(q0, q1), np.maximum(q0, q1)
    assert np.all(tr.q >= lo - 1e-12) and np.all(tr.q <= hi + 1e-12)
    dt = np.diff(tr.t).max(initial=0.0)
    assert dt <= 1 / 400 + 1e-12
    if len(tr) > 1:  # trapezoid rule error ≤ dt³/12·max|q⁽³⁾|, |q⁽³⁾| ≤ 60·|Δq|/T³
        _derivative_consistent(tr, 1e-12 + 6 * (dt / tr.duration) ** 3 * np.abs(q1 - q0).max())
        assert np.allclose(np.gradient(tr.qd, tr.t, axis=0), tr.qdd,
                           atol=1e-12 + 60 * (dt / tr.duration) * np.abs(q1 - q0).max()
                           / tr.duration**2)


@settings(max_examples=40, deadline=None)
@given(goals, goals, st.one_of(st.none(), st.floats(0.5, 20)))
def test_trapezoidal(q0: np.ndarray, q1: np.ndarray, accel: float | None) -> None:
    tr = ROBOT.jtraj(q0, q1, profile="trapezoidal", rate=400, accel=accel)
    amax = accel_limits(ROBOT.limits, accel)
    assert np.array_equal(tr.q[0], q0) and np.allclose(tr.q[-1], q1, atol=1e-12)
    assert np.all(np.abs(tr.qd[[0, -1]]) <= 1e-12)
    assert np.all(np.abs(tr.qd) <= VMAX * (1 + 1e-9))
    assert np.all(np.abs(tr.qdd) <= amax * (1 + 1e-9))
    lo, hi = np.minimum(q0, q1), np.maximum(q0, q1)
    assert np.all(tr.q >= lo - 1e-9) and np.all(tr.q <= hi + 1e-9)
    if np.any(np.abs(q1 - q0) >= np.finfo(np.float64).tiny):  # a subnormal move is none
        assert tr.duration == pytest.approx(ROBOT.fastest_time(q0, q1, "trapezoidal", accel))
        dt = np.diff(tr.t).max()  # q̇ piecewise linear: exact but where q̈ jumps
        _derivative_consistent(tr, 1e-12 + dt**2 * np.abs(tr.qdd).max() / 2)


def test_slower_joints_are_slowed_to_the_same_duration() -> None:
    q0, q1 = np.zeros(6), np.array([1.0, 0.1, 0.0, 0.0, 0.0, 0.0])
    tr = ROBOT.jtraj(q0, q1, profile="trapezoidal")
    assert tr.qd[:, 2:].max() == 0
    assert np.abs(tr.qd[:, 1]).max() < np.abs(tr.qd[:, 0]).max()
    assert np.allclose(tr.q[-1], q1)


def test_given_duration_too_short_exceeds_speed() -> None:
    q0, q1 = np.zeros(6), np.ones(6)
    fast = ROBOT.fastest_time(q0, q1)
    tr = ROBOT.jtraj(q0, q1, duration=fast / 2)
    assert tr.duration == fast / 2
    assert (np.abs(tr.qd) / VMAX).max() > 1.9


def test_zero_move_and_errors() -> None:
    tr = ROBOT.jtraj(np.ones(6), np.ones(6))
    assert len(tr) == 1 and tr.duration == 0
    with pytest.raises(ModelError, match="sample rate"):
        ROBOT.jtraj(np.zeros(6), np.ones(6), rate=0)
    with pytest.raises(ModelError, match="sample rate"):
        sample_times(1.0, float("nan"))
    with pytest.raises(ModelError, match="more than"):
        ROBOT.jtraj(np.zeros(6), np.ones(6), rate=1e9)
    with pytest.raises(ModelError, match="positive duration"):
        ROBOT.jtraj(np.zeros(6), np.ones(6), duration=0)
    with pytest.raises(ModelError, match="unknown profile"):
        ROBOT.jtraj(np.zeros(6), np.ones(6), profile="cubic")  # type: ignore[arg-type]
    with pytest.raises(ModelError, match="finite joint values"):
        ROBOT.jtraj(np.zeros(5), np.ones(6))


def test_unit_profiles() -> None:
    t = np.linspace(0, 2, 2001)
    s, sd, sdd = quintic(t, 2.0)
    assert s[0] == 0 and s[-1] == 1 and sd.max() == pytest.approx(15 / 16)
    assert np.allclose(np.gradient(s, t), sd, atol=1e-5)
    assert np.allclose(np.gradient(sd, t, edge_order=2), sdd, atol=1e-5)
    x, v, a = trapezoid(t, -3.0, 2.0, 0.5)
    assert x[-1] == -3.0 and v.min() == pytest.approx(-3.0 / 1.5) and a.max() == pytest.approx(4.0)


def test_displacement_joint_units() -> None:
    """D joints: lengths in mm, the speed limit in mm/s (0.5 m/s = 500 mm/s)."""
    scara = example("scara-4dof")
    vmax = [lim.max_speed for lim in scara.limits]
    assert vmax[2] == pytest.approx(500.0)
    tr = scara.jtraj([0, 0, 0, 0], [0.1, 0.1, 150.0, 0.1])
    assert np.abs(tr.qd[:, 2]).max() == pytest.approx(500.0, rel=1e-3)
    assert tr.duration == pytest.approx(15 / 8 * 150 / 500)


def test_jtraj_function_directly() -> None:
    tr = jtraj(ROBOT.limits, np.zeros(6), np.full(6, 0.5), rate=50, duration=2.0)
    assert tr.duration == 2.0 and len(tr) == 101


@pytest.mark.parametrize("profile", ["quintic", "trapezoidal"])
def test_a_subnormal_move_is_no_move(profile: str) -> None:
    """A joint move below the smallest normal float (2.2e-308) has too few significant
    bits to time; it does not move (it used to give 0-s times or 4 % too much
    acceleration from rounding)."""
    q1 = np.array([0.0, 0.0, 0.0, 0.0, 0.0, 5e-324])
    tr = ROBOT.jtraj(np.zeros(6), q1, profile=profile, accel=1.125)
    assert tr.duration == 0.0 and len(tr) == 1
    assert ROBOT.fastest_time(np.zeros(6), q1, profile) == 0.0
