"""Loop-closure equations of a closed-chain model and their Jacobian.

The unknowns of the closed part are the leg joints and the platform pose ``X`` (the
platform frame in the carrier frame). Leg ``i`` closes when its end frame
``E_i(q_i)`` equals ``G_i = X · A_i``; its residual is the pose error

    ``e_i = [p(E_i) − p(G_i);  log(R(E_i) · R(G_i)ᵀ)]``     (6 per loop, carrier axes)

Six equations per leg are written for every mechanism; for a planar or spherical one
some are dependent, which the rank-based mobility and the damped solver handle.

Jacobian: with joint velocities ``q̇`` and the platform twist ``ξ = [v; ω]`` (velocity
of the platform frame's origin and angular velocity, carrier axes),
``ė_i = J_i q̇_i − [I, −[g_i − x]×; 0, I] ξ`` with ``J_i`` the leg's geometric
Jacobian at its end origin, ``g_i`` the anchor point and ``x`` the platform origin.
It is exact at a solution (where the rotation error vanishes).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from acdm.ik.newton import Evaluation
from acdm.parallel.geometry import pose_error, retract_pose, skew
from acdm.parallel.model import ClosedChainModel

__all__ = ["RANK_TOL", "LoopEquations", "LoopProblem", "LoopState", "leg_problem", "loop_equations",
           "null_space", "scaled_jacobian"]

RANK_TOL = 1e-8
"""Singular values below this times the largest count as zero (scaled Jacobians)."""

Array = NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class LoopState:
    """A configuration of the closed part.

    Attributes:
        q: The full joint vector (every joint of the robot).
        X: Platform pose ``(4, 4)`` in the carrier frame.
    """

    q: Array
    X: Array


@dataclass(frozen=True, eq=False)
class LoopEquations:
    """Residual and Jacobian of every loop at one configuration.

    Attributes:
        residual: ``(6k,)``: leg by leg, position error (length unit) then rotation
            error (rad).
        J_q: ``(6k, n)`` over the full joint vector (zero columns off the legs).
        J_x: ``(6k, 6)`` over the platform twist ``[v; ω]``.
        ends: Each leg's end frame ``(4, 4)`` in the carrier frame.
    """

    residual: Array
    J_q: Array
    J_x: Array
    ends: tuple[Array, ...]

    @property
    def err_pos(self) -> float:
        """Largest position error over the legs (length unit)."""
        r = self.residual.reshape(-1, 6)
        return float(np.max(np.linalg.norm(r[:, :3], axis=1), initial=0.0))

    @property
    def err_rot(self) -> float:
        """Largest rotation error over the legs (rad)."""
        r = self.residual.reshape(-1, 6)
        return float(np.max(np.linalg.norm(r[:, 3:], axis=1), initial=0.0))


def loop_equations(model: ClosedChainModel, q: Array, X: Array,
                   legs: Sequence[int] | None = None) -> LoopEquations:
    """Evaluate the loop-closure equations at joint values ``q`` (full vector) and
    platform pose ``X``; ``legs``: only these legs' equations, in that order."""
    chosen = range(len(model.legs)) if legs is None else legs
    k = len(chosen)
    residual = np.zeros(6 * k)
    J_q = np.zeros((6 * k, model.n_joints))
    J_x = np.zeros((6 * k, 6))
    ends = []
    for i, leg_index in enumerate(chosen):
        leg = model.legs[leg_index]
        E, J = leg.compiled.jacobian(q[list(leg.joints)])
        G = X @ leg.anchor_matrix
        rows = slice(6 * i, 6 * i + 6)
        residual[rows] = pose_error(E, G)
        J_q[rows, list(leg.joints)] = J
        J_x[rows] = -np.eye(6)
        J_x[6 * i:6 * i + 3, 3:] = skew(G[:3, 3] - X[:3, 3])
        ends.append(E)
    return LoopEquations(residual, J_q, J_x, tuple(ends))


@dataclass(frozen=True, eq=False)
class LoopProblem:
    """The loop equations as a problem for :func:`~acdm.ik.newton.levenberg_marquardt`.

    Attributes:
        model: The closed-chain model.
        free: Indices into ``q`` of the joints solved for (the others stay fixed).
        platform: Whether the platform pose is solved for (else it stays fixed).
        legs: Which legs' equations to include (default: all).
    """

    model: ClosedChainModel
    free: tuple[int, ...]
    platform: bool = True
    legs: tuple[int, ...] | None = None
    _col: Array = field(init=False, repr=False)

    def __post_init__(self) -> None:
        L = self.model.scale
        col = [L if self.model.joint_kinds[j] == "D" else 1.0 for j in self.free]
        if self.platform:
            col += [L, L, L, 1.0, 1.0, 1.0]
        object.__setattr__(self, "_col", np.array(col))

    def evaluate(self, state: LoopState) -> Evaluation:
        """Scaled residual and Jacobian (positions divided by the model's scale)."""
        eq = loop_equations(self.model, state.q, state.X, self.legs)
        r, J_q, J_x = eq.residual, eq.J_q, eq.J_x
        J = J_q[:, list(self.free)]
        if self.platform:
            J = np.concatenate([J, J_x], axis=1)
        row = np.tile([1.0 / self.model.scale] * 3 + [1.0] * 3, len(r) // 6)
        res = r.reshape(-1, 6) if len(r) else np.zeros((0, 6))
        err_pos = float(np.max(np.linalg.norm(res[:, :3], axis=1), initial=0.0))
        err_rot = float(np.max(np.linalg.norm(res[:, 3:], axis=1), initial=0.0))
        return Evaluation(r * row, J * row[:, None] * self._col[None, :], err_pos, err_rot)

    def retract(self, state: LoopState, dx: Array) -> LoopState:
        """Apply a scaled step."""
        step = dx * self._col
        q = state.q.copy()
        n = len(self.free)
        q[list(self.free)] += step[:n]
        X = retract_pose(state.X, step[n:]) if self.platform else state.X
        return LoopState(q, X)


def leg_problem(model: ClosedChainModel, leg: int, fixed: Sequence[int] = ()) -> LoopProblem:
    """The equations of one leg with the platform pose given: unknowns are the leg's
    joints except ``fixed`` (indices into ``q``)."""
    free = tuple(j for j in model.legs[leg].joints if j not in set(fixed))
    return LoopProblem(model, free, platform=False, legs=(leg,))


def scaled_jacobian(model: ClosedChainModel, q: Array, X: Array) -> Array:
    """The constraint Jacobian ``(6k, n_legs + 6)``, dimensionless: columns are the leg
    joints (``model.leg_joints`` order) then the platform twist ``[v; ω]``; position
    rows are divided by the model's scale, D-joint and ``v`` columns multiplied by it."""
    eq = loop_equations(model, q, X)
    L = model.scale
    cols = [L if model.joint_kinds[j] == "D" else 1.0 for j in model.leg_joints]
    J = np.concatenate([eq.J_q[:, list(model.leg_joints)] * np.array(cols),
                        eq.J_x * np.array([L, L, L, 1.0, 1.0, 1.0])], axis=1)
    row = np.tile([1.0 / L] * 3 + [1.0] * 3, len(model.legs))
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
