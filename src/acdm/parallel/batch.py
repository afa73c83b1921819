"""The loop-closure Newton of :mod:`acdm.parallel.fk` for many starts at once.

The same equations (:mod:`acdm.parallel.constraints`), the same scaling and the same
damped Newton rules as :func:`acdm.ik.newton.levenberg_marquardt` — a damping per
start that shrinks tenfold after a step that lowers the residual and grows tenfold
after one that does not, convergence when the largest position error ≤ ``tol``
(length unit) and the largest rotation error ≤ ``tol`` (rad), then up to
:data:`~acdm.ik.newton.POLISH_STEPS` polishing steps while each still halves the
residual — but every start of a batch is one row of ``(N, …)`` arrays: each arc's end
frames and Jacobians come from the compiled batch kernels
(:mod:`acdm.kinematics.kernels`), the steps from one batched damped solve
(:func:`acdm.ik.damped.damped_solve`). A start leaves the batch when it has converged
or stalled. Written here rather than by a library because the unknowns include
platform poses (retracted on SE(3)) and every row keeps its own damping; scipy's
``least_squares`` solves one problem per call, which is what this replaces.

``modes="all"`` (:mod:`acdm.parallel.modes`) runs its random starts through it.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np
from numpy.typing import NDArray
from scipy.spatial.transform import Rotation

from acdm.ik.damped import damped_solve
from acdm.ik.newton import POLISH_STEPS
from acdm.kinematics.kernels import backend
from acdm.parallel.fk import Assembly, finish
from acdm.parallel.geometry import pose_error_batch, skew_batch
from acdm.parallel.limits import Limits
from acdm.parallel.model import BASE, ClosedChainModel

__all__ = ["BatchOutcome", "BatchProblem", "Problem", "arc_columns", "arc_ends", "close_all",
           "forward_batch", "platform_poses", "random_joints", "random_starts", "solve_batch",
           "twist_block"]

Array = NDArray[np.float64]
Mask = NDArray[np.bool_]


def arc_ends(model: ClosedChainModel, q: Array, a: int, jacobian: bool = True
             ) -> tuple[Array, Array | None]:
    """Arc ``a``'s end frames ``(N, 4, 4)`` (its root's frame) and geometric Jacobians
    ``(N, 6, n_a)`` (root-frame axes; ``None`` unless asked) for joint vectors ``q``
    ``(N, n_joints)``."""
    K = backend.active()
    arc = model.arcs[a]
    c = arc.compiled
    qa = np.ascontiguousarray(q[:, arc.index])
    T = np.empty((len(qa), 4, 4))
    ok = K.fk_batch(c.params, c.free, qa, T)
    J = None
    if jacobian:
        J = np.empty((len(qa), 6, c.dof))
        ok = ok and K.jac_batch(c.params, c.free, qa, J)
    if not ok:  # a non-finite value in a row (a diverged start): numpy marks it with nan
        T, J_np = c.fk_jacobian(np.where(np.isfinite(qa), qa, 0.0))
        bad = ~np.all(np.isfinite(qa), axis=1)
        T[bad], J_np[bad] = np.nan, np.nan
        J = J_np if jacobian else None
    return T, J


def arc_columns(model: ClosedChainModel, free: Sequence[int]
                ) -> list[tuple[NDArray[np.int64], NDArray[np.int64]]]:
    """For each arc of ``model``, its joints among ``free``: the columns they have in
    the arc's own Jacobian and the columns of the unknowns (their places in ``free``),
    as two equal-length index arrays (empty for an arc with no free joint)."""
    where = {j: i for i, j in enumerate(free)}
    cols = []
    for arc in model.arcs:
        pairs = [(k, where[j]) for k, j in enumerate(arc.joints) if j in where]
        cols.append((np.array([p[0] for p in pairs], dtype=np.int64),
                     np.array([p[1] for p in pairs], dtype=np.int64)))
    return cols


def platform_poses(model: ClosedChainModel, q: Array, choice: Array | None = None) -> Array:
    """:meth:`~acdm.parallel.model.ClosedChainModel.platform_poses` of a batch: every
    platform where one of its arcs puts it, ``(N, P, 4, 4)``; ``choice`` ``(N, P)``:
    the arc per row and platform (default: its hanging arc)."""
    N = len(q)
    X = np.tile(np.eye(4), (N, model.n_platforms, 1, 1))
    for piece in model.pieces[1:]:
        p = piece.root
        arcs = np.full(N, model.hangs[p]) if choice is None else choice[:, p]
        for a in np.unique(arcs):
            rows = np.nonzero(arcs == a)[0]
            arc = model.arcs[int(a)]
            T, _ = arc_ends(model, q[rows], int(a), jacobian=False)
            root = np.eye(4) if arc.root == BASE else X[rows, arc.root]
            X[rows, p] = root @ T @ np.linalg.inv(arc.anchor_matrix)
    return X


def random_joints(model: ClosedChainModel, q_given: Array, q_reference: Array, n: int,
                  rng: np.random.Generator) -> Array:
    """``n`` random joint vectors ``(n, n_joints)``: passive R joints uniform in [−π, π],
    passive D joints the reference's plus a normal spread of 0.2 of the scale, the
    actuated ones from ``q_given``."""
    q = np.tile(q_reference, (n, 1))
    act = list(model.actuated_joints)
    q[:, act] = q_given[act]
    for j in model.passive_joints:
        if model.joint_kinds[j] == "R":
            q[:, j] = rng.uniform(-math.pi, math.pi, n)
        else:
            q[:, j] += rng.normal(0.0, 0.2 * model.scale, n)
    return q


def random_starts(model: ClosedChainModel, q_given: Array, q_reference: Array, n: int,
                  rng: np.random.Generator, offset: int = 0) -> tuple[Array, Array]:
    """:func:`acdm.parallel.fk.random_start` for ``n`` rows: passive R joints uniform in
    [−π, π], passive D joints the reference's plus a normal spread of 0.2 of the scale,
    the actuated ones from ``q_given``; every platform where its ``k``-th leg
    (cyclically, ``k = offset …``) puts it."""
    q = random_joints(model, q_given, q_reference, n, rng)
    k = np.arange(offset, offset + n)
    choice = np.stack([np.array(model.arcs_of(p))[k % len(model.arcs_of(p))]
                       for p in range(model.n_platforms)], axis=1)
    return q, platform_poses(model, q, choice)


@dataclass(frozen=True)
class BatchOutcome:
    """Where each start stopped.

    Attributes:
        q: ``(N, n_joints)`` joint vectors.
        X: ``(N, P, 4, 4)`` platform poses (base frame).
        err_pos: ``(N,)`` largest loop position errors (length unit).
        err_rot: ``(N,)`` largest loop rotation errors (rad).
        iterations: ``(N,)`` steps tried.
        converged: ``(N,)`` both errors ≤ tol.
    """

    q: Array
    X: Array
    err_pos: Array
    err_rot: Array
    iterations: NDArray[np.int64]
    converged: Mask


class Problem(Protocol):
    """What :func:`solve_batch` solves: scaled residuals and Jacobians of a batch, and
    the retraction of a batch of scaled steps."""

    @property
    def size(self) -> int:
        """Number of scaled unknowns."""
        ...

    def evaluate(self, q: Array, X: Array) -> tuple[Array, Array, Array, Array]:
        """Residuals, Jacobians, largest position and rotation errors."""
        ...

    def retract(self, q: Array, X: Array, dx: Array) -> tuple[Array, Array]:
        """The rows moved by the steps."""
        ...

    def poses(self, q: Array, X: Array) -> Array:
        """The platform poses of the rows where the solver stops."""
        ...


@dataclass(frozen=True, eq=False)
class BatchProblem:
    """The loop equations of every arc for a batch (the batched
    :class:`~acdm.parallel.constraints.LoopProblem`).

    Attributes:
        model: The closed-chain model.
        free: Indices into ``q`` of the joints solved for.
        platforms: Indices of the platforms solved for.
        arcs: Which arcs' equations to include (default: all).
    """

    model: ClosedChainModel
    free: tuple[int, ...]
    platforms: tuple[int, ...]
    arcs: tuple[int, ...] | None = None
    _col: Array = field(init=False, repr=False)
    _cols: list[tuple[NDArray[np.int64], NDArray[np.int64]]] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        m = self.model
        L = m.scale
        col = [L if m.joint_kinds[j] == "D" else 1.0 for j in self.free]
        col += [L, L, L, 1.0, 1.0, 1.0] * len(self.platforms)
        object.__setattr__(self, "_col", np.array(col))
        object.__setattr__(self, "_cols", arc_columns(m, self.free))

    @property
    def size(self) -> int:
        """Number of scaled unknowns."""
        return len(self._col)

    def evaluate(self, q: Array, X: Array) -> tuple[Array, Array, Array, Array]:
        """Scaled residuals ``(N, 6k)``, Jacobians ``(N, 6k, size)`` and the unscaled
        largest position and rotation errors ``(N,)`` each."""
        m = self.model
        chosen = range(len(m.arcs)) if self.arcs is None else self.arcs
        N, k = len(q), len(chosen)
        L = m.scale
        r = np.empty((N, 6 * k))
        J = np.zeros((N, 6 * k, self.size))
        nf = len(self.free)
        xcol = {p: nf + 6 * i for i, p in enumerate(self.platforms)}
        eye = np.eye(4)
        for i, a in enumerate(chosen):
            arc = m.arcs[a]
            T, Ja = arc_ends(m, q, a)
            assert Ja is not None
            Xr = np.broadcast_to(eye, (N, 4, 4)) if arc.root == BASE else X[:, arc.root]
            Xt = X[:, arc.target]
            E = Xr @ T
            G = Xt @ arc.anchor_matrix
            rows = slice(6 * i, 6 * i + 6)
            r[:, rows] = pose_error_batch(E, G)
            local, unknown = self._cols[a]
            if len(local) and arc.root == BASE:  # the base frame: no turn
                J[:, rows, unknown] = Ja[:, :, local]
            elif len(local):
                R = Xr[:, :3, :3]
                Jl = Ja[:, :, local]
                J[:, 6 * i:6 * i + 3, unknown] = R @ Jl[:, :3]
                J[:, 6 * i + 3:6 * i + 6, unknown] = R @ Jl[:, 3:]
            if arc.target in xcol:
                c = xcol[arc.target]
                J[:, rows, c:c + 6] -= twist_block(G[:, :3, 3] - Xt[:, :3, 3])
            if arc.root != BASE and arc.root in xcol:
                c = xcol[arc.root]
                J[:, rows, c:c + 6] += twist_block(E[:, :3, 3] - Xr[:, :3, 3])
        res = r.reshape(N, k, 6)
        err_pos = np.max(np.linalg.norm(res[:, :, :3], axis=2), axis=1)
        err_rot = np.max(np.linalg.norm(res[:, :, 3:], axis=2), axis=1)
        row = np.tile([1.0 / L] * 3 + [1.0] * 3, k)
        r *= row
        J *= row[:, None] * self._col
        return r, J, err_pos, err_rot

    def retract(self, q: Array, X: Array, dx: Array) -> tuple[Array, Array]:
        """The rows moved by scaled steps ``dx`` ``(N, size)``."""
        step = dx * self._col
        q2 = q.copy()
        nf = len(self.free)
        q2[:, list(self.free)] += step[:, :nf]
        X2 = X.copy()
        for i, p in enumerate(self.platforms):
            xi = step[:, nf + 6 * i:nf + 6 * i + 6]
            X2[:, p, :3, :3] = Rotation.from_rotvec(xi[:, 3:]).as_matrix() @ X[:, p, :3, :3]
            X2[:, p, :3, 3] = X[:, p, :3, 3] + xi[:, :3]
        return q2, X2

    def poses(self, q: Array, X: Array) -> Array:
        """The platform poses: the unknowns themselves."""
        return X


def twist_block(d: Array) -> Array:
    """``[I, −[d]×; 0, I]`` for each row of ``d`` ``(N, 3)``: ``(N, 6, 6)``."""
    out = np.tile(np.eye(6), (len(d), 1, 1))
    out[:, :3, 3:] = -skew_batch(d)
    return out


def solve_batch(problem: Problem, q: Array, X: Array, *, tol: float,
                max_iterations: int = 100) -> BatchOutcome:
    """Damped Newton from every row of ``(q, X)`` (see the module docstring)."""
    q, X = np.array(q, dtype=np.float64), np.array(X, dtype=np.float64)
    N = len(q)
    r, J, ep, er = problem.evaluate(q, X)
    iterations = np.zeros(N, dtype=np.int64)
    if problem.size == 0 or N == 0:
        return BatchOutcome(q, problem.poses(q, X), ep, er, iterations, np.maximum(ep, er) <= tol)
    cost = np.einsum("ij,ij->i", r, r)
    scale = 1.0 + np.max(np.einsum("nij,nij->nj", J, J), axis=1)
    mu = 1e-8 * scale
    polish = np.zeros(N, dtype=np.int64)
    slow = np.zeros(N, dtype=np.int64)
    running = np.ones(N, dtype=bool)
    while True:
        err = np.maximum(ep, er)
        running &= ~((err <= tol) & ((polish >= POLISH_STEPS) | (cost == 0.0)))
        running &= iterations < max_iterations
        idx = np.nonzero(running)[0]
        if not len(idx):
            break
        iterations[idx] += 1
        dx = -damped_solve(J[idx], r[idx], mu[idx])
        cq, cX = problem.retract(q[idx], X[idx], dx)
        nr, nJ, nep, ner = problem.evaluate(cq, cX)
        ncost = np.einsum("ij,ij->i", nr, nr)
        better = np.isfinite(ncost) & (ncost < cost[idx])
        acc, rej = idx[better], idx[~better]
        # accepted steps (the rules of levenberg_marquardt)
        halved = ncost[better] <= 0.25 * cost[acc]
        crept = ncost[better] > cost[acc] * (1.0 - 1e-9)
        slow[acc] = np.where(crept, slow[acc] + 1, 0)
        q[acc], X[acc], r[acc], J[acc] = cq[better], cX[better], nr[better], nJ[better]
        cost[acc], ep[acc], er[acc] = ncost[better], nep[better], ner[better]
        ok = np.maximum(ep[acc], er[acc]) <= tol
        running[acc[(slow[acc] >= 5) & ~ok]] = False  # creeping to a non-solution
        mu[acc] = np.maximum(mu[acc] / 10.0, 1e-15 * scale[acc])
        polish[acc] = np.where(ok, np.where(halved, polish[acc] + 1, POLISH_STEPS), polish[acc])
        # rejected steps
        done = np.maximum(ep[rej], er[rej]) <= tol  # converged, nothing left to polish
        running[rej[done]] = False
        rej = rej[~done]
        mu[rej] *= 10.0
        running[rej[mu[rej] > 1e12 * scale[rej]]] = False  # stalled: a local minimum
    return BatchOutcome(q, problem.poses(q, X), ep, er, iterations, np.maximum(ep, er) <= tol)


def close_all(model: ClosedChainModel, q: Array, X: Array, *, tol: float,
              max_iterations: int = 100) -> BatchOutcome:
    """Every passive joint and every platform solved for, from each row."""
    problem = BatchProblem(model, model.passive_joints, tuple(range(model.n_platforms)))
    return solve_batch(problem, q, X, tol=tol, max_iterations=max_iterations)


def assembly(model: ClosedChainModel, out: BatchOutcome, i: int, near: Array,
             limits: Limits | None) -> Assembly:
    """Row ``i`` of a batch as :func:`acdm.parallel.fk.forward` returns a solution."""
    a = Assembly(out.q[i], out.X[i], float(out.err_pos[i]), float(out.err_rot[i]),
                 bool(out.converged[i]), int(out.iterations[i]))
    return finish(model, a, near, limits)


def forward_batch(model: ClosedChainModel, q_given: Array,
                  starts: Sequence[tuple[Array, Array]], *, tol: float = 1e-9,
                  max_iterations: int = 100, limits: Limits | None = None) -> list[Assembly]:
    """:func:`acdm.parallel.fk.forward` with every start solved in one batch (the same
    steps, start by start, up to rounding)."""
    if not starts:
        return []
    act = list(model.actuated_joints)
    q = np.array([s[0] for s in starts], dtype=np.float64)
    q[:, act] = q_given[act]
    X = np.array([model.follow(q[i], s[0], s[1]) for i, s in enumerate(starts)])
    out = close_all(model, q, X, tol=tol, max_iterations=max_iterations)
    near = starts[0][0]
    return [assembly(model, out, i, near, limits) for i in range(len(starts))]
