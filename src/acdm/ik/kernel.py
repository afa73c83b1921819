"""A chain compiled for speed: FK and the geometric Jacobian in one batched pass.

Every step of a :class:`~acdm.kinematics.chain.Chain` is folded into the form
``C_0 · M_1(q_1) · C_1 · … · M_n(q_n) · C_n`` where each ``C_k`` is a constant rigid
transform and each ``M_j`` is ``RotZ(q_j)`` (R) or ``TransZ(q_j)`` (D) about/along the
local z axis:

- ``Revolute(u, p)`` = ``Trans(p)·A·RotZ(q)·Aᵀ·Trans(−p)`` with ``A·e_z = u``;
- ``Prismatic(u)`` = ``A·TransZ(q)·Aᵀ``;
- ``MDH`` (R) = ``RotX(α)·TransX(a) · RotZ(q) · RotZ(θ)·TransZ(d)``, and (D)
  ``RotX(α)·TransX(a)·RotZ(θ) · TransZ(q) · TransZ(d)``.

The inverse-kinematics loop evaluates this thousands of times; the folding removes the
per-step matrix construction of :func:`~acdm.kinematics.chain.fk`. Results agree with
:func:`~acdm.kinematics.chain.fk` and :func:`~acdm.kinematics.jacobian.jacob0` to
rounding (tested).

>>> from acdm.kinematics import Chain, Fixed, Revolute
>>> k = CompiledChain.from_chain(Chain((Revolute(), Fixed(xyz=(100, 0, 0)))))
>>> T, J = k.fk_jacobian(np.array([[np.pi / 2]]))
>>> np.round(T[0, :3, 3], 9).tolist(), np.round(J[0, :, 0], 9).tolist()
([0.0, 100.0, 0.0], [-100.0, 0.0, 0.0, 0.0, 0.0, 1.0])
>>> k.reach
100.0
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from acdm.fast.arrays import KIND_R, chain_arrays, frame_to_z
from acdm.kinematics.chain import Chain

__all__ = ["CompiledChain", "frame_to_z"]

Array = NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class CompiledChain:
    """A chain as constant transforms between z-axis joints.

    Attributes:
        consts: ``(n + 1, 4, 4)``: ``C_0 … C_n`` (length unit).
        revolute: ``(n,)`` bool, True for R joints (else D).
    """

    consts: Array
    revolute: NDArray[np.bool_]

    @classmethod
    def from_chain(cls, chain: Chain) -> CompiledChain:
        """Fold the constant steps of ``chain`` (evaluated in float64)."""
        arrays = chain_arrays(chain)  # the one folding of a chain, shared with acdm.fast
        return cls(np.array(arrays.consts), arrays.kinds == KIND_R)

    @property
    def dof(self) -> int:
        """Number of joints."""
        return int(self.revolute.shape[0])

    @property
    def reach(self) -> float:
        """An upper bound on the distance of the end-frame origin from the first joint's
        origin (from the base origin when there is no joint), length unit.

        Rotations about a joint axis keep distances from a point on it, so the bound is
        the sum of the constant translations after ``C_0``; prismatic travel is not
        included (add the stroke for D joints).
        """
        return float(np.linalg.norm(self.consts[1:, :3, 3], axis=-1).sum())

    def fk_jacobian(self, q: Array) -> tuple[Array, Array]:
        """Tool poses and base-frame geometric Jacobians for a batch.

        Args:
            q: ``(N, n)`` joint values (rad for R, length unit for D).

        Returns:
            ``T`` of shape ``(N, 4, 4)`` and ``J`` of shape ``(N, 6, n)``: rows are
            the tool-origin linear velocity (length unit per unit of q) then the
            angular velocity (rad per unit of q), both in base-frame axes.
        """
        N, n = q.shape
        C = self.consts
        R = np.broadcast_to(C[0, :3, :3], (N, 3, 3)).copy()
        p = np.broadcast_to(C[0, :3, 3], (N, 3)).copy()
        z = np.empty((N, n, 3))
        o = np.empty((N, n, 3))
        for j in range(n):
            if j:
                p = p + R @ C[j, :3, 3]
                R = R @ C[j, :3, :3]
            z[:, j] = R[:, :, 2]
            o[:, j] = p
            if self.revolute[j]:
                c, s = np.cos(q[:, j])[:, None], np.sin(q[:, j])[:, None]
                x, y = R[:, :, 0].copy(), R[:, :, 1]
                R[:, :, 0] = c * x + s * y
                R[:, :, 1] = c * y - s * x
            else:
                p = p + q[:, j, None] * R[:, :, 2]
        if n:
            p = p + R @ C[n, :3, 3]
            R = R @ C[n, :3, :3]
        T = np.zeros((N, 4, 4))
        T[:, :3, :3] = R
        T[:, :3, 3] = p
        T[:, 3, 3] = 1.0
        J = np.zeros((N, 6, n))
        rev = self.revolute
        lin = np.cross(z, p[:, None, :] - o)
        J[:, :3, :] = np.where(rev[None, :, None], lin, z).transpose(0, 2, 1)
        J[:, 3:, :] = np.where(rev[None, :, None], z, 0.0).transpose(0, 2, 1)
        return T, J
