"""Joint axes of a chain at q = 0, and the modified D-H frames placed on them.

Used by :func:`acdm.kinematics.dh.derive_mdh`, which documents the rules. All frames
are 4×4 numpy poses in the chain's base frame at q = 0.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from acdm.kinematics.chain import Chain
from acdm.kinematics.steps import MDH, Prismatic, Revolute, joint_kind, step_matrix
from acdm.kinematics.transforms import rotx, trans

__all__ = ["Axis", "joint_axes", "joint_frames", "nearest_parallel"]

LINE_TOL = 1e-12
"""Must equal :data:`acdm.kinematics.dh.LINE_TOL` (``line_tol`` is ``LINE_TOL·scale``)."""
NORMAL_TOL = 1e-13
"""A step's own frame is kept as a D-H frame if its x is ⟂ the next axis within this
(and meets it within this times the chain's scale): rounding error only."""

Vec = NDArray[np.float64]


@dataclass(frozen=True)
class Axis:
    """A joint's line at q = 0 (base frame).

    Attributes:
        point: A point on the line (for a prismatic joint: the step's origin).
        z: Unit direction (the direction of positive q).
        before: Frame before the joint's step.
        after: Frame after the joint's step.
    """

    point: Vec
    z: Vec
    before: Vec
    after: Vec


def joint_axes(chain: Chain) -> tuple[list[Axis], Vec]:
    """Every joint's line at q = 0, and the chain's end frame at q = 0."""
    W = np.eye(4)
    axes: list[Axis] = []
    for step in chain.steps:
        is_joint = joint_kind(step) is not None
        M = step_matrix(step, 0.0 if is_joint else None)
        if isinstance(step, Revolute | Prismatic):
            axis = np.array([float(v) for v in step.axis])
            z = W[:3, :3] @ (axis / np.linalg.norm(axis))
            point = W[:3, 3].copy()
            if isinstance(step, Revolute):
                point = W[:3, :3] @ np.array([float(v) for v in step.point]) + point
            axes.append(Axis(point, z, W, W @ M))
        elif isinstance(step, MDH) and is_joint:
            P = W @ rotx(step.alpha) @ trans(step.a, 0, 0)
            axes.append(Axis(P[:3, 3].copy(), P[:3, 2].copy(), W, W @ M))
        W = W @ M
    return axes, W


def _frame(x: Vec, z: Vec, origin: Vec) -> Vec:
    z = z / np.linalg.norm(z)
    x = x - (x @ z) * z
    x = x / np.linalg.norm(x)
    F = np.eye(4)
    F[:3, 0], F[:3, 1], F[:3, 2], F[:3, 3] = x, np.cross(z, x), z, origin
    return F


def _project(p: Vec, axis: Axis) -> Vec:
    return axis.point + ((p - axis.point) @ axis.z) * axis.z


def _fits(F: Vec, axis: Axis, tol: float, scale: float) -> bool:
    """True if ``F`` has z along the axis and its origin on the line."""
    off = F[:3, 3] - _project(F[:3, 3], axis)
    return bool(np.abs(F[:3, 2] - axis.z).max() <= tol and np.linalg.norm(off) <= tol * scale)


def _is_normal(F: Vec, nxt: Axis, line_tol: float) -> bool:
    """True if F's x axis already is a common normal to the next axis (⟂ it and meeting it)."""
    x, o = F[:3, 0], F[:3, 3]
    return bool(abs(x @ nxt.z) <= NORMAL_TOL
                and abs((nxt.point - o) @ np.cross(x, nxt.z)) <= NORMAL_TOL / LINE_TOL * line_tol)


def _free_x(F: Vec, z: Vec) -> Vec:
    """A direction ⟂ ``z`` taken from F's x axis (or its y axis if x is near ``z``)."""
    for col in (0, 1):
        v = F[:3, col] - (F[:3, col] @ z) * z
        if np.linalg.norm(v) >= 0.5:
            return v
    raise AssertionError("unreachable: x and y cannot both be within 60° of z")


def _cross(z1: Vec, z2: Vec) -> Vec:
    """``z1 × z2`` for unit vectors, accurate to rounding relative to its size even when
    they are nearly (anti)parallel: ``z1 × (z2 ∓ z1)``."""
    return np.cross(z1, z2 - np.sign(z1 @ z2 or 1.0) * z1)


def nearest_parallel(axes: list[Axis]) -> tuple[int, float] | None:
    """``(i, angle)`` for the consecutive axes i, i+1 (1-based) closest to, but not,
    parallel (``1e-15 < |z_i × z_{i+1}| < 1e-2``), else ``None``."""
    best: tuple[int, float] | None = None
    for i in range(len(axes) - 1):
        s = float(np.linalg.norm(_cross(axes[i].z, axes[i + 1].z)))
        if 1e-15 < s < 1e-2 and (best is None or s < best[1]):
            best = (i + 1, s)
    return best


def _next_frame(
    axis: Axis, nxt: Axis | None, prev: Vec | None, natural: Vec | None,
    parallel_tol: float, line_tol: float,
) -> Vec:
    z = axis.z
    if prev is not None:  # where x_{i-1} meets this axis: gives d_i = 0
        o, x_prev = prev[:3, 3], prev[:3, 0]
        default_origin = _project(o + ((axis.point - o) @ x_prev) * x_prev, axis)
        default_x = x_prev
    else:
        default_origin = _project(axis.before[:3, 3], axis)
        default_x = _free_x(axis.before, z)
    if natural is not None:  # the step's own frame, made exact on this axis
        own = _frame(natural[:3, 0], z, _project(natural[:3, 3], axis))
        default_origin, default_x = own[:3, 3], own[:3, 0]
        if nxt is None or _is_normal(own, nxt, line_tol):
            return own
    if nxt is None:
        return _frame(default_x, z, default_origin)
    cross = _cross(z, nxt.z)
    sin = float(np.linalg.norm(cross))
    w = nxt.point - axis.point
    if sin >= parallel_tol:
        n = cross / sin
        foot = axis.point + (np.cross(w, nxt.z) @ cross) / sin**2 * z
        foot_next = nxt.point + (np.cross(w, z) @ cross) / sin**2 * nxt.z
        dist = float((foot_next - foot) @ n)
        if abs(dist) > line_tol:
            return _frame(np.sign(dist) * n, z, foot)
        if natural is not None and abs(natural[:3, 0] @ n) > 1e-6:
            return _frame(np.sign(natural[:3, 0] @ n) * n, z, foot)
        return _frame(n, z, foot)
    perp = w - (w @ z) * z
    if np.linalg.norm(perp) > line_tol:
        return _frame(perp, z, default_origin)
    return _frame(default_x, z, default_origin)


def joint_frames(
    chain: Chain, *, parallel_tol: float, line_tol: float, frame_tol: float,
) -> tuple[list[Vec], Vec, float]:
    """Frames 0 … n of the modified D-H convention at q = 0, the end frame, and the scale.

    Returns:
        ``(frames, end, scale)``: ``frames[i]`` is frame i in the base frame; ``end`` the
        chain's end frame at q = 0; ``scale`` the chain's size (≥ 1, length unit).
    """
    axes, end = joint_axes(chain)
    points = [a.point for a in axes] + [a.before[:3, 3] for a in axes] + [end[:3, 3]]
    scale = max([1.0, *(float(np.abs(p).max()) for p in points)])
    if not axes:
        return [np.eye(4)], end, scale
    first = axes[0]
    frame0 = None
    for F in (np.eye(4), first.before):  # the base frame itself, else the frame before joint 1
        if frame0 is None and _fits(F, first, frame_tol, scale):
            frame0 = _frame(F[:3, 0], first.z, _project(F[:3, 3], first))
    frames: list[Vec] = []
    prev = frame0
    for i, axis in enumerate(axes):
        nxt = axes[i + 1] if i + 1 < len(axes) else None
        natural = axis.after if _fits(axis.after, axis, frame_tol, scale) else None
        prev = _next_frame(axis, nxt, prev, natural, parallel_tol, line_tol * scale)
        frames.append(prev)
    return [frames[0] if frame0 is None else frame0, *frames], end, scale  # frame 0 is frame 1
