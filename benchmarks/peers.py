"""The peers' models of an acdm robot, built from acdm's own description of it.

- pinocchio: one joint per chain joint (RZ/PZ for a D-H step, RevoluteUnaligned /
  PrismaticUnaligned for a catalog joint), constant steps folded into the next joint's
  placement, and a "tool" frame for what follows the last joint.
- Robotics Toolbox: a ``DHRobot`` of modified D-H links from :meth:`Robot.dh_table`
  (exact for every serial chain), with base and tool, and its ``ETS`` (the compiled
  evaluator). Lengths can be scaled (RTB's IK tolerances assume metres).

Both are checked against acdm's FK before any timing (:func:`check_same_fk`).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from acdm.kinematics import MDH, Fixed, FixedMatrix, Prismatic, Revolute, step_matrix
from acdm.robot import Robot

__all__ = ["check_same_fk", "pinocchio_model", "rtb_ets"]


def _joint_pin(pin: Any, step: Any) -> tuple[Any, Any, Any]:
    """(placement before the joint, joint model, transform after it)."""
    if isinstance(step, Revolute):
        axis = np.array([float(v) for v in step.axis])
        point = np.array([float(v) for v in step.point])
        return (pin.SE3(np.eye(3), point), pin.JointModelRevoluteUnaligned(axis),
                pin.SE3(np.eye(3), -point))
    if isinstance(step, Prismatic):
        axis = np.array([float(v) for v in step.axis])
        return pin.SE3.Identity(), pin.JointModelPrismaticUnaligned(axis), pin.SE3.Identity()
    assert isinstance(step, MDH)
    before = pin.SE3(np.asarray(step_matrix(MDH(step.alpha, step.a, 0, 0, None), None)))
    after = pin.SE3(np.asarray(step_matrix(MDH(0, 0, step.theta, step.d, None), None)))
    return before, (pin.JointModelRZ() if step.joint == "R" else pin.JointModelPZ()), after


def pinocchio_model(robot: Robot) -> tuple[Any, Any, int, int]:
    """``(model, data, last joint id, tool frame id)`` of the robot's only branch."""
    import pinocchio as pin

    model = pin.Model()
    parent = 0
    pending = pin.SE3.Identity()
    for k, step in enumerate(robot.model.chain().steps):
        if isinstance(step, Fixed | FixedMatrix) or (isinstance(step, MDH)
                                                     and step.joint is None):
            pending = pending * pin.SE3(np.asarray(step_matrix(step, None), dtype=float))
            continue
        before, joint, after = _joint_pin(pin, step)
        parent = model.addJoint(parent, joint, pending * before, f"joint{k}")
        pending = after
    frame = model.addFrame(pin.Frame("tool", parent, pending, pin.FrameType.OP_FRAME))
    return model, model.createData(), parent, frame


def rtb_ets(robot: Robot, scale: float = 1.0) -> Any:
    """The robot as a Robotics Toolbox ``ETS`` (lengths times ``scale``)."""
    import roboticstoolbox as rtb
    from spatialmath import SE3

    table = robot.dh_table()
    links = []
    for row, lo, hi in zip(table.rows, robot.qlim[0], robot.qlim[1], strict=True):
        kind = rtb.RevoluteMDH if row.kind == "R" else rtb.PrismaticMDH
        kw: dict[str, float] = {"alpha": row.alpha, "a": row.a * scale}
        if row.kind == "R":
            kw.update(d=row.d * scale, offset=row.theta)
            qlim = [lo, hi]
        else:
            kw.update(theta=row.theta, offset=row.d * scale)
            qlim = [lo * scale, hi * scale]
        links.append(kind(qlim=qlim, **kw))

    def pose(T: np.ndarray) -> Any:
        T = np.array(T, dtype=float)
        T[:3, 3] *= scale
        return SE3(T, check=False)

    bot = rtb.DHRobot(links, base=pose(table.base), tool=pose(table.tool))
    return bot.ets()


def check_same_fk(robot: Robot, pin_parts: tuple[Any, Any, int, int] | None,
                  ets: Any | None, scale: float = 1.0) -> None:
    """Raise if a peer's pose differs from acdm's on a few random q (1e-9 relative)."""
    rng = np.random.default_rng(0)
    q = rng.uniform(robot.qlim[0], robot.qlim[1], (5, robot.dof))
    T = robot.fkine(q)
    size = max(1.0, float(np.abs(T[:, :3, 3]).max()))
    if pin_parts is not None:
        import pinocchio as pin

        model, data, _, frame = pin_parts
        for qi, Ti in zip(q, T, strict=True):
            pin.framesForwardKinematics(model, data, qi)
            if np.abs(data.oMf[frame].homogeneous - Ti).max() > 1e-9 * size:
                raise AssertionError("pinocchio's model of the robot disagrees with acdm")
    if ets is not None:
        for qi, Ti in zip(q, T, strict=True):
            Tr = np.array(ets.eval(qi))
            Tr[:3, 3] /= scale
            if np.abs(Tr - Ti).max() > 1e-9 * size:
                raise AssertionError("the Robotics Toolbox model of the robot disagrees")
