"""An outside reference: a pinocchio Model built from a Chain with pinocchio's own math.

Each joint becomes one pinocchio joint (RevoluteUnaligned / PrismaticUnaligned for
Revolute / Prismatic steps, RZ / PZ for MDH steps); constant steps are folded into the
next joint's placement; what follows the last joint is the placement of a "tool" frame.
Nothing from acdm.kinematics.transforms is used to build it.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from acdm.kinematics import MDH, Chain, Fixed, FixedMatrix, Prismatic, Revolute, Step


def _v(values: tuple[object, ...]) -> np.ndarray:
    return np.array([float(v) for v in values])  # type: ignore[arg-type]


def _rot(axis: str, angle: object) -> pin.SE3:
    return pin.SE3(pin.utils.rotate(axis, float(angle)), np.zeros(3))  # type: ignore[arg-type]


def _move(xyz: np.ndarray) -> pin.SE3:
    return pin.SE3(np.eye(3), np.asarray(xyz, dtype=float))


def _constant(step: Step) -> pin.SE3:
    if isinstance(step, Fixed):
        roll, pitch, yaw = _v(step.rpy)
        return pin.SE3(pin.rpy.rpyToMatrix(roll, pitch, yaw), _v(step.xyz))
    if isinstance(step, FixedMatrix):
        return pin.SE3(np.array(step.matrix))
    assert isinstance(step, MDH) and step.joint is None
    return (_rot("x", step.alpha) * _move([float(step.a), 0, 0]) * _rot("z", step.theta)  # type: ignore[arg-type]
            * _move([0, 0, float(step.d)]))  # type: ignore[arg-type]


def _joint(step: Step) -> tuple[pin.SE3, object, pin.SE3]:
    """(placement before the joint, joint model, transform after the joint)."""
    if isinstance(step, Revolute):
        axis = _v(step.axis)
        point = _v(step.point)
        return (_move(point), pin.JointModelRevoluteUnaligned(axis / np.linalg.norm(axis)),
                _move(-point))
    if isinstance(step, Prismatic):
        axis = _v(step.axis)
        return (pin.SE3.Identity(), pin.JointModelPrismaticUnaligned(axis / np.linalg.norm(axis)),
                pin.SE3.Identity())
    assert isinstance(step, MDH) and step.joint is not None
    before = _rot("x", step.alpha) * _move([float(step.a), 0, 0])  # type: ignore[arg-type]
    after = _rot("z", step.theta) * _move([0, 0, float(step.d)])  # type: ignore[arg-type]
    model = pin.JointModelRZ() if step.joint == "R" else pin.JointModelPZ()
    return before, model, after


def build(chain: Chain) -> tuple[pin.Model, int]:
    """The model and the id of its "tool" frame (the chain's end frame)."""
    model = pin.Model()
    parent = 0
    pending = pin.SE3.Identity()
    for k, step in enumerate(chain.steps):
        if isinstance(step, Fixed | FixedMatrix) or (isinstance(step, MDH) and step.joint is None):
            pending = pending * _constant(step)
            continue
        before, joint_model, after = _joint(step)
        parent = model.addJoint(parent, joint_model, pending * before, f"joint{k}")
        pending = after
    frame = model.addFrame(pin.Frame("tool", parent, pending, pin.FrameType.OP_FRAME))
    return model, frame


def fk_pin(chain: Chain, q: np.ndarray) -> np.ndarray:
    """``(N, 4, 4)`` tool poses for ``q`` of shape ``(N, dof)``."""
    model, frame = build(chain)
    data = model.createData()
    out = np.empty((len(q), 4, 4))
    for i, qi in enumerate(q):
        pin.forwardKinematics(model, data, np.asarray(qi, dtype=float))
        pin.updateFramePlacements(model, data)
        out[i] = data.oMf[frame].homogeneous
    return out
