"""Fastest point-to-point times and tool speed bounds."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from acdm.dynamics.speed import DEFAULT_RAMP_S, fastest_time, joint_min_times
from acdm.errors import ModelError
from acdm.kinematics.limits import JointLimit
from tests.dynamics.helpers import example


def _lims(*speeds: float | None) -> list[JointLimit]:
    return [JointLimit(f"R{i}", "R", -9.0, 9.0, v, None, None, v is not None)
            for i, v in enumerate(speeds)]


def test_table1_rpm_is_in_the_limits() -> None:
    speeds = [lim.max_speed for lim in example("paper-6dof").limits]
    rpm = [35, 35, 70, 70, 80, 80]
    assert speeds == pytest.approx([r * 2 * math.pi / 60 for r in rpm], rel=1e-12)


def test_quintic_slowest_joint_decides() -> None:
    lims = _lims(1.0, 2.0, None)
    assert fastest_time(lims, [0, 0, 0], [1.0, 3.0, 5.0]) == pytest.approx(15 / 8 * 1.5)
    times = joint_min_times(lims, [0, 0, 0], [1.0, 3.0, 5.0])
    assert times.tolist() == pytest.approx([15 / 8, 15 / 8 * 1.5, 0.0])


def test_trapezoid_and_triangle() -> None:
    lims = _lims(1.0)
    a = 1.0 / DEFAULT_RAMP_S  # 2 rad/s²
    # long move: cruise, T = d/v + v/a
    assert fastest_time(lims, [0], [3.0], "trapezoidal") == pytest.approx(3.0 + 1 / a)
    # short move (d < v²/a = 0.5): triangle, T = 2·sqrt(d/a)
    assert fastest_time(lims, [0], [0.2], "trapezoidal") == pytest.approx(2 * math.sqrt(0.1))
    # a given acceleration
    assert fastest_time(lims, [0], [3.0], "trapezoidal", accel=4.0) == pytest.approx(3.25)


def test_quintic_with_acceleration_limit() -> None:
    t = fastest_time(_lims(100.0), [0], [1.0], "quintic", accel=1.0)
    assert t == pytest.approx(math.sqrt(10 / math.sqrt(3)))


def test_errors() -> None:
    with pytest.raises(ModelError, match="no moving joint"):
        fastest_time(_lims(None), [0], [1.0])
    assert fastest_time(_lims(None), [0], [0]) == 0.0
    with pytest.raises(ModelError, match="unknown profile"):
        fastest_time(_lims(1.0), [0], [1.0], "cubic")  # type: ignore[arg-type]
    with pytest.raises(ModelError, match="positive"):
        fastest_time(_lims(1.0), [0], [1.0], "trapezoidal", accel=-1.0)
    with pytest.raises(ModelError, match="finite joint values"):
        fastest_time(_lims(1.0), [0], [1.0, 2.0])


def test_robot_fastest_time_uses_rpm() -> None:
    robot = example("paper-6dof")
    q1 = np.array([1.0, 0, 0, 0, 0, 0])
    assert robot.fastest_time(np.zeros(6), q1) == pytest.approx(
        15 / 8 / (35 * 2 * math.pi / 60))


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 2**32 - 1))
def test_tool_speed_bound_holds(seed: int) -> None:
    """For random q and q̇ within the limits, the tool speed never exceeds the bound."""
    robot = example("arm-6dof")
    rng = np.random.default_rng(seed)
    q = rng.uniform(-3, 3, 6)
    vmax = np.array([lim.max_speed for lim in robot.limits])
    qd = rng.uniform(-1, 1, (50, 6)) * vmax
    qd[0] = vmax * np.sign(rng.uniform(-1, 1, 6))
    J = robot.jacob0(q)
    v = np.linalg.norm(qd @ J[:3].T, axis=1) * 1e-3    # m/s
    w = np.linalg.norm(qd @ J[3:].T, axis=1)
    bound = robot.tool_speed_bound(q)
    assert bound.linear.shape == (1,)
    assert np.all(v <= bound.linear[0] * (1 + 1e-12))
    assert np.all(w <= bound.angular[0] * (1 + 1e-12))


def test_tool_speed_bound_along_a_path_and_a_line() -> None:
    robot = example("paper-6dof")
    qs = np.random.default_rng(1).uniform(-2, 2, (7, 6))
    bound = robot.tool_speed_bound(qs)
    assert bound.linear.shape == (7,) and bound.unknown == ()
    for k in range(7):
        assert bound.linear[k] == pytest.approx(robot.tool_speed_bound(qs[k]).linear[0])
