"""IK methods: Levenberg–Marquardt and damped least squares (small :class:`IKSolver`
subclasses).

Both take the step ``dq = S (J̃ᵀJ̃ + λI)⁻¹ J̃ᵀ ẽ`` on the scaled, weighted Jacobian
``J̃ = diag(row_scale) J S`` and error ``ẽ`` (solved in task space,
``S J̃ᵀ(J̃J̃ᵀ + λI)⁻¹ẽ``, for redundant robots), where ``S = diag(joint_scale)`` makes the
joint variables dimensionless (:mod:`acdm.ik.solver`); they treat the joint ranges as
geometry (:mod:`acdm.ik.ranges`: a rotary value that leaves its range is moved by whole
turns when that lands inside; a joint on a range end whose step can be neither taken
nor wrapped is frozen for that step and the others re-solved; what is still outside is
clipped), and differ in how ``λ`` moves:

- :class:`LevenbergMarquardt` damps by the error: ``λ = LAMBDA_ERROR · E`` with the
  current cost ``E = ½|ẽ|²``, within ``[LAMBDA_MIN, LAMBDA_MAX]``, and takes every step
  whose cost is finite (an attempt whose step is not finite has stalled). The damping
  vanishes with the error, so the last iterations are Gauss–Newton's and converge
  quadratically, while far from a solution it is large and the steps short; a step may
  raise the cost, which lets an attempt leave a shallow basin (the best point of each
  target is kept, see :mod:`acdm.ik.solver`). This is the error-damped LM of Chan and
  Lawrence (1988) and Sugihara (2011, without the bias term, which would hold the final
  convergence to a linear rate), the ``method="chan"`` of the Robotics Toolbox's
  ``ik_LM``. (:data:`LAMBDA_ERROR` was chosen on the example robots: 0.05–0.1 gave the
  fewest iterations per solve, 1 and 0.01 more; 0.1 is the more damped end.)
- :class:`DampedLeastSquares` keeps ``λ`` fixed (:data:`DLS_DAMPING`) and always steps
  (Nakamura's DLS).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from acdm.ik.damped import damped_solve
from acdm.ik.ranges import blocked as blocked_joints
from acdm.ik.ranges import wrap
from acdm.ik.revision import count_changes
from acdm.ik.solver import IKSolver, IKState

__all__ = [
    "DLS_DAMPING",
    "LAMBDA_ERROR",
    "LAMBDA_MAX",
    "LAMBDA_MIN",
    "DampedLeastSquares",
    "LevenbergMarquardt",
    "dls_step",
    "error_damping",
]

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]

#: LM damping per unit cost: ``λ = LAMBDA_ERROR · E``.
LAMBDA_ERROR = 0.1
LAMBDA_MIN = 1e-12
LAMBDA_MAX = 1e8
#: The fixed damping of :class:`DampedLeastSquares`.
DLS_DAMPING = 1e-4


def dls_step(J: Array, e: Array, lam: Array, q: Array, lower: Array, upper: Array,
             scale: Array, joint_scale: Array, revolute: NDArray[np.bool_]) -> Array:
    """The damped least-squares step within the joint ranges (:mod:`acdm.ik.ranges`):
    the next ``q``.

    Args:
        J: ``(M, 6, n)`` Jacobians (robot units).
        e: ``(M, 6)`` errors.
        lam: ``(M,)`` damping (dimensionless).
        q: ``(M, n)`` current joint values (inside the limits).
        lower: ``(n,)`` lower limits.
        upper: ``(n,)`` upper limits.
        scale: ``(6,)`` row factors (:attr:`~acdm.ik.solver.IKProblem.row_scale`).
        joint_scale: ``(n,)`` column factors
            (:attr:`~acdm.ik.solver.IKProblem.joint_scale`).
        revolute: ``(n,)`` True for a rotary joint (wrapped), False for a prismatic one.
    """
    Jw = J * scale[:, None] * joint_scale
    ew = e * scale
    dq = damped_solve(Jw, ew, lam) * joint_scale
    blocked = blocked_joints(q, dq, lower, upper, revolute)
    rows = np.flatnonzero(blocked.any(axis=1))
    if rows.size:
        Jb = Jw[rows] * ~blocked[rows][:, None, :]
        dq[rows] = damped_solve(Jb, ew[rows], lam[rows]) * joint_scale
    return wrap(q + dq, lower, upper, revolute)


def error_damping(E: Array) -> Array:
    """The LM damping at costs ``E``: ``LAMBDA_ERROR · E`` within
    ``[LAMBDA_MIN, LAMBDA_MAX]`` (a cost that is not finite gets ``LAMBDA_MAX``).

    >>> error_damping(np.array([1.0, 1e-20, np.inf])).tolist()
    [0.1, 1e-12, 100000000.0]
    """
    with np.errstate(invalid="ignore"):
        lam = np.clip(LAMBDA_ERROR * E, LAMBDA_MIN, LAMBDA_MAX)
    out: Array = np.where(np.isfinite(lam), lam, LAMBDA_MAX)
    return out


class LevenbergMarquardt(IKSolver):
    """Levenberg–Marquardt damped by the error (see the module docstring)."""

    name = "lm"

    def initial_damping(self, E: Array) -> Array:
        """``λ`` of fresh attempts: :func:`error_damping` of their costs."""
        return error_damping(E)

    def step(self, state: IKState, idx: IntArray) -> None:
        """One LM iteration for targets ``idx``: every finite step is taken."""
        p = self.problem
        q = dls_step(state.J[idx], state.e[idx], state.lam[idx], state.q[idx], p.lower,
                     p.upper, self.scale, self.joint_scale, self.revolute)
        T, J, e, E = self.evaluate(q, state.targets[idx])
        accept = np.isfinite(E)
        good = idx[accept]
        state.q[good], state.T[good], state.J[good] = q[accept], T[accept], J[accept]
        state.e[good], state.E[good] = e[accept], E[accept]
        state.lam[good] = error_damping(E[accept])
        state.stalled[idx[~accept]] = True


class DampedLeastSquares(IKSolver):
    """Damped least squares with a fixed damping (:data:`DLS_DAMPING`); every step is
    taken."""

    name = "dls"

    def initial_damping(self, E: Array) -> Array:
        """The fixed damping."""
        return np.full(E.shape, DLS_DAMPING)

    def step(self, state: IKState, idx: IntArray) -> None:
        """One DLS iteration for targets ``idx``."""
        p = self.problem
        q = dls_step(state.J[idx], state.e[idx], state.lam[idx], state.q[idx], p.lower,
                     p.upper, self.scale, self.joint_scale, self.revolute)
        T, J, e, E = self.evaluate(q, state.targets[idx])
        state.q[idx], state.T[idx], state.J[idx], state.e[idx], state.E[idx] = q, T, J, e, E


count_changes(__name__)  # the constants above, for acdm.ik.single's cached calls
