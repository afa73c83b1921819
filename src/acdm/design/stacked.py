"""Many numeric chains at many poses at once: frames, points and gravity torques.

The design search checks the IK solutions of a whole batch of candidates (one pose per
reached target); their chains differ but many share a shape (the same joint kinds and
as many bodies and modules). :class:`Stack` holds the rows of one shape — row ``r`` is
chain ``chains[r]`` at joint values ``Q[r]`` — and computes what
:class:`~acdm.design.numeric.NumericChain` computes for one chain (:meth:`moved_frames`,
:meth:`points`, :meth:`tool`, :meth:`gravload`, by the same formulas), with one numpy
call per joint instead of one per chain.

>>> from acdm.design.inventory import load_inventory
>>> from acdm.design.enumerate import enumerate_candidates
>>> from acdm.design.numeric import numeric_kit
>>> inv = load_inventory({"modules": {"Type2": 1, "Type3": 1}, "dof": 2})
>>> kit = numeric_kit(inv)
>>> chains = [kit.chain(c) for c in enumerate_candidates(inv)][:3]
>>> Q = np.array([[0.1, 0.2], [0.3, -0.4], [1.0, 2.0]])
>>> s = Stack(chains, Q)
>>> g = np.array([0.0, 0.0, -9.80665])
>>> bool(np.allclose(s.gravload(g, 2.0, np.zeros(3))[1],
...                  chains[1].gravload(Q[1:2], g, 2.0, np.zeros(3))[0], atol=1e-12))
True
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from acdm.design.numeric import METRES, NumericChain
from acdm.kinematics.kernels.layout import KIND_D, KIND_R

__all__ = ["Stack", "shape_key"]

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]


def shape_key(chain: NumericChain) -> tuple[bytes, int, int]:
    """What rows of one :class:`Stack` share: the joint kinds and the numbers of bodies
    and modules."""
    return chain.kinds.tobytes(), chain.body_joint.shape[0], chain.junction_joint.shape[0]


class Stack:
    """Rows ``(chains[r], Q[r])`` of chains of one :func:`shape_key`.

    Args:
        chains: ``N`` chains of one shape (one may appear in several rows).
        Q: ``(N, n)`` joint values.
    """

    def __init__(self, chains: Sequence[NumericChain], Q: Array) -> None:
        first = chains[0]
        self.kinds, self.unit = first.kinds, first.unit
        self.Q = np.asarray(Q, dtype=np.float64).reshape(len(chains), first.dof)
        self.consts = np.stack([c.consts for c in chains])
        self.body_joint = np.stack([c.body_joint for c in chains])
        self.body_local = np.stack([c.body_local for c in chains])
        self.body_mass = np.stack([c.body_mass for c in chains])
        self.junction_joint = np.stack([c.junction_joint for c in chains])
        self.junction_local = np.stack([c.junction_local for c in chains])
        self.tool_local = np.stack([c.tool_local for c in chains])
        self.frames = self._moved_frames()

    def _moved_frames(self) -> Array:
        """``(N, n + 1, 4, 4)``: the base frame, then each joint's z-axis frame after its
        motion (:meth:`NumericChain.moved_frames`)."""
        Q, kinds = self.Q, self.kinds
        N, n = Q.shape
        out = np.empty((N, n + 1, 4, 4))
        out[:, 0] = np.eye(4)
        T = self.consts[:, 0]
        for j in range(n):
            Z = np.zeros((N, 4, 4))
            Z[:, 3, 3] = 1.0
            if kinds[j] == KIND_R:
                c, s = np.cos(Q[:, j]), np.sin(Q[:, j])
                Z[:, 0, 0], Z[:, 0, 1], Z[:, 1, 0], Z[:, 1, 1] = c, -s, s, c
                Z[:, 2, 2] = 1.0
            else:
                Z[:, 0, 0] = Z[:, 1, 1] = Z[:, 2, 2] = 1.0
                Z[:, 2, 3] = Q[:, j]
            out[:, j + 1] = T @ Z
            T = out[:, j + 1] @ self.consts[:, j + 1]
        return out

    def points(self, joint: IntArray, local: Array) -> Array:
        """World positions ``(N, K, 3)`` of points ``local`` ``(N, K, 3)`` given in the
        moved frames of joints ``joint`` ``(N, K)`` (−1: the base)."""
        F = self.frames[np.arange(joint.shape[0])[:, None], joint + 1]   # (N, K, 4, 4)
        out: Array = np.einsum("nkij,nkj->nki", F[..., :3, :3], local) + F[..., :3, 3]
        return out

    def tool(self) -> Array:
        """``(N, 4, 4)`` tool poses."""
        out: Array = self.frames[:, -1] @ self.tool_local
        return out

    def box_points(self) -> Array:
        """``(N, M + 2, 3)``: the base origin, every module's output frame and the tool
        origin (what the workspace box holds)."""
        N = self.Q.shape[0]
        mods = self.points(self.junction_joint, self.junction_local)
        out: Array = np.concatenate([np.zeros((N, 1, 3)), mods, self.tool()[:, None, :3, 3]],
                                    axis=1)
        return out

    def gravload(self, gravity: Array, payload_kg: float = 0.0,
                 payload_com: Array | None = None) -> Array:
        """Gravity torques (N·m) / forces (N) ``(N, n)``
        (:meth:`NumericChain.gravload`)."""
        frames = self.frames
        N, n = self.Q.shape
        metres = METRES[self.unit]
        joint, local, mass = self.body_joint, self.body_local, self.body_mass
        if payload_kg > 0:
            com = np.zeros(3) if payload_com is None else payload_com
            tip = np.einsum("nij,j->ni", self.tool_local[:, :3, :3], com) \
                + self.tool_local[:, :3, 3]
            joint = np.concatenate([joint, np.full((N, 1), n - 1, dtype=np.int64)], axis=1)
            local = np.concatenate([local, tip[:, None]], axis=1)
            mass = np.concatenate([mass, np.full((N, 1), payload_kg)], axis=1)
        c = self.points(joint, local) * metres                        # (N, B, 3) m
        weight = -mass[..., None] * gravity                           # (N, B, 3) N
        z, o = frames[:, 1:, :3, 2], frames[:, 1:, :3, 3] * metres     # (N, n, 3)
        moved = (joint[:, None, :] >= np.arange(n)[None, :, None]).astype(float)  # (N,n,B)
        force = np.einsum("njb,nbk->njk", moved, weight)              # (N, n, 3)
        moment = np.einsum("njb,nbk->njk", moved, np.cross(c, weight))
        tau: Array = np.einsum("njk,njk->nj", z, moment - np.cross(o, force))
        prismatic = self.kinds == KIND_D
        if prismatic.any():
            tau[:, prismatic] = np.einsum("njk,njk->nj", z[:, prismatic],
                                          force[:, prismatic])
        return tau
