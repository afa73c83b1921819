"""Statics and inverse dynamics of closed chains: against virtual work (τ = −Jᵀ F) and
against MuJoCo on the exported MJCF.

MuJoCo's side: the model acdm exports (spanning tree, a weld per cut loop), a payload
body added by hand where acdm puts the payload; ``mj_rne`` gives the tree's
generalized forces ``M(q) q̈ + c(q, q̇)`` (gravity included) and ``mj_forward`` the
Jacobian of the equality constraints ``J_eq``. The actuator forces are then those whose
difference with the tree's forces does no work on the motions ``J_eq`` allows (the
null space of MuJoCo's ``J_eq``): the constrained inverse dynamics with MuJoCo's
dynamics and MuJoCo's constraint Jacobian, acdm supplying only the motion.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from typing import Any

import numpy as np
import pytest

from acdm.dynamics.bodies import GRAVITY
from acdm.kinematics.model import length_factor
from acdm.parallel.dynamics import ClosedDynamics, bias_acceleration
from acdm.parallel.spanning import spanning_tree
from acdm.robots.closed import ParallelRobot
from tests.parallel.helpers import leg_lengths, make, pose, raw, robot, rpy_matrix

mujoco = pytest.importorskip("mujoco")


def _typed(name: str, types: dict[str, dict[str, Any]]) -> ParallelRobot:
    """An example with every instance given a catalog type (its mass) as well."""
    data = raw(name)
    modules = {}
    for inst, binding in data["modules"].items():
        modules[inst] = {**binding, **types[inst[0]]}
    return make({**data, "name": f"{name}-massive", "modules": modules})


def _stewart() -> ParallelRobot:
    return _typed("stewart-6ups", {"R": {"type": "Type3"}, "L": {"type": "Link100"},
                                   "D": {"type": "Linear300", "range": [400, 900]}})


def test_statics_is_the_virtual_work_of_the_payload() -> None:
    # massless mechanisms (kinematics-only examples) holding a payload at the platform:
    # τ = −J_Pᵀ F with J_P the platform Jacobian and F the payload's weight as a wrench
    for name, q_act in (("stewart-6ups", None), ("delta-parallelograms", [0.3, -0.1, 0.2])):
        r = robot(name)
        fk = r.fkine(q_act if q_act is not None else r.home().q_actuated, seeds=0)
        dyn = r.dynamics
        com = (10.0, -20.0, 30.0)  # mm, tool frame = platform frame here
        out = dyn.forces(fk.q, payload=dyn.payload(7.5, com))
        metres = float(length_factor(r.units.length, "m"))
        f = 7.5 * np.array(GRAVITY)
        arm = fk.platform[:3, :3] @ np.array(com) * metres
        wrench = np.concatenate([f * metres, np.cross(arm, f)])  # [f · m/unit; moment]
        J = r.jacobians(fk).platform
        kinds = [r.model.joint_kinds[j] for j in r.model.actuated_joints]
        expected = -(J.T @ wrench) / np.array([1.0 if k == "R" else metres for k in kinds])
        assert out.balance <= 1e-12
        assert np.abs(out.actuated - expected).max() <= 1e-9 * np.abs(expected).max()
        assert np.all(out.tau[list(r.model.passive_joints)] == 0.0)


def _add_payload(xml: str, body: str, mass: float, pos: np.ndarray) -> str:
    root = ET.fromstring(xml)
    parent = next(b for b in root.iter("body") if b.get("name") == body)
    child = ET.SubElement(parent, "body", name="payload", pos=" ".join(str(float(v)) for v in pos))
    ET.SubElement(child, "inertial", mass=repr(mass), pos="0 0 0",
                  diaginertia="1e-12 1e-12 1e-12")
    return ET.tostring(root, encoding="unicode")


class _MuJoCo:
    """The exported model with a payload, and the constrained inverse dynamics on it."""

    def __init__(self, r: ParallelRobot, mass: float, com: np.ndarray) -> None:
        metres = float(length_factor(r.units.length, "m"))
        xml = _add_payload(r.to_mjcf(), f"{r.platform}_link", mass, com * metres)
        self.model = mujoco.MjModel.from_xml_string(xml)
        self.data = mujoco.MjData(self.model)
        self.adr = [int(self.model.jnt_dofadr[mujoco.mj_name2id(
            self.model, mujoco.mjtObj.mjOBJ_JOINT, n)]) for n in r.joint_names]
        self.si = np.array([1.0 if k == "R" else metres for k in r.model.joint_kinds])
        self.actuated = list(r.model.actuated_joints)

    def forces(self, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray) -> tuple[np.ndarray, float]:
        m, d = self.model, self.data
        d.qpos[:] = 0.0
        d.qvel[:] = 0.0
        d.qpos[self.adr] = q * self.si
        d.qvel[self.adr] = qd * self.si
        mujoco.mj_forward(m, d)
        eq = [i for i in range(d.nefc)
              if int(d.efc_type[i]) == int(mujoco.mjtConstraint.mjCNSTR_EQUALITY)]
        J = d.efc_J.reshape(d.nefc, m.nv)[eq][:, self.adr]
        violation = float(np.abs(d.efc_pos[eq]).max(initial=0.0))
        d.qacc[:] = 0.0
        d.qacc[self.adr] = qdd * self.si
        tree = np.zeros(m.nv)
        mujoco.mj_rne(m, d, 1, tree)
        _, s, Vt = np.linalg.svd(J)
        N = Vt[int(np.sum(s > 1e-9 * s[0])):].T  # motions MuJoCo's welds allow
        tau = np.linalg.lstsq(N[self.actuated].T, N.T @ tree[self.adr], rcond=None)[0]
        return tau, violation


def test_stewart_holding_a_payload_against_mujoco() -> None:
    r = _stewart()
    fk = r.fkine(leg_lengths("stewart-6ups", pose(rpy_matrix(0.1, -0.05, 0.2),
                                                  [30, -20, 650])), seeds=0)
    assert fk.success
    com = np.array([15.0, -10.0, 40.0])
    out = r.dynamics.forces(fk.q, payload=r.dynamics.payload(12.0, tuple(com)))
    mj = _MuJoCo(r, 12.0, com)
    tau, violation = mj.forces(fk.q, np.zeros(r.model.n_joints), np.zeros(r.model.n_joints))
    assert violation <= 1e-9  # MuJoCo's welds hold at acdm's assembly
    assert np.abs(out.actuated - tau).max() <= 1e-6 * np.abs(tau).max()
    assert np.abs(out.actuated).max() > 50.0  # the legs carry real loads (N)


def _trajectory_samples(r: ParallelRobot, start: np.ndarray, goal: np.ndarray, T: float,
                        times: list[float]) -> list[tuple[float, np.ndarray, np.ndarray,
                                                          np.ndarray]]:
    """Quintic actuated motion; the full (q, q̇, q̈) from FK and the loops."""
    def actuated(t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        s = t / T
        f = 10 * s**3 - 15 * s**4 + 6 * s**5
        fd = (30 * s**2 - 60 * s**3 + 30 * s**4) / T
        fdd = (60 * s - 180 * s**2 + 120 * s**3) / T**2
        return start + f * (goal - start), fd * (goal - start), fdd * (goal - start)

    out = []
    q0 = r.fkine(start, seeds=0).q
    for t in times:
        qa, qda, qdda = actuated(t)
        fk = r.fkine(qa, q0=q0, seeds=0, tol=1e-12)
        assert fk.success
        q0 = fk.q
        qd = r.dynamics.velocities(fk.q, qda)
        qdd = r.dynamics.accelerations(fk.q, qd, qdda)
        # the loops' rates and accelerations are those of FK along the motion
        h = 1e-4
        qp = r.fkine(actuated(t + h)[0], q0=fk.q, seeds=0, tol=1e-12).q
        qm = r.fkine(actuated(t - h)[0], q0=fk.q, seeds=0, tol=1e-12).q
        scale = np.abs(qdd).max() + np.abs(qd).max()
        assert np.abs((qp - qm) / (2 * h) - qd).max() <= 1e-5 * scale
        assert np.abs((qp - 2 * fk.q + qm) / h**2 - qdd).max() <= 1e-3 * scale
        out.append((t, fk.q, qd, qdd))
    return out


@pytest.mark.parametrize("case", ["stewart", "wrist"])
def test_inverse_dynamics_along_a_motion_against_mujoco(case: str) -> None:
    if case == "stewart":
        r = _stewart()
        start = leg_lengths("stewart-6ups", pose(rpy_matrix(0, 0, 0), [0, 0, 600]))
        goal = leg_lengths("stewart-6ups", pose(rpy_matrix(0.15, -0.1, 0.25), [40, -30, 680]))
    else:  # a serial arm carrying a parallel wrist: serial and closed joints together
        r = _typed("arm-parallel-wrist", {"R": {"type": "Type3"}, "L": {"type": "Link100"},
                                          "D": {"type": "Linear300", "range": [100, 200]}})
        start, goal = np.array([0.0, 0.0, 150.0, 150.0]), np.array([0.8, -0.5, 160.0, 140.0])
    com = np.array([5.0, 0.0, 20.0])
    mj = _MuJoCo(r, 3.0, com)
    payload = r.dynamics.payload(3.0, tuple(com)) if case == "stewart" else None
    if case == "wrist":  # the tool is 80 mm along the plate: put the payload at the plate
        payload = r.dynamics.payload(3.0, tuple(com - [80.0, 0.0, 0.0]))
    for _, q, qd, qdd in _trajectory_samples(r, start, goal, 1.2, [0.2, 0.5, 0.9]):
        out = r.dynamics.forces(q, qd, qdd, payload=payload)
        tau, violation = mj.forces(q, qd, qdd)
        assert violation <= 1e-9
        assert out.balance <= 1e-10
        assert np.abs(out.actuated - tau).max() <= 1e-6 * np.abs(tau).max(), case


def test_bias_acceleration_is_the_derivative_of_the_jacobian() -> None:
    r = robot("delta-parallelograms")
    tree = spanning_tree(r.model)
    fk = r.fkine([0.3, -0.1, 0.2], seeds=0)
    rng = np.random.default_rng(5)
    qd = rng.normal(size=r.model.n_joints)
    h = 1e-6
    for end, anchor in tree.compiled_welds:
        for chain in (end, anchor):
            Jp = chain.jacobian(fk.q + h * qd)[1]
            Jm = chain.jacobian(fk.q - h * qd)[1]
            numeric = (Jp - Jm) / (2 * h) @ qd
            exact = bias_acceleration(chain, fk.q, qd)
            assert np.abs(numeric - exact).max() <= 1e-6 * (1 + np.abs(exact).max())


def test_dynamics_needs_an_assembled_q_and_a_named_end_effector() -> None:
    from acdm.errors import ModelError, NotSupportedError

    dyn: ClosedDynamics = robot("five-bar").dynamics
    with pytest.raises(ModelError, match="every joint"):
        dyn.forces(np.zeros(3))
    with pytest.raises(NotSupportedError, match="no end effector 'L99'"):
        dyn.payload(1.0, end_effector="L99")
    assert math.isfinite(dyn.forces(robot("five-bar").home().q).balance)
