"""Cartesian straight lines: quaternions, slerp, IK sample by sample, honest failures."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from acdm.errors import ModelError
from acdm.kinematics.transforms import rpy, trans
from acdm.motion.cartesian import (
    ctraj,
    interpolate_poses,
    matrix_to_quaternion,
    quaternion_to_matrix,
    slerp,
)
from tests.dynamics.helpers import example

angles = st.floats(-np.pi, np.pi)


@settings(max_examples=100, deadline=None)
@given(angles, angles, angles)
def test_quaternion_roundtrip(r: float, p: float, y: float) -> None:
    R = rpy(r, p, y)[:3, :3]
    q = matrix_to_quaternion(R)
    assert abs(np.linalg.norm(q) - 1) < 1e-12 and q[0] >= 0
    assert np.allclose(quaternion_to_matrix(q), R, atol=1e-12)


@settings(max_examples=50, deadline=None)
@given(angles, angles, angles, angles, angles, angles)
def test_slerp_constant_rate(a: float, b: float, c: float, d: float, e: float, f: float) -> None:
    R0, R1 = rpy(a, b, c)[:3, :3], rpy(d, e, f)[:3, :3]
    s = np.linspace(0, 1, 11)
    Rs = slerp(R0, R1, s)
    assert np.allclose(Rs[0], R0, atol=1e-9) and np.allclose(Rs[-1], R1, atol=1e-9)
    steps = [np.arccos(np.clip((np.trace(Rs[k].T @ Rs[k + 1]) - 1) / 2, -1, 1))
             for k in range(10)]
    assert np.ptp(steps) < 1e-6  # equal angle per step
    assert max(steps) * 10 <= np.pi + 1e-6  # the shorter way


def test_interpolated_positions_on_the_line() -> None:
    T0, T1 = trans(100, 0, 50), trans(300, -200, 50) @ rpy(0, 0, 1.0)
    P = interpolate_poses(T0, T1, np.linspace(0, 1, 5))
    assert np.allclose(P[:, :3, 3], np.linspace(T0[:3, 3], T1[:3, 3], 5))
    with pytest.raises(ModelError, match="rigid transform"):
        interpolate_poses(np.eye(3), T1, [0.5])


def test_paper_robot_line_within_speed_limits() -> None:
    robot = example("paper-6dof")
    q0 = np.array([0, 0.3, 0.4, 0, 0.5, 0.0])
    q1 = np.array([0.6, 0.6, 0.2, 0.3, 0.2, 0.4])
    path = robot.ctraj(robot.fkine(q0), robot.fkine(q1), q0, rate=60)
    assert path.ok and path.failed_at is None and path.failed_time is None
    tr = path.trajectory
    assert len(tr) == len(path.targets)
    reached = robot.fkine(tr.q)
    assert np.abs(reached[:, :3, 3] - path.targets[:, :3, 3]).max() < 1e-5  # mm
    assert np.abs(reached[:, :3, :3] - path.targets[:, :3, :3]).max() < 1e-7
    line = path.targets[:, :3, 3]
    direction = (line[-1] - line[0]) / np.linalg.norm(line[-1] - line[0])
    off = (line - line[0]) - np.outer((line - line[0]) @ direction, direction)
    assert np.abs(off).max() < 1e-9
    ratio = np.abs(tr.qd) / np.array([lim.max_speed for lim in robot.limits])
    assert 0.95 <= ratio.max() <= 1.0  # timed so the fastest joint is near its limit
    assert np.allclose(tr.q[0], q0, atol=1e-6)


@dataclass(frozen=True)
class _Outcome:
    q: np.ndarray
    success: bool
    reason: str


def test_first_failing_sample_is_reported() -> None:
    """A fake IK that solves targets with x ≤ 250: the path stops at the first x > 250."""
    def solve(T: np.ndarray, q: np.ndarray) -> _Outcome:
        ok = T[0, 3] <= 250
        return _Outcome(np.array([T[0, 3]]), bool(ok), "" if ok else "out of reach")

    limits = example("scara-4dof").limits[:1]
    path = ctraj(solve, limits, trans(0, 0, 0), trans(500, 0, 0), [0.0], rate=100,
                 duration=1.0)
    xs = path.targets[:, 0, 3]
    first = int(np.argmax(xs > 250))
    assert not path.ok and path.failed_at == first and path.reason == "out of reach"
    assert len(path.trajectory) == first
    assert path.failed_time == pytest.approx(path.times[first])
    np.testing.assert_allclose(path.trajectory.q[:, 0], xs[:first])


def test_out_of_reach_with_real_ik() -> None:
    robot = example("paper-6dof")
    q0 = np.array([0, 0.3, 0.4, 0, 0.5, 0.0])
    T0 = robot.fkine(q0)
    far = T0.copy()
    far[:3, 3] = T0[:3, 3] + np.array([3000.0, 0, 0])  # well beyond the ~1.4 m reach
    path = robot.ctraj(T0, far, q0, rate=20, duration=1.0)
    assert not path.ok and path.failed_at is not None and 0 < path.failed_at < len(path.targets)
    reach = np.linalg.norm(path.targets[path.failed_at, :3, 3] - [0, 0, 420])
    assert reach > 600  # it failed out in the open, not at the start


def test_seed_shape_checked() -> None:
    robot = example("paper-6dof")
    with pytest.raises(ModelError, match="seed"):
        robot.ctraj(np.eye(4), np.eye(4), [0.0])
