"""Static gravity torques: closed forms, pinocchio, and the point Jacobians."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import acdm
from acdm.dynamics import GRAVITY, Payload
from acdm.errors import ModelError
from acdm.kinematics.jacobian import point_jacobian
from tests.dynamics.helpers import SERIAL, assert_relative, example, horizontal_arm

G = -GRAVITY[2]
M2 = 8.5  # Type 2


@settings(max_examples=50, deadline=None)
@given(st.floats(-np.pi, np.pi), st.floats(-np.pi, np.pi), st.floats(0, 50))
def test_two_link_arm_closed_form(q1: float, q2: float, mass: float) -> None:
    """τ1 = g·(m2·L1·cos q1 + m·(L1·cos q1 + L2·cos(q1 + q2))), τ2 = g·m·L2·cos(q1 + q2):
    R1's mass is on axis 1 and R2's on axis 2 (explicit D-H bodies sit at frame i)."""
    robot = horizontal_arm()
    L1, L2 = 0.4, 0.3
    tau = robot.gravload([q1, q2], payload=Payload(mass))
    c1, c12 = np.cos(q1), np.cos(q1 + q2)
    expected = [G * (M2 * L1 * c1 + mass * (L1 * c1 + L2 * c12)), G * mass * L2 * c12]
    assert_relative(tau, np.array(expected), 1e-12)


def test_payload_centre_in_tool_frame() -> None:
    """A payload 100 mm further along tool x is the same as a 100 mm longer tool."""
    short, long = horizontal_arm(300.0), horizontal_arm(400.0)
    q = [0.3, -0.7]
    a = short.gravload(q, payload=Payload(7.0, (100, 0, 0)))
    b = long.gravload(q, payload=Payload(7.0))
    assert_relative(a, b, 1e-12)


def test_displacement_joint_carries_the_weight_above() -> None:
    """SCARA: the vertical D3 holds D3's own module and R4 (and the payload): F = m·g."""
    robot = example("scara-4dof")
    q = [0.4, -1.1, 75.0, 0.3]
    tau = robot.gravload(q, payload=Payload(2.0))
    assert abs(abs(tau[2]) - G * (3.5 + 5.5 + 2.0)) <= 1e-9 * G * 11
    assert abs(tau[0]) < 1e-9 and abs(tau[1]) < 1e-9  # vertical axes: no gravity torque


def test_gravity_scales_linearly_and_flips() -> None:
    robot = example("arm-6dof")
    q = np.random.default_rng(3).uniform(-2, 2, (5, 6))
    a = robot.gravload(q)
    assert_relative(robot.gravload(q, gravity=(0, 0, -2 * G)), 2 * a, 1e-12)
    assert_relative(robot.gravload(q, gravity=(0, 0, G)), -a, 1e-12)
    assert np.all(robot.gravload(q, gravity=(0, 0, 0)) == 0)


@pytest.mark.parametrize("name", [*SERIAL, "torso-two-arms"])
def test_against_point_jacobians(name: str) -> None:
    """τ = −Σ_b J_b(c_b)ᵀ m_b g with J_b from kinematics.jacobian.point_jacobian, each
    body placed by the documented rule (not by acdm.dynamics)."""
    robot = example(name)
    unit = robot.units.length
    metres = {"mm": 1e-3, "cm": 1e-2, "m": 1.0}[unit]
    by_name = {inst.name: inst for inst in robot.instances}
    q = np.random.default_rng(5).uniform(-2, 2, (4, robot.dof))
    for j, lim in enumerate(robot.limits):
        if lim.kind == "D":
            q[:, j] = np.clip(q[:, j] * 50 + 70, lim.lower, lim.upper)
    g = np.array(GRAVITY)
    expected = np.zeros_like(q)
    for index, seg in enumerate(robot.model.segments):
        inst = by_name[seg.instance]
        mt = inst.module_type
        if mt is None:
            continue
        if inst.dh is not None:
            step, point = 1, np.zeros(3)
        else:
            step = seg.lead + (1 if seg.joint is not None else 0)
            point = np.array(mt.in_length_unit(unit).mass.com)
        J = point_jacobian(robot.model, q, index, step, point) * metres  # m per unit of q
        expected += -np.einsum("nij,i->nj", J, mt.mass.mass_kg * g)
    scale = np.array([1.0 if lim.kind == "R" else metres for lim in robot.limits])
    assert_relative(robot.gravload(q), expected / scale, 1e-12)


def test_batch_matches_single_poses() -> None:
    robot = example("paper-6dof")
    q = np.random.default_rng(7).uniform(-3, 3, (6, 6))
    batch = robot.gravload(q, payload=Payload(3.0, (0, 0, 40)))
    for k in range(6):
        np.testing.assert_array_equal(batch[k].shape, (6,))
        assert_relative(robot.gravload(q[k], payload=Payload(3.0, (0, 0, 40))), batch[k], 1e-14)


def test_tree_payload_needs_an_end_effector() -> None:
    robot = example("torso-two-arms")
    q = np.zeros(robot.dof)
    with pytest.raises(ModelError, match="end effector"):
        robot.gravload(q, payload=Payload(1.0))
    left = robot.gravload(q, payload=Payload(1.0, end_effector="R4"))
    right = robot.gravload(q, payload=Payload(1.0, end_effector="R7"))
    base = robot.gravload(q)
    arm_r4 = list(robot.model.joints("R4"))
    arm_r7 = [j for j in robot.model.joints("R7") if j not in arm_r4]
    np.testing.assert_array_equal(left[arm_r7], base[arm_r7])   # the other arm is unaffected
    np.testing.assert_array_equal(right[[1, 2, 3]], base[[1, 2, 3]])
    both = robot.gravload(q, payload=[Payload(1.0, end_effector="R4"),
                                      Payload(1.0, end_effector="R7")])
    assert_relative(both, left + right - base, 1e-12)


def test_instances_without_type_have_no_mass() -> None:
    robot = acdm.load({"name": "bare", "expression": "R1 · R2",
                       "base": {"rpy": ["pi/2", 0, 0]},
                       "modules": {"R1": {"kind": "R", "dh": {"alpha": 0, "a": 0, "d": 0,
                                                              "theta": 0}},
                                   "R2": {"kind": "R", "dh": {"alpha": 0, "a": 400, "d": 0,
                                                              "theta": 0}}}})
    assert robot.bodies.bodies == ()
    assert np.all(robot.gravload([0.2, 0.3]) == 0)
    tau = robot.gravload([0.0, 0.0], payload=Payload(1.0))
    assert_relative(tau, np.array([G * 0.4, 0.0]), 1e-12)


def test_bad_inputs() -> None:
    robot = example("paper-6dof")
    with pytest.raises(ModelError, match="6 joint values"):
        robot.gravload([0.0, 1.0])
    with pytest.raises(ModelError, match="gravity"):
        robot.gravload(np.zeros(6), gravity=(0, 0))
    with pytest.raises(ModelError, match="payload mass"):
        Payload(float("nan"))
    with pytest.raises(ModelError, match="payload centre"):
        Payload(1.0, (0, 0))  # type: ignore[arg-type]
