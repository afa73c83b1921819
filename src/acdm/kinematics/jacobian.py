"""Geometric Jacobians of serial chains and of the branches of a tree (analytic, batched).

Rows are the linear velocity of the tool origin (length unit per rad, or per length
unit for a D joint) then the angular velocity (rad per unit of q): ``[v; ω] = J · q̇``.
:func:`jacob0` expresses both in base-frame axes (the Robotics Toolbox's ``jacob0``,
pinocchio's ``LOCAL_WORLD_ALIGNED``); :func:`jacobe` in tool-frame axes.

Each column comes from the frames of :func:`~acdm.kinematics.chain.fk_all`: the joint's
axis ``z`` and a point ``o`` on it, in the base frame, give ``[z × (p_e − o); z]`` for a
rotary joint and ``[z; 0]`` for a displacement joint.

>>> from acdm.kinematics import Chain, Fixed, Revolute
>>> arm = Chain((Revolute(), Fixed(xyz=(100, 0, 0))))
>>> jacob0(arm, [0.0]).round(9)[:, 0].tolist()
[0.0, 100.0, 0.0, 0.0, 0.0, 1.0]
>>> jacob0(arm, np.zeros((4, 1))).shape
(4, 6, 1)
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from acdm.errors import ModelError, quote
from acdm.kinematics.chain import Chain, check_joint_values, fk_all
from acdm.kinematics.forward import check_q
from acdm.kinematics.model import KinematicModel
from acdm.kinematics.steps import MDH, Prismatic, Revolute

__all__ = ["chain_axes", "jacob0", "jacobe", "point_jacobian"]

Array = NDArray[np.float64]


def _unit(values: tuple[Any, Any, Any]) -> Array:
    v = np.array([float(x) for x in values])
    out: Array = v / np.linalg.norm(v)
    return out


def chain_axes(chain: Chain, frames: Array) -> tuple[Array, Array]:
    """Each joint's axis direction and a point on it, in the base frame.

    Args:
        chain: The chain.
        frames: ``fk_all(chain, q)``, shape ``(..., len(steps) + 1, 4, 4)``.

    Returns:
        ``z`` and ``o``, each ``(..., dof, 3)``: unit axis and a point on the axis
        (length unit; for a D joint the frame origin before it).
    """
    lead = frames.shape[:-3]
    z = np.empty((*lead, chain.dof, 3))
    o = np.empty((*lead, chain.dof, 3))
    for j, s in enumerate(chain.joint_steps):
        step = chain.steps[s]
        R, p = frames[..., s, :3, :3], frames[..., s, :3, 3]
        if isinstance(step, Revolute | Prismatic):
            z[..., j, :] = R @ _unit(step.axis)
            if isinstance(step, Prismatic):
                o[..., j, :] = p
            else:
                o[..., j, :] = p + R @ np.array([float(v) for v in step.point])
        else:
            assert isinstance(step, MDH)
            alpha, a = float(step.alpha), float(step.a)
            z[..., j, :] = R @ np.array([0.0, -np.sin(alpha), np.cos(alpha)])
            o[..., j, :] = p + R @ np.array([a, 0.0, 0.0])
    return z, o


def _columns(chain: Chain, z: Array, o: Array, point: Array) -> Array:
    """``(..., 6, dof)`` for the point ``point`` (``(..., 3)``, base frame)."""
    rev = np.array([k == "R" for k in chain.kinds], dtype=bool)[:, None]
    lin = np.where(rev, np.cross(z, point[..., None, :] - o), z)
    ang = np.where(rev, z, 0.0)
    return np.concatenate([np.swapaxes(lin, -1, -2), np.swapaxes(ang, -1, -2)], axis=-2)


def _chain_jacobian(chain: Chain, q: Array) -> tuple[Array, Array]:
    frames = fk_all(chain, q)
    z, o = chain_axes(chain, frames)
    T = frames[..., -1, :, :]
    return _columns(chain, z, o, T[..., :3, 3]), T


def _jacobian(target: KinematicModel | Chain, q: ArrayLike,
              end_effector: str | int | None) -> tuple[Array, Array]:
    """``(J0, T)`` with ``J0`` over the full ``q`` (zeros off the branch)."""
    if isinstance(target, Chain):
        if end_effector is not None:
            raise ModelError("end_effector applies to a robot model, not to a Chain")
        return _chain_jacobian(target, check_joint_values(target, q))
    if not isinstance(target, KinematicModel):
        raise ModelError(f"expected a KinematicModel or a Chain, got {type(target).__name__}")
    arr = check_q(target, q)
    cols = list(target.joints(end_effector))
    Jb, T = _chain_jacobian(target.chain(end_effector), arr[..., cols])
    J = np.zeros((*arr.shape[:-1], 6, arr.shape[-1]))
    J[..., cols] = Jb
    return J, T


def jacob0(target: KinematicModel | Chain, q: ArrayLike,
           end_effector: str | int | None = None) -> Array:
    """Geometric Jacobian in the base frame (RTB ``jacob0``).

    Args:
        target: A robot's kinematic model (``q`` is the full joint vector; for a tree
            the columns of joints off the end effector's branch are zero) or a chain
            (``q`` is the chain's joint vector).
        q: Joint values ``(dof,)`` or ``(N, dof)`` (rad for R, length unit for D).
        end_effector: For a tree model, the end effector's name or index.

    Returns:
        ``(6, dof)`` or ``(N, 6, dof)``: rows ``vx vy vz`` (tool-origin velocity, length
        unit) then ``ωx ωy ωz`` (rad), in base-frame axes.

    Raises:
        ModelError: ``q`` of the wrong shape or not finite; an unknown end effector.
    """
    return _jacobian(target, q, end_effector)[0]


def jacobe(target: KinematicModel | Chain, q: ArrayLike,
           end_effector: str | int | None = None) -> Array:
    """Geometric Jacobian in the tool frame (RTB ``jacobe``): both blocks of
    :func:`jacob0` rotated by ``Rᵀ``, ``R`` the tool orientation. Same arguments.

    >>> from acdm.kinematics import Chain, Fixed, Revolute
    >>> arm = Chain((Revolute(), Fixed(xyz=(100, 0, 0))))
    >>> jacobe(arm, [np.pi / 2]).round(9)[:, 0].tolist()
    [0.0, 100.0, 0.0, 0.0, 0.0, 1.0]
    """
    J, T = _jacobian(target, q, end_effector)
    Rt = np.swapaxes(T[..., :3, :3], -1, -2)
    return np.concatenate([Rt @ J[..., :3, :], Rt @ J[..., 3:, :]], axis=-2)


def point_jacobian(model: KinematicModel, q: ArrayLike, segment_index: int, frame_step: int,
                   point: ArrayLike) -> Array:
    """Linear Jacobian of a point fixed in a frame inside a segment, over the full ``q``.

    Args:
        model: The kinematic model.
        q: All joint values, ``(dof,)`` or ``(N, dof)``.
        segment_index: Index into ``model.segments``.
        frame_step: The frame after this many of the segment's steps (0: the frame
            the segment is mounted on; ``segment.lead``: the module frame, where
            catalog centres of mass are given; ``len(segment.steps)``: its output).
        point: ``(3,)`` coordinates in that frame (length unit).

    Returns:
        ``(3, dof)`` or ``(N, 3, dof)``: the point's velocity in base-frame axes
        (length unit per unit of q). Joints after the frame (and off its branch) give
        zero columns.

    Raises:
        ModelError: index or step out of range, a point that is not 3 finite numbers.

    >>> from acdm.kinematics.model import Segment, Branch
    >>> from acdm.kinematics import Revolute
    >>> m = KinematicModel((Segment("R1", (Revolute(),), 0, None),),
    ...                    (Branch("R1", (0,)),), (), (), "mm")
    >>> point_jacobian(m, [0.0], 0, 1, [10, 0, 0]).round(9).tolist()
    [[0.0], [10.0], [0.0]]
    """
    arr = check_q(model, q)
    if isinstance(segment_index, bool) or not 0 <= int(segment_index) < len(model.segments):
        raise ModelError(f"segment_index {quote(segment_index)} out of range "
                         f"0..{len(model.segments) - 1}")
    seg = model.segments[segment_index]
    if isinstance(frame_step, bool) or not 0 <= int(frame_step) <= len(seg.steps):
        raise ModelError(f"frame_step {quote(frame_step)} out of range 0..{len(seg.steps)} "
                         f"for segment {seg.instance}")
    pt = np.asarray(point, dtype=np.float64)
    if pt.shape != (3,) or not np.all(np.isfinite(pt)):
        raise ModelError(f"point must be 3 finite numbers, got {quote(point)}")
    b = next(i for i, br in enumerate(model.branches) if segment_index in br.segments)
    branch = model.branches[b]
    k = len(model.base) + int(frame_step)
    for index in branch.segments[:branch.segments.index(segment_index)]:
        k += len(model.segments[index].steps)
    chain = model.chain(b, with_tool=False)
    cols = list(model.joints(b))
    frames = fk_all(chain, arr[..., cols])
    z, o = chain_axes(chain, frames)
    F = frames[..., k, :, :]
    world = F[..., :3, :3] @ pt + F[..., :3, 3]
    lin = _columns(chain, z, o, world)[..., :3, :]
    before = np.array([s < k for s in chain.joint_steps], dtype=bool)
    J = np.zeros((*arr.shape[:-1], 3, arr.shape[-1]))
    J[..., cols] = np.where(before, lin, 0.0)
    return J
