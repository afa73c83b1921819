"""The numerical IK solver: a base class whose loop calls :meth:`IKSolver.step`.

The loop solves a whole batch of targets at once (numpy over the targets, no Python
loop over them). Each target runs attempts: from its start ``q0``, then from restarts
spread over the joint ranges (attempt ``k`` from point ``k`` of the target's own
quasi-random sequence, :func:`acdm.ik.ranges.draw`), until its error is within
tolerance, its attempt stalls or runs out of iterations, or its restarts are used up.
A method is a small subclass that implements :meth:`IKSolver.step` (see
:mod:`acdm.ik.lm`).

Units: the error and the Jacobian are made dimensionless before they meet — position
rows are divided by ``problem.length_scale`` (the robot's reach), so that 1 mm and
1 mrad weigh alike on a 1 m arm, and the steps are taken in dimensionless joint
variables — a prismatic joint's column is multiplied by the same length
(:attr:`IKProblem.joint_scale`), so that a damping ``λ`` acts alike on a rotary and a
prismatic joint (without it a prismatic column is ~1/reach of a rotary one and any
``λ`` large enough for the rotary joints freezes the prismatic ones). Tolerances are in
the robot's own units.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from acdm.ik.error import masked_errors, pose_error
from acdm.ik.ranges import draw, lattice, offsets, wrap
from acdm.ik.revision import count_changes
from acdm.ik.seeds import StartTable
from acdm.kinematics.compiled import CompiledChain

__all__ = ["IKProblem", "IKSolver", "IKState", "RawSolution"]

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]
BoolArray = NDArray[np.bool_]

#: An attempt has stalled when its cost fell by less than this fraction over
#: :data:`STALL_WINDOW` iterations.
STALL_DECREASE = 1e-2
STALL_WINDOW = 5
#: An attempt has reached a stationary point (a local minimum that is no solution)
#: when ``|J̃ᵀẽ| ≤ STATIONARY · |ẽ|`` on the scaled, weighted Jacobian and error.
STATIONARY = 1e-8
#: The loop stops a target when its errors are below this fraction of the tolerance, so
#: that the final check by the reference forward kinematics has a margin.
MARGIN = 0.5


@dataclass(frozen=True, eq=False)
class IKProblem:
    """What the solver needs, already checked and in the solver's form.

    Attributes:
        kernel: The compiled chain of the end effector's branch.
        lower: ``(n,)`` lower joint limits of the branch's joints.
        upper: ``(n,)`` upper joint limits.
        weights: ``(6,)`` error weights (the mask), ``≥ 0``, not all zero.
        length_scale: Characteristic length (length unit), > 0.
        tol_pos: Position tolerance (length unit).
        tol_rot: Rotation tolerance (rad).
        max_iterations: Iterations per attempt.
        restarts: Random restarts after the first attempt.
        seed: Seed of the restart points (each target's offset is drawn from
            ``default_rng([seed, target index])``, :func:`acdm.ik.ranges.offsets`).
        starts: The table of first starts (:mod:`acdm.ik.seeds`), for the compiled
            solver's targets without ``q0`` (``None``: made from the chain when needed).
    """

    kernel: CompiledChain
    lower: Array
    upper: Array
    weights: Array
    length_scale: float
    tol_pos: float
    tol_rot: float
    max_iterations: int
    restarts: int
    seed: int
    starts: StartTable | None = None

    @property
    def weights_tuple(self) -> tuple[float, ...]:
        """:attr:`weights` as a tuple."""
        return tuple(float(w) for w in self.weights)

    @property
    def row_scale(self) -> Array:
        """``(6,)`` factors giving the weighted, dimensionless error rows."""
        units = np.array([1.0 / self.length_scale] * 3 + [1.0] * 3)
        scale: Array = units * np.sqrt(self.weights)
        return scale

    @property
    def joint_scale(self) -> Array:
        """``(n,)`` joint variable units: 1 (rad) for a rotary joint, ``length_scale``
        for a prismatic one; ``dq = joint_scale · dq̃`` for a dimensionless step ``dq̃``."""
        return np.where(self.revolute, 1.0, self.length_scale).astype(np.float64)

    @property
    def revolute(self) -> BoolArray:
        """``(n,)`` True for a rotary joint (its range is wrapped, see
        :mod:`acdm.ik.ranges`)."""
        return np.asarray(self.kernel.revolute, dtype=bool)


@dataclass
class IKState:
    """The mutable state of a batch solve (arrays over the ``N`` targets).

    ``indices`` are the targets' global indices (for the restart points, ``phi``
    their offsets, drawn at the first restart);
    ``q, T, J, e, E`` are the current point (joint values, pose, Jacobian, error and
    cost ``½|ẽ|²`` of the scaled, weighted error ``ẽ``); ``lam`` a method's damping.
    A method's :meth:`IKSolver.step` updates them for the targets it is given and
    sets ``stalled`` for an attempt that cannot go on.
    """

    targets: Array
    indices: IntArray
    q: Array
    T: Array
    J: Array
    e: Array
    E: Array
    lam: Array
    stalled: BoolArray
    extra: dict[str, Array] = field(default_factory=dict)
    phi: dict[int, Array] = field(default_factory=dict)


@dataclass(frozen=True, eq=False)
class RawSolution:
    """What the loop found, per target (before the final check by forward kinematics)."""

    q: Array
    converged: BoolArray
    iterations: IntArray
    restarts: IntArray


@dataclass
class _Book:
    """Per target: the best point so far (lowest cost; the solution once converged)."""

    q: Array
    E: Array
    done: BoolArray
    active: BoolArray

    def record(self, state: IKState, idx: IntArray, converged: BoolArray) -> None:
        better = idx[state.E[idx] < self.E[idx]]
        self.E[better], self.q[better] = state.E[better], state.q[better]
        conv = idx[converged]
        self.q[conv] = state.q[conv]
        self.done[conv] = True
        self.active[conv] = False


class IKSolver:
    """Base class: the batch loop with restarts. Subclasses implement :meth:`step`.

    Attributes:
        name: Short name of the method.
        problem: The problem being solved.
        scale: ``(6,)`` task-space row factors (:attr:`IKProblem.row_scale`).
        joint_scale: ``(n,)`` joint-space column factors (:attr:`IKProblem.joint_scale`).
    """

    name = "base"

    def __init__(self, problem: IKProblem) -> None:
        self.problem = problem
        self.scale = problem.row_scale
        self.joint_scale = problem.joint_scale
        self.revolute = problem.revolute
        self.alpha = lattice(problem.kernel.n)

    # -- what a method provides ------------------------------------------------------

    def initial_damping(self, E: Array) -> Array:
        """Damping of fresh attempts whose starts have costs ``E`` ``(M,)``."""
        return np.full(E.shape, 1e-3)

    def step(self, state: IKState, idx: IntArray) -> None:
        """Advance the targets ``idx`` by one iteration (update ``state`` in place)."""
        raise NotImplementedError

    # -- shared helpers ----------------------------------------------------------------

    def evaluate(self, q: Array, targets: Array) -> tuple[Array, Array, Array, Array]:
        """``(T, J, e, E)`` at ``q`` for ``targets`` (both batched)."""
        T, J = self.problem.kernel.fk_jacobian(q)
        e = pose_error(T, targets)
        E = 0.5 * np.sum((e * self.scale) ** 2, axis=-1)
        return T, J, e, E

    def clip(self, q: Array) -> Array:
        """``q`` brought into the ranges: rotary values by whole turns where that lands
        inside, else clipped (:func:`acdm.ik.ranges.wrap`)."""
        return wrap(q, self.problem.lower, self.problem.upper, self.revolute)

    def converged(self, e: Array) -> BoolArray:
        """Whether errors ``e`` (``(M, 6)``) are within the tolerances, with margin."""
        p = self.problem
        ep, er = masked_errors(e, p.weights)
        ok: BoolArray = (ep <= MARGIN * p.tol_pos) & (er <= MARGIN * p.tol_rot)
        return ok

    def mark_stationary(self, state: IKState, idx: IntArray) -> None:
        """Flag as stalled the targets ``idx`` whose gradient has vanished."""
        ew = state.e[idx] * self.scale
        Jw = state.J[idx] * self.scale[:, None] * self.joint_scale
        g = np.einsum("mij,mi->mj", Jw, ew)
        flat = np.linalg.norm(g, axis=-1) <= STATIONARY * np.linalg.norm(ew, axis=-1)
        state.stalled[idx[flat]] = True

    def random_q(self, state: IKState, index: int, attempt: int) -> Array:
        """The start of attempt ``attempt`` of target ``index`` (global): point
        ``attempt`` of its sequence (:func:`acdm.ik.ranges.draw`), which depends only on
        the seed and ``index``, not on how the batch is split."""
        p = self.problem
        phi = state.phi.get(index)
        if phi is None:
            phi = state.phi[index] = offsets(p.seed, index, p.kernel.n)
        return draw(phi, attempt, self.alpha, p.lower, p.upper)

    # -- the loop ----------------------------------------------------------------------

    def solve(self, targets: Array, q0: Array, indices: IntArray) -> RawSolution:
        """Solve ``targets`` ``(N, 4, 4)`` from ``q0`` ``(N, n)``.

        Args:
            targets: Valid rigid transforms (checked by the caller).
            q0: Start points (brought into the ranges here, :meth:`clip`).
            indices: ``(N,)`` global index of each target (for the restart draws).
        """
        p = self.problem
        N = targets.shape[0]
        q = self.clip(np.asarray(q0, dtype=np.float64).reshape(N, p.kernel.dof))
        T, J, e, E = self.evaluate(q, targets)
        state = IKState(targets, np.asarray(indices, dtype=np.int64), q, T, J, e, E,
                        self.initial_damping(E), np.zeros(N, dtype=bool))
        book = _Book(q.copy(), E.copy(), np.zeros(N, dtype=bool), np.ones(N, dtype=bool))
        book.record(state, np.arange(N), self.converged(e))
        iterations = np.zeros(N, dtype=np.int64)
        attempt = np.zeros(N, dtype=np.int64)
        in_attempt = np.zeros(N, dtype=np.int64)
        window_E = E.copy()
        while np.any(book.active):
            idx = np.flatnonzero(book.active)
            self.step(state, idx)
            iterations[idx] += 1
            in_attempt[idx] += 1
            ok = self.converged(state.e[idx])
            book.record(state, idx, ok)
            # stalled: a vanished gradient, or too little progress over a window
            self.mark_stationary(state, idx[~ok])
            check = idx[~ok & (in_attempt[idx] % STALL_WINDOW == 0)]
            state.stalled[check[state.E[check] > (1.0 - STALL_DECREASE) * window_E[check]]] = True
            window_E[check] = state.E[check]
            ended = idx[~ok & (state.stalled[idx] | (in_attempt[idx] >= p.max_iterations))]
            book.active[ended[attempt[ended] >= p.restarts]] = False
            again = ended[attempt[ended] < p.restarts]
            if again.size:
                attempt[again] += 1
                self.restart(state, again, attempt[again])
                in_attempt[again] = 0
                window_E[again] = state.E[again]
                book.record(state, again, self.converged(state.e[again]))
        return RawSolution(book.q, book.done, iterations, attempt)

    def restart(self, state: IKState, idx: IntArray, attempts: IntArray) -> None:
        """Move targets ``idx`` to the start points of their attempts ``attempts``."""
        q = np.array([self.random_q(state, int(i), int(a))
                      for i, a in zip(state.indices[idx], attempts, strict=True)])
        T, J, e, E = self.evaluate(q, state.targets[idx])
        state.q[idx], state.T[idx], state.J[idx], state.e[idx], state.E[idx] = q, T, J, e, E
        state.lam[idx] = self.initial_damping(E)
        state.stalled[idx] = False


count_changes(__name__)  # the constants above, for acdm.ik.single's cached calls
