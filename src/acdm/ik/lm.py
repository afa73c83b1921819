"""IK methods: Levenberg–Marquardt and damped least squares (small :class:`IKSolver`
subclasses).

Both take the step ``dq = (J̃ᵀJ̃ + λI)⁻¹ J̃ᵀ ẽ`` on the scaled, weighted Jacobian
``J̃`` and error ``ẽ`` (solved in task space, ``J̃ᵀ(J̃J̃ᵀ + λI)⁻¹ẽ``, for redundant
robots), keep joint limits by projection (a joint at a limit whose step points out of
the range is frozen for that step, the others re-solved; the result is clipped), and
differ in how ``λ`` moves:

- :class:`LevenbergMarquardt` accepts a step only if it lowers the cost, dividing
  ``λ`` (from :data:`LAMBDA_START`) by :data:`LAMBDA_DOWN` after a success and
  multiplying it by :data:`LAMBDA_UP` after a failure, within
  ``[LAMBDA_MIN, LAMBDA_MAX]``; an attempt whose ``λ`` would exceed :data:`LAMBDA_MAX`
  has stalled. (The start and factors were tuned on the example robots for the
  fraction of random starts that converge.)
- :class:`DampedLeastSquares` keeps ``λ`` fixed and always steps (Nakamura's DLS).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from acdm.ik.solver import IKSolver, IKState

__all__ = [
    "LAMBDA_DOWN",
    "LAMBDA_MAX",
    "LAMBDA_MIN",
    "LAMBDA_START",
    "LAMBDA_UP",
    "DampedLeastSquares",
    "LevenbergMarquardt",
    "dls_step",
]

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]

LAMBDA_START = 0.1
LAMBDA_DOWN = 3.0
LAMBDA_UP = 3.0
LAMBDA_MIN = 1e-12
LAMBDA_MAX = 1e8


def _solve(Jw: Array, ew: Array, lam: Array) -> Array:
    n = Jw.shape[-1]
    Jt = np.swapaxes(Jw, 1, 2)
    if n <= 6:
        H = Jt @ Jw + lam[:, None, None] * np.eye(n)
        out: Array = np.linalg.solve(H, Jt @ ew[:, :, None])[:, :, 0].astype(np.float64)
        return out
    A = Jw @ Jt + lam[:, None, None] * np.eye(6)
    task: Array = (Jt @ np.linalg.solve(A, ew[:, :, None]))[:, :, 0]
    return task


def dls_step(J: Array, e: Array, lam: Array, q: Array, lower: Array, upper: Array,
             scale: Array) -> Array:
    """The damped least-squares step with joint limits, clipped: the next ``q``.

    Args:
        J: ``(M, 6, n)`` Jacobians (robot units).
        e: ``(M, 6)`` errors.
        lam: ``(M,)`` damping (dimensionless).
        q: ``(M, n)`` current joint values (inside the limits).
        lower: ``(n,)`` lower limits.
        upper: ``(n,)`` upper limits.
        scale: ``(6,)`` row factors (:attr:`~acdm.ik.solver.IKProblem.row_scale`).
    """
    Jw = J * scale[:, None]
    ew = e * scale
    dq = _solve(Jw, ew, lam)
    blocked = ((q <= lower) & (dq < 0)) | ((q >= upper) & (dq > 0))
    rows = np.flatnonzero(blocked.any(axis=1))
    if rows.size:
        Jb = Jw[rows] * ~blocked[rows][:, None, :]
        dq[rows] = _solve(Jb, ew[rows], lam[rows])
    out: Array = np.clip(q + dq, lower, upper)
    return out


class LevenbergMarquardt(IKSolver):
    """Levenberg–Marquardt: damped Gauss–Newton steps, accepted only when they help."""

    name = "lm"

    def initial_damping(self) -> float:
        """``λ`` of a fresh attempt: :data:`LAMBDA_START`."""
        return LAMBDA_START

    def step(self, state: IKState, idx: IntArray) -> None:
        """One LM iteration for targets ``idx``."""
        p = self.problem
        lam = state.lam[idx]
        q = dls_step(state.J[idx], state.e[idx], lam, state.q[idx], p.lower, p.upper,
                     self.scale)
        T, J, e, E = self.evaluate(q, state.targets[idx])
        with np.errstate(invalid="ignore"):
            accept = np.isfinite(E) & (state.E[idx] > E)
        good = idx[accept]
        state.q[good], state.T[good], state.J[good] = q[accept], T[accept], J[accept]
        state.e[good], state.E[good] = e[accept], E[accept]
        new_lam = np.where(accept, np.maximum(lam / LAMBDA_DOWN, LAMBDA_MIN), lam * LAMBDA_UP)
        state.stalled[idx] = new_lam > LAMBDA_MAX
        state.lam[idx] = np.minimum(new_lam, LAMBDA_MAX)


class DampedLeastSquares(IKSolver):
    """Damped least squares with a fixed damping (``1e-4``); every step is taken."""

    name = "dls"

    def initial_damping(self) -> float:
        """The fixed damping."""
        return 1e-4

    def step(self, state: IKState, idx: IntArray) -> None:
        """One DLS iteration for targets ``idx``."""
        p = self.problem
        q = dls_step(state.J[idx], state.e[idx], state.lam[idx], state.q[idx], p.lower,
                     p.upper, self.scale)
        T, J, e, E = self.evaluate(q, state.targets[idx])
        state.q[idx], state.T[idx], state.J[idx], state.e[idx], state.E[idx] = q, T, J, e, E
