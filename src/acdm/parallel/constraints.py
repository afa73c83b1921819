"""Loop-closure equations of a closed-chain model and their Jacobian.

The unknowns are the joints ``q`` and the pose ``X_p`` of every platform (base frame).
Arc ``a`` (:class:`~acdm.parallel.model.Arc`) closes when its end frame
``E_a = X_r · C_a(q)`` (``X_r`` its piece's root, identity for the base piece) equals
``G_a = X_t · A_a`` (``X_t`` its target platform); its residual is the pose error

    ``e_a = [p(E_a) − p(G_a);  log(R(E_a) · R(G_a)ᵀ)]``     (6 per arc, base axes)

Six equations per arc are written for every mechanism; for a planar or spherical loop
some are dependent, which the rank-based mobility and the damped solver handle.

Jacobian: with joint velocities ``q̇`` and platform twists ``ξ_p = [v_p; ω_p]``
(velocity of the platform frame's origin and angular velocity, base axes),
``ė_a = R_r J_a q̇ + [I, −[e_a − x_r]×; 0, I] ξ_r − [I, −[g_a − x_t]×; 0, I] ξ_t`` with
``J_a`` the chain's geometric Jacobian at its end origin (chain-start axes), ``e_a``,
``g_a`` the two frames' origins and ``x_r``, ``x_t`` the platforms'. It is exact at a
solution (where the rotation error vanishes).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from acdm.ik.newton import Evaluation
from acdm.kinematics.compiled import CompiledChain
from acdm.kinematics.kernels import backend
from acdm.parallel.geometry import pose_error_batch, retract_pose, skew_batch
from acdm.parallel.model import BASE, ClosedChainModel

__all__ = ["RANK_TOL", "LoopEquations", "LoopProblem", "LoopState", "end_jacobian",
           "loop_equations", "null_space", "scaled_jacobian"]

RANK_TOL = 1e-8
"""Singular values below this times the largest count as zero (scaled Jacobians)."""

Array = NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class LoopState:
    """A configuration of the mechanism.

    Attributes:
        q: The full joint vector (every joint of the robot).
        X: Platform poses ``(P, 4, 4)`` in the base frame.
    """

    q: Array
    X: Array


@dataclass(frozen=True, eq=False)
class LoopEquations:
    """Residual and Jacobian of the chosen arcs at one configuration.

    Attributes:
        residual: ``(6k,)``: arc by arc, position error (length unit) then rotation
            error (rad).
        J_q: ``(6k, n)`` over the full joint vector.
        J_x: ``(6k, 6P)`` over the platform twists ``[v; ω]``, platform by platform.
        ends: Each arc's end frame ``(4, 4)`` in the base frame.
    """

    residual: Array
    J_q: Array
    J_x: Array
    ends: tuple[Array, ...]

    @property
    def err_pos(self) -> float:
        """Largest position error over the arcs (length unit)."""
        r = self.residual.reshape(-1, 6)
        return float(np.max(np.linalg.norm(r[:, :3], axis=1), initial=0.0))

    @property
    def err_rot(self) -> float:
        """Largest rotation error over the arcs (rad)."""
        r = self.residual.reshape(-1, 6)
        return float(np.max(np.linalg.norm(r[:, 3:], axis=1), initial=0.0))


def end_jacobian(chain: CompiledChain, q: Array) -> tuple[Array, Array]:
    """End frame ``(4, 4)`` and geometric Jacobian ``(6, n)`` of a compiled chain at
    ``q`` ``(n,)``, by the active kinematics kernels (numba when available; the same
    numbers as :meth:`~acdm.kinematics.compiled.CompiledChain.jacobian`)."""
    K = backend.active()
    qc = np.ascontiguousarray(q, dtype=np.float64)
    T = np.empty((4, 4))
    J = np.empty((6, chain.dof))
    if K.fk_one(chain.params, chain.free, qc, T) and K.jac_one(chain.params, chain.free, qc, J):
        return T, J
    return chain.jacobian(qc)  # pragma: no cover - the kernels accept a contiguous q


def loop_equations(model: ClosedChainModel, q: Array, X: Array,
                   arcs: Sequence[int] | None = None) -> LoopEquations:
    """Evaluate the loop-closure equations at joint values ``q`` (full vector) and
    platform poses ``X`` ``(P, 4, 4)``; ``arcs``: only these arcs' equations, in order."""
    chosen = list(range(len(model.arcs)) if arcs is None else arcs)
    k = len(chosen)
    P = model.n_platforms
    J_q = np.zeros((6 * k, model.n_joints))
    J_x = np.zeros((6 * k, 6 * P))
    if not k:
        return LoopEquations(np.zeros(0), J_q, J_x, ())
    Xall = np.concatenate([np.asarray(X, dtype=np.float64).reshape(P, 4, 4), np.eye(4)[None]])
    roots = np.array([model.arcs[a].root for a in chosen])  # BASE = -1: the identity
    targets = np.array([model.arcs[a].target for a in chosen])
    Xr, Xt = Xall[roots], Xall[targets]
    C = np.empty((k, 4, 4))
    for i, a in enumerate(chosen):
        arc = model.arcs[a]
        C[i], J = end_jacobian(arc.compiled, q[arc.index])
        R = Xr[i, :3, :3]
        J_q[6 * i:6 * i + 6, arc.index] += (R @ J.reshape(2, 3, -1)).reshape(6, -1)
    E = Xr @ C
    G = Xt @ model.anchor_stack[chosen]
    residual = pose_error_batch(E, G).reshape(-1)
    blocks = np.tile(np.eye(6), (k, 1, 1))
    blocks[:, :3, 3:] = -skew_batch(G[:, :3, 3] - Xt[:, :3, 3])
    roots_blocks = np.tile(np.eye(6), (k, 1, 1))
    roots_blocks[:, :3, 3:] = -skew_batch(E[:, :3, 3] - Xr[:, :3, 3])
    for i in range(k):
        t = int(targets[i])
        J_x[6 * i:6 * i + 6, 6 * t:6 * t + 6] -= blocks[i]
        if roots[i] != BASE:
            r = int(roots[i])
            J_x[6 * i:6 * i + 6, 6 * r:6 * r + 6] += roots_blocks[i]
    return LoopEquations(residual, J_q, J_x, tuple(E))


@dataclass(frozen=True, eq=False)
class LoopProblem:
    """The loop equations as a problem for :func:`~acdm.ik.newton.levenberg_marquardt`.

    Attributes:
        model: The closed-chain model.
        free: Indices into ``q`` of the joints solved for (the others stay fixed).
        platforms: Indices of the platforms solved for (the others stay fixed).
        arcs: Which arcs' equations to include (default: all).
    """

    model: ClosedChainModel
    free: tuple[int, ...]
    platforms: tuple[int, ...]
    arcs: tuple[int, ...] | None = None
    _col: Array = field(init=False, repr=False)
    _xcols: list[int] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        L = self.model.scale
        col = [L if self.model.joint_kinds[j] == "D" else 1.0 for j in self.free]
        col += [L, L, L, 1.0, 1.0, 1.0] * len(self.platforms)
        object.__setattr__(self, "_col", np.array(col))
        object.__setattr__(self, "_xcols", [6 * p + k for p in self.platforms for k in range(6)])

    @classmethod
    def all_platforms(cls, model: ClosedChainModel, free: Sequence[int]) -> LoopProblem:
        """The joints ``free`` and every platform solved for, every arc."""
        return cls(model, tuple(free), tuple(range(model.n_platforms)))

    def evaluate(self, state: LoopState) -> Evaluation:
        """Scaled residual and Jacobian (positions divided by the model's scale)."""
        eq = loop_equations(self.model, state.q, state.X, self.arcs)
        r = eq.residual
        J = np.concatenate([eq.J_q[:, list(self.free)], eq.J_x[:, self._xcols]], axis=1)
        row = np.tile([1.0 / self.model.scale] * 3 + [1.0] * 3, len(r) // 6)
        return Evaluation(r * row, J * row[:, None] * self._col[None, :], eq.err_pos,
                          eq.err_rot)

    def retract(self, state: LoopState, dx: Array) -> LoopState:
        """Apply a scaled step."""
        step = dx * self._col
        q = state.q.copy()
        n = len(self.free)
        q[list(self.free)] += step[:n]
        X = state.X.copy()
        for k, p in enumerate(self.platforms):
            X[p] = retract_pose(X[p], step[n + 6 * k:n + 6 * k + 6])
        return LoopState(q, X)


def scaled_jacobian(model: ClosedChainModel, q: Array, X: Array) -> Array:
    """The constraint Jacobian ``(6k, n_loop + 6P)``, dimensionless: columns are the
    loop joints (``model.leg_joints`` order) then each platform's twist ``[v; ω]``;
    position rows are divided by the model's scale, D-joint and ``v`` columns
    multiplied by it. Serial joints are left out: they move whole sub-mechanisms
    rigidly."""
    eq = loop_equations(model, q, X)
    L = model.scale
    cols = [L if model.joint_kinds[j] == "D" else 1.0 for j in model.leg_joints]
    J = np.concatenate([eq.J_q[:, list(model.leg_joints)] * np.array(cols),
                        eq.J_x * np.tile([L, L, L, 1.0, 1.0, 1.0], model.n_platforms)], axis=1)
    row = np.tile([1.0 / L] * 3 + [1.0] * 3, len(model.arcs))
    return np.asarray(J * row[:, None], dtype=np.float64)


def null_space(J: Array, rtol: float = RANK_TOL) -> tuple[int, Array]:
    """Rank of ``J`` and an orthonormal basis ``(n, n − rank)`` of its null space.

    >>> rank, N = null_space(np.array([[1.0, 0.0], [2.0, 0.0]]))
    >>> rank, N.round(12).tolist()
    (1, [[0.0], [1.0]])
    """
    n = J.shape[1]
    if J.size == 0:
        return 0, np.eye(n)
    _, s, Vt = np.linalg.svd(J)
    rank = int(np.sum(s > rtol * max(float(s[0]), 1e-300)))
    return rank, np.asarray(Vt[rank:].T, dtype=np.float64)
