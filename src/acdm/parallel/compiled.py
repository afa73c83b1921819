"""A chain compiled for fast repeated numeric evaluation (the inner loop of the
loop-closure solvers).

A :class:`~acdm.kinematics.chain.Chain` is rewritten as
``C_0 · M_1(q_1) · C_1 · M_2(q_2) ⋯ M_n(q_n) · C_n``: constant 4×4 matrices ``C``
(products of the constant steps, evaluated once with the chain's own
:func:`~acdm.kinematics.steps.step_matrix`) and elementary joint motions ``M``: a
rotation about a unit axis ``u`` through a point ``p``, or a translation along ``u``.
A modified D-H step ``RotX(α)·TransX(a)·RotZ(θ + q)·TransZ(d)`` becomes the constant
``RotX(α)·TransX(a)``, the motion ``RotZ(q)`` and the constant ``RotZ(θ)·TransZ(d)``
(``RotZ(θ)·TransZ(d)`` then ``TransZ(q)`` for D), which is the same product.
Results equal :func:`~acdm.kinematics.chain.fk` to rounding.

>>> from acdm.kinematics import Chain, Fixed, Revolute, fk
>>> chain = Chain((Revolute(), Fixed(xyz=(100, 0, 0)), Revolute()))
>>> c = CompiledChain.of(chain)
>>> bool(np.allclose(c.end(np.array([0.3, -0.2])), fk(chain, [0.3, -0.2])))
True
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import NDArray

from acdm.kinematics.chain import Chain
from acdm.kinematics.steps import MDH, Prismatic, Revolute, step_matrix
from acdm.kinematics.transforms import rotx, rotz, trans

__all__ = ["CompiledChain", "cross_rows"]

Array = NDArray[np.float64]


def cross_rows(a: Array, b: Array) -> Array:
    """Row-wise cross product of ``(n, 3)`` arrays."""
    return np.stack([a[:, 1] * b[:, 2] - a[:, 2] * b[:, 1], a[:, 2] * b[:, 0] - a[:, 0] * b[:, 2],
                     a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]], axis=1)


@dataclass(frozen=True, eq=False)
class CompiledChain:
    """Constants and joint motions of a chain.

    Attributes:
        pre: ``(n, 4, 4)``: the constant before each joint (after the previous one).
        post: ``(4, 4)``: the constant after the last joint.
        kinds: ``"R"`` or ``"D"`` per joint.
        axes: ``(n, 3)`` unit axes, each in the frame just before its motion.
        points: ``(n, 3)`` points on the rotation axes (zero for D).
    """

    pre: Array
    post: Array
    kinds: tuple[str, ...]
    axes: Array
    points: Array

    @classmethod
    def of(cls, chain: Chain) -> CompiledChain:
        """Compile ``chain``."""
        pending = np.eye(4)
        pre, kinds, axes, points = [], [], [], []
        for step in chain.steps:
            if isinstance(step, MDH) and step.joint is not None:
                pending = pending @ rotx(float(step.alpha)) @ trans(float(step.a), 0.0, 0.0)
                after = rotz(float(step.theta)) @ trans(0.0, 0.0, float(step.d))
                if step.joint == "D":
                    pending, after = pending @ after, np.eye(4)
                pre.append(pending)
                kinds.append(step.joint)
                axes.append(np.array([0.0, 0.0, 1.0]))
                points.append(np.zeros(3))
                pending = after
            elif isinstance(step, Revolute | Prismatic):
                u = np.array([float(v) for v in step.axis])
                pre.append(pending)
                kinds.append("R" if isinstance(step, Revolute) else "D")
                axes.append(u / np.linalg.norm(u))
                points.append(np.array([float(v) for v in step.point])
                              if isinstance(step, Revolute) else np.zeros(3))
                pending = np.eye(4)
            else:
                pending = pending @ np.asarray(step_matrix(step, None), dtype=np.float64)
        n = len(kinds)
        return cls(pre=np.array(pre).reshape(n, 4, 4), post=pending, kinds=tuple(kinds),
                   axes=np.array(axes).reshape(n, 3), points=np.array(points).reshape(n, 3))

    @property
    def dof(self) -> int:
        """Number of joints."""
        return len(self.kinds)

    @cached_property
    def _tables(self) -> tuple[Array, Array, Array]:
        """``K``, ``K²`` of each axis and a mask of the D joints."""
        u = self.axes
        zero = np.zeros(len(u))
        K = np.stack([np.stack([zero, -u[:, 2], u[:, 1]], axis=1),
                      np.stack([u[:, 2], zero, -u[:, 0]], axis=1),
                      np.stack([-u[:, 1], u[:, 0], zero], axis=1)], axis=1)
        return K, K @ K, np.array([k == "D" for k in self.kinds])

    def motions(self, q: Array) -> Array:
        """The joint motions ``M_j(q_j)``, ``(n, 4, 4)``."""
        K, K2, prismatic = self._tables
        n = self.dof
        c, s = np.cos(q), np.sin(q)
        c = np.where(prismatic, 1.0, c)
        s = np.where(prismatic, 0.0, s)
        R = np.eye(3) + s[:, None, None] * K + (1.0 - c)[:, None, None] * K2
        M = np.zeros((n, 4, 4))
        M[:, :3, :3] = R
        M[:, 3, 3] = 1.0
        shift = self.points - np.einsum("nij,nj->ni", R, self.points)
        M[:, :3, 3] = np.where(prismatic[:, None], self.axes * q[:, None], shift)
        return M

    def frames(self, q: Array) -> tuple[Array, Array]:
        """The frames just before each joint motion ``(n, 4, 4)`` and the end frame."""
        M = self.motions(np.asarray(q, dtype=np.float64))
        F = np.eye(4)
        before = np.empty((self.dof, 4, 4))
        for j in range(self.dof):
            F = F @ self.pre[j]
            before[j] = F
            F = F @ M[j]
        return before, np.asarray(F @ self.post, dtype=np.float64)

    def end(self, q: Array) -> Array:
        """The end frame ``(4, 4)`` at joint values ``q``."""
        return self.frames(q)[1]

    def axis_lines(self, q: Array) -> tuple[Array, Array]:
        """Each joint's axis direction and a point on it ``(n, 3)`` each, base frame."""
        before, _ = self.frames(q)
        return self._lines(before)

    def _lines(self, before: Array) -> tuple[Array, Array]:
        z = np.einsum("nij,nj->ni", before[:, :3, :3], self.axes)
        o = np.einsum("nij,nj->ni", before[:, :3, :3], self.points) + before[:, :3, 3]
        return z, o

    def jacobian(self, q: Array) -> tuple[Array, Array]:
        """End frame ``(4, 4)`` and geometric Jacobian ``(6, n)`` of its origin, in the
        chain's base frame (``[v; ω]`` columns: ``[z × (p − o); z]`` for R, ``[z; 0]`` for D)."""
        before, T = self.frames(q)
        if self.dof == 0:
            return T, np.zeros((6, 0))
        z, o = self._lines(before)
        prismatic = self._tables[2][:, None]
        lin = np.where(prismatic, z, cross_rows(z, T[:3, 3] - o))
        ang = np.where(prismatic, 0.0, z)
        return T, np.concatenate([lin.T, ang.T], axis=0)
