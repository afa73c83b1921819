"""An outside reference for the dynamics: a pinocchio Model with the module inertias.

Built from the robot's chains with pinocchio's own math (the approach of
tests/kinematics/pin_model.py, in metres): each joint becomes one pinocchio joint
(RevoluteUnaligned / PrismaticUnaligned for Revolute / Prismatic steps, RZ / PZ for MDH
steps), constant steps are folded into placements, and every body of the BodyModel is
appended to the joint it moves with, at its attachment frame. Trees share their trunk
joints. Only the body list (mass, COM, inertia, attachment frame) comes from acdm.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from acdm.dynamics.bodies import Body, BodyModel
from acdm.kinematics import MDH, Fixed, FixedMatrix, Prismatic, Revolute, Step


def _v(values: tuple[object, ...], scale: float = 1.0) -> np.ndarray:
    return np.array([float(v) for v in values]) * scale  # type: ignore[arg-type]


def _rot(axis: str, angle: object) -> pin.SE3:
    return pin.SE3(pin.utils.rotate(axis, float(angle)), np.zeros(3))  # type: ignore[arg-type]


def _move(xyz: object) -> pin.SE3:
    return pin.SE3(np.eye(3), np.asarray(xyz, dtype=float))


def _constant(step: Step, m: float) -> pin.SE3:
    if isinstance(step, Fixed):
        roll, pitch, yaw = _v(step.rpy)
        return pin.SE3(pin.rpy.rpyToMatrix(roll, pitch, yaw), _v(step.xyz, m))
    if isinstance(step, FixedMatrix):
        M = np.array(step.matrix)
        M[:3, 3] *= m
        return pin.SE3(M)
    assert isinstance(step, MDH) and step.joint is None
    return (_rot("x", step.alpha) * _move([float(step.a) * m, 0, 0])  # type: ignore[arg-type]
            * _rot("z", step.theta) * _move([0, 0, float(step.d) * m]))  # type: ignore[arg-type]


def _joint(step: Step, m: float) -> tuple[pin.SE3, object, pin.SE3]:
    if isinstance(step, Revolute):
        axis, point = _v(step.axis), _v(step.point, m)
        return (_move(point), pin.JointModelRevoluteUnaligned(axis / np.linalg.norm(axis)),
                _move(-point))
    if isinstance(step, Prismatic):
        axis = _v(step.axis)
        return (pin.SE3.Identity(), pin.JointModelPrismaticUnaligned(axis / np.linalg.norm(axis)),
                pin.SE3.Identity())
    assert isinstance(step, MDH) and step.joint is not None
    before = _rot("x", step.alpha) * _move([float(step.a) * m, 0, 0])  # type: ignore[arg-type]
    after = _rot("z", step.theta) * _move([0, 0, float(step.d) * m])  # type: ignore[arg-type]
    return before, (pin.JointModelRZ() if step.joint == "R" else pin.JointModelPZ()), after


def _is_constant(step: Step) -> bool:
    return isinstance(step, Fixed | FixedMatrix) or (isinstance(step, MDH) and step.joint is None)


@dataclass
class PinRobot:
    model: pin.Model
    joint_ids: dict[int, int]  # full-q index -> pinocchio joint id
    scale: np.ndarray          # per full-q joint: 1 (R) or metres per unit (D)

    def _q(self, q: np.ndarray) -> np.ndarray:
        out = np.zeros(self.model.nq)
        for j, jid in self.joint_ids.items():
            out[self.model.joints[jid].idx_q] = q[j] * self.scale[j]
        return out

    def _back(self, tau: np.ndarray) -> np.ndarray:
        out = np.zeros(len(self.joint_ids))
        for j, jid in self.joint_ids.items():
            out[j] = tau[self.model.joints[jid].idx_v]
        return out

    def rnea(self, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray) -> np.ndarray:
        data = self.model.createData()
        return self._back(pin.rnea(self.model, data, self._q(q), self._q(qd), self._q(qdd)))

    def gravity(self, q: np.ndarray) -> np.ndarray:
        data = self.model.createData()
        return self._back(pin.computeGeneralizedGravity(self.model, data, self._q(q)))

    def mass_matrix(self, q: np.ndarray) -> np.ndarray:
        """pinocchio's CRBA, in acdm's joint order and units (``q̈`` per robot unit)."""
        data = self.model.createData()
        M = pin.crba(self.model, data, self._q(q))
        M = np.triu(M) + np.triu(M, 1).T  # crba fills the upper triangle
        idx = [self.model.joints[self.joint_ids[j]].idx_v for j in range(len(self.joint_ids))]
        return np.asarray(M[np.ix_(idx, idx)] * self.scale[None, :])

    def accel(self, q: np.ndarray, qd: np.ndarray, tau: np.ndarray) -> np.ndarray:
        """pinocchio's ABA, ``q̈`` in acdm's units."""
        data = self.model.createData()
        full = np.zeros(self.model.nv)
        for j, jid in self.joint_ids.items():
            full[self.model.joints[jid].idx_v] = tau[j]
        qdd = pin.aba(self.model, data, self._q(q), self._q(qd), full)
        return self._back(qdd) / self.scale


def build(bm: BodyModel, bodies: tuple[Body, ...], gravity: np.ndarray) -> PinRobot:
    m = bm.metres
    model = pin.Model()
    model.gravity = pin.Motion(np.asarray(gravity, dtype=float), np.zeros(3))
    ids: dict[int, int] = {}
    attach: dict[tuple[int, int], list[Body]] = {}
    for body in bodies:
        attach.setdefault((body.branch, body.frame), []).append(body)
    done: set[int] = set()

    def add_bodies(branch: int, frame: int, joint: int, pending: pin.SE3) -> None:
        for body in attach.get((branch, frame), []):
            if id(body) in done:
                continue
            done.add(id(body))
            Y = pin.Inertia(body.mass, np.array(body.com), np.array(body.inertia))
            model.appendBodyToJoint(joint, Y, pending)

    for b in range(len(bm.model.branches)):
        chain = bm.model.chain(b)
        qidx = bm.model.joints(b)
        parent, pending, count = 0, pin.SE3.Identity(), 0
        add_bodies(b, 0, parent, pending)
        for k, step in enumerate(chain.steps):
            if _is_constant(step):
                pending = pending * _constant(step, m)
            else:
                before, jm, after = _joint(step, m)
                j = qidx[count]
                count += 1
                if j not in ids:
                    ids[j] = model.addJoint(parent, jm, pending * before, f"q{j}")
                parent, pending = ids[j], after
            add_bodies(b, k + 1, parent, pending)
    assert len(done) == len(bodies)
    return PinRobot(model, ids, bm.si_scale)
