"""The joint-space inertia matrix and forward dynamics, from the inverse dynamics.

Both come from :func:`acdm.dynamics.rnea.rne` (the textbook construction, Walker & Orin's
method 1): column ``j`` of the inertia matrix ``M(q)`` is the torque for ``q̈ = e_j`` with
no velocity and no gravity, and the forward dynamics solve ``M(q) q̈ = τ − h(q, q̇)``
with ``h`` the torque at ``q̈ = 0`` (Coriolis, centrifugal and gravity terms). One
batched RNE call gives all columns; ``n`` is at most a few tens here, so a dedicated
composite-rigid-body pass would save little.

Units: as :func:`~acdm.dynamics.rnea.rne` — ``q`` in rad (R) or the robot length unit
(D), rates per second; ``M`` maps ``q̈`` in those units to N·m (R) / N (D).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from acdm.dynamics.bodies import BodyModel, Payloads
from acdm.dynamics.rnea import rne
from acdm.errors import ModelError
from acdm.kinematics.forward import check_q

__all__ = ["accel", "inertia"]

F64 = NDArray[np.float64]


def inertia(bm: BodyModel, q: ArrayLike, *, payload: Payloads = None) -> F64:
    """The joint-space inertia matrix ``M(q)``: ``(dof, dof)``, or ``(N, dof, dof)``
    for ``(N, dof)`` joint values. Column ``j`` is per unit of ``q̈_j`` (rad/s², or the
    robot length unit/s² for D joints), so ``M`` is symmetric positive definite when
    every joint is R (or lengths are in metres); ``M / si_scale`` always is.

    >>> import acdm
    >>> robot = acdm.load({"name": "pendulum", "expression": "R1_2 · L2",
    ...     "modules": {"R1": {"type": "Type3"}, "L2": {"type": "Link100"}}})
    >>> M = inertia(robot.bodies, [0.3])
    >>> M.shape, bool(M[0, 0] > 0)
    ((1, 1), True)
    """
    qa = check_q(bm.model, q)
    single = qa.ndim == 1
    qa = np.atleast_2d(qa)
    n, dof = qa.shape
    eye = np.eye(dof)
    Q = np.repeat(qa, dof, axis=0)                     # (n·dof, dof): each q, once per column
    columns = rne(bm, Q, np.zeros_like(Q), np.tile(eye, (n, 1)), payload=payload,
                  gravity=(0.0, 0.0, 0.0))
    M = columns.reshape(n, dof, dof).transpose(0, 2, 1)  # column j is the torque of e_j
    scale = np.broadcast_to(bm.si_scale, (dof,))       # m per unit (D), 1 (R)
    si = M / scale                                     # per SI acceleration: symmetric
    M = 0.5 * (si + si.transpose(0, 2, 1)) * scale     # symmetric to rounding, then back
    return M[0] if single else M


def accel(bm: BodyModel, q: ArrayLike, qd: ArrayLike, tau: ArrayLike, *,
          payload: Payloads = None, gravity: ArrayLike | None = None) -> F64:
    """Forward dynamics: the joint accelerations ``q̈`` that torques ``tau`` (N·m / N)
    give at ``(q, q̇)`` under ``gravity`` (base frame, m/s², default ``(0, 0, −9.80665)``);
    the shape of ``q``.

    Raises:
        ModelError: ``qd`` or ``tau`` not of the shape of ``q``.

    >>> import acdm
    >>> robot = acdm.load({"name": "pendulum", "expression": "R1_2 · L2",
    ...     "modules": {"R1": {"type": "Type3"}, "L2": {"type": "Link100"}}})
    >>> q, qd = [0.3], [0.0]
    >>> tau = robot.rne(q, qd, [2.0])
    >>> [round(float(a), 9) for a in accel(robot.bodies, q, qd, tau)]
    [2.0]
    """
    qa = check_q(bm.model, q)
    ta = np.asarray(tau, dtype=np.float64)
    qda = np.asarray(qd, dtype=np.float64)
    if ta.shape != qa.shape or qda.shape != qa.shape:
        raise ModelError(f"qd and tau must have the shape of q {qa.shape}, got "
                         f"{qda.shape} and {ta.shape}")
    h = rne(bm, qa, qda, np.zeros_like(qa), payload=payload, gravity=gravity)
    M = inertia(bm, qa, payload=payload)
    out: F64 = np.asarray(np.linalg.solve(M, (ta - h)[..., None])[..., 0], dtype=np.float64)
    return out
