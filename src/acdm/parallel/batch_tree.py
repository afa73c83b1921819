"""The loop equations in the spanning tree's coordinates, for a batch of starts.

:class:`~acdm.parallel.batch.BatchProblem` solves for the joints and every platform
pose, with six equations per arc. Here the platforms are not unknowns: each platform
``p`` sits where the arc it hangs on (:attr:`~acdm.parallel.model.ClosedChainModel.hangs`)
puts it, ``X_p = X_r · C_h(q) · A_h⁻¹``, so the hanging arcs close by construction and
only the other arcs' equations remain, over the free joints alone (the Delta with
parallelograms: 30 equations in 18 unknowns instead of 54 in 42). The solution set is
the same (every closed configuration is one of the tree's); each step is cheaper.

The Jacobian follows the platforms' twists ``Ξ_p = ∂[v_p; ω_p]/∂q`` (velocity of the
platform origin and angular velocity, base axes) down the tree, in piece order: for the
hanging arc's end ``e`` (root frame axes ``R_r``, geometric Jacobian ``J_h = [J_v; J_ω]``),
``Ξ_p = [I, −[x_p − x_r]×; 0, I] Ξ_r + [R_r J_v − [x_p − e]× R_r J_ω; R_r J_ω]``
(``Ξ_r = 0`` for the base piece). A remaining arc's residual then moves by
``R_r J_a q̇ + [I, −[e_a − x_r]×; 0, I] Ξ_r q̇ − [I, −[g_a − x_t]×; 0, I] Ξ_t q̇``, as in
:mod:`acdm.parallel.constraints`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from acdm.parallel.batch import arc_columns, arc_ends, platform_poses
from acdm.parallel.geometry import pose_error_batch, skew_batch
from acdm.parallel.model import BASE, ClosedChainModel

__all__ = ["TreeProblem"]

Array = NDArray[np.float64]


def _shift(d: Array, xi: Array) -> Array:
    """``[I, −[d]×; 0, I] · ξ`` for each row (``d`` ``(N, 3)``, ``ξ`` ``(N, 6, n)``): the
    twist's velocity moved by ``d`` (``v − d × ω``)."""
    out = xi.copy()
    out[:, :3] -= skew_batch(d) @ xi[:, 3:]
    return out


@dataclass(frozen=True, eq=False)
class TreeProblem:
    """The loop equations of the arcs no platform hangs on, over the joints ``free``
    (the platforms follow their hanging arcs; module docstring).

    Attributes:
        model: The closed-chain model.
        free: Indices into ``q`` of the joints solved for.
        arcs: The arcs whose equations are solved (default: every arc no platform
            hangs on).
    """

    model: ClosedChainModel
    free: tuple[int, ...]
    arcs: tuple[int, ...] | None = None
    _col: Array = field(init=False, repr=False)
    _cols: list[tuple[NDArray[np.int64], NDArray[np.int64]]] = field(init=False, repr=False)
    _chosen: tuple[int, ...] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        m = self.model
        L = m.scale
        object.__setattr__(self, "_col", np.array(
            [L if m.joint_kinds[j] == "D" else 1.0 for j in self.free]))
        object.__setattr__(self, "_cols", arc_columns(m, self.free))
        hanging = set(m.hangs)
        chosen = tuple(a for a in range(len(m.arcs)) if a not in hanging) \
            if self.arcs is None else tuple(self.arcs)
        object.__setattr__(self, "_chosen", chosen)

    @property
    def size(self) -> int:
        """Number of scaled unknowns (the free joints)."""
        return len(self._col)

    def starts(self, q: Array) -> Array:
        """The platform poses ``(N, P, 4, 4)`` of joint vectors ``q`` (the tree's)."""
        return platform_poses(self.model, q)

    def _jac(self, q: Array, a: int, Xr: Array, unknown_only: bool = True
             ) -> tuple[Array, Array]:
        """Arc ``a``'s end frames (base frame) and ``R_r J_a`` over the unknowns."""
        T, Ja = arc_ends(self.model, q, a)
        assert Ja is not None
        local, unknown = self._cols[a]
        out = np.zeros((len(q), 6, self.size))
        if len(local):
            R = Xr[:, :3, :3]
            Jl = Ja[:, :, local]
            out[:, :3, unknown] = R @ Jl[:, :3]
            out[:, 3:, unknown] = R @ Jl[:, 3:]
        return Xr @ T, out

    def evaluate(self, q: Array, X: Array) -> tuple[Array, Array, Array, Array]:
        """Scaled residuals ``(N, 6k)``, Jacobians ``(N, 6k, size)`` and the unscaled
        largest position and rotation errors ``(N,)`` each (``X`` is not read: the
        platforms are the tree's, :meth:`poses`)."""
        m = self.model
        N, k = len(q), len(self._chosen)
        eye = np.broadcast_to(np.eye(4), (N, 4, 4))
        xi: dict[int, Array] = {}
        X = np.empty((N, m.n_platforms, 4, 4))
        for piece in m.pieces[1:]:  # the platforms and their twists, down the tree
            p = piece.root
            h = m.hangs[p]
            arc = m.arcs[h]
            Xr = eye if arc.root == BASE else X[:, arc.root]
            E, JR = self._jac(q, h, Xr)
            X[:, p] = E @ np.linalg.inv(arc.anchor_matrix)
            Z = _shift(X[:, p, :3, 3] - E[:, :3, 3], JR)
            if arc.root != BASE:
                Z += _shift(X[:, p, :3, 3] - Xr[:, :3, 3], xi[arc.root])
            xi[p] = Z
        r = np.empty((N, 6 * k))
        J = np.empty((N, 6 * k, self.size))
        for i, a in enumerate(self._chosen):
            arc = m.arcs[a]
            Xr = eye if arc.root == BASE else X[:, arc.root]
            Xt = X[:, arc.target]
            E, block = self._jac(q, a, Xr)
            G = Xt @ arc.anchor_matrix
            r[:, 6 * i:6 * i + 6] = pose_error_batch(E, G)
            block -= _shift(G[:, :3, 3] - Xt[:, :3, 3], xi[arc.target])
            if arc.root != BASE:
                block += _shift(E[:, :3, 3] - Xr[:, :3, 3], xi[arc.root])
            J[:, 6 * i:6 * i + 6] = block
        res = r.reshape(N, k, 6)
        err_pos = np.max(np.linalg.norm(res[:, :, :3], axis=2), axis=1, initial=0.0)
        err_rot = np.max(np.linalg.norm(res[:, :, 3:], axis=2), axis=1, initial=0.0)
        row = np.tile([1.0 / m.scale] * 3 + [1.0] * 3, k)
        r *= row
        J *= row[:, None] * self._col
        return r, J, err_pos, err_rot

    def retract(self, q: Array, X: Array, dx: Array) -> tuple[Array, Array]:
        """The rows moved by scaled steps ``dx`` ``(N, size)`` (the platforms are left
        as they were: :meth:`poses` gives them)."""
        q2 = q.copy()
        q2[:, list(self.free)] += dx * self._col
        return q2, X

    def poses(self, q: Array, X: Array) -> Array:
        """The platform poses of joint vectors ``q``: the tree's."""
        return platform_poses(self.model, q)
