"""A damped Newton (Levenberg–Marquardt) solver for loop-closure and pose equations.

The caller describes the problem by two functions over its own state type:
``evaluate(state) -> Evaluation`` (scaled residual and Jacobian, and the unscaled
errors the tolerance applies to) and ``retract(state, dx) -> state`` (apply a step
in the scaled unknowns). The solver works for square, over- and underdetermined
systems and for rank-deficient ones (planar mechanisms written with six equations
per loop): each step solves ``(JᵀJ + μI) dx = −Jᵀr`` and μ shrinks towards a
Gauss–Newton step while the residual falls, so convergence is quadratic near a
regular solution. Underdetermined systems get a least-norm step.

Convergence: the largest position error ≤ ``tol`` (length unit) and the largest
rotation error ≤ ``tol`` (rad). After that, a few more steps polish the solution
while they still halve the residual.

>>> import numpy as np
>>> def evaluate(x):
...     r = np.array([x[0] ** 2 - 2.0])
...     return Evaluation(r, np.array([[2 * x[0]]]), abs(float(r[0])), 0.0)
>>> out = levenberg_marquardt(evaluate, lambda x, dx: x + dx, np.array([1.0]), tol=1e-12)
>>> out.converged, round(float(out.state[0]), 12)
(True, 1.414213562373)
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Generic, TypeVar

import numpy as np
from numpy.typing import NDArray

from acdm.ik.damped import damped_solve

__all__ = ["Evaluation", "Outcome", "levenberg_marquardt"]

S = TypeVar("S")
Array = NDArray[np.float64]

POLISH_STEPS = 4
"""Extra steps after convergence, taken while each still halves the residual."""


@dataclass(frozen=True)
class Evaluation:
    """One evaluation of the equations.

    Attributes:
        r: Scaled residual ``(m,)`` (dimensionless; its squared norm is minimised).
        J: Its Jacobian ``(m, n)`` with respect to the scaled unknowns.
        err_pos: Largest position error (length unit), unscaled.
        err_rot: Largest rotation error (rad).
    """

    r: Array
    J: Array
    err_pos: float
    err_rot: float

    @property
    def error(self) -> float:
        """``max(err_pos, err_rot)``."""
        return max(self.err_pos, self.err_rot)


@dataclass(frozen=True)
class Outcome(Generic[S]):
    """Where the solver stopped.

    Attributes:
        state: The best state found.
        err_pos: Its largest position error (length unit).
        err_rot: Its largest rotation error (rad).
        iterations: Steps tried.
        converged: Both errors ≤ tol.
    """

    state: S
    err_pos: float
    err_rot: float
    iterations: int
    converged: bool

    @property
    def error(self) -> float:
        """``max(err_pos, err_rot)``."""
        return max(self.err_pos, self.err_rot)


def _step(ev: Evaluation, mu: float) -> Array:
    """The damped step on the residual (shared with serial IK, :mod:`acdm.ik.damped`)."""
    step: Array = -damped_solve(ev.J[None], ev.r[None], np.array([mu]))[0]
    return step


def levenberg_marquardt(evaluate: Callable[[S], Evaluation], retract: Callable[[S, Array], S],
                        state: S, *, tol: float, max_iterations: int = 100) -> Outcome[S]:
    """Minimise ``|r|²`` from ``state`` until both errors are ≤ ``tol``.

    Args:
        evaluate: Residual, Jacobian and unscaled errors of a state.
        retract: The state moved by a step ``dx`` (scaled unknowns).
        state: Start.
        tol: Tolerance on the largest position (length unit) and rotation (rad) error.
        max_iterations: Most steps tried (accepted or not).

    Returns:
        The best state and its errors; ``converged`` tells whether ``tol`` was met.
        Never raises on a system without solution: it stops when the damping grows
        without bound (a local minimum of the residual) or after ``max_iterations``.
    """
    ev = evaluate(state)
    if ev.J.shape[1] == 0:
        return Outcome(state, ev.err_pos, ev.err_rot, 0, ev.error <= tol)
    cost = float(ev.r @ ev.r)
    scale = 1.0 + float(np.max(np.sum(ev.J * ev.J, axis=0)))
    mu = 1e-8 * scale
    polish = slow = 0
    iterations = 0
    while iterations < max_iterations:
        if ev.error <= tol and (polish >= POLISH_STEPS or cost == 0.0):
            break
        iterations += 1
        dx = _step(ev, mu)
        candidate = retract(state, dx)
        new = evaluate(candidate)
        new_cost = float(new.r @ new.r)
        if np.isfinite(new_cost) and new_cost < cost:
            halved = new_cost <= 0.25 * cost
            slow = slow + 1 if new_cost > cost * (1.0 - 1e-9) else 0
            state, ev, cost = candidate, new, new_cost
            if slow >= 5 and ev.error > tol:
                break  # creeping towards a minimum that is not a solution
            mu = max(mu / 10.0, 1e-15 * scale)
            if ev.error <= tol:
                polish = polish + 1 if halved else POLISH_STEPS
        else:
            if ev.error <= tol:
                break  # converged and nothing left to polish
            mu *= 10.0
            if mu > 1e12 * scale:
                break  # stalled: a local minimum of the residual
    return Outcome(state, ev.err_pos, ev.err_rot, iterations, ev.error <= tol)
