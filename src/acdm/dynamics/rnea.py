"""Inverse dynamics by the recursive Newton–Euler algorithm, with the module inertias.

The recursion runs in base-frame Plücker coordinates (:mod:`acdm.dynamics.state`):
outward, each joint adds ``S q̇`` to the velocity and ``S q̈ + V × S q̇`` to the
acceleration of everything it moves, with gravity entering as the base acceleration
``(0, −g)``; every body's net wrench is ``I·A + V ×* (I·V)``; inward, a joint carries
the wrenches of the bodies it moves, and its torque is ``Sᵀ`` times their sum. For a
serial chain this is the textbook RNEA; for a tree the same sums give the inverse
dynamics of the whole tree (each joint carries the bodies of its own subtree only),
vectorised over a batch of samples.

Units: q in rad (R) or the robot length unit (D), rates per second; the result is in
N·m (R) and N (D), the torque/force each joint must exert.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from acdm.dynamics.bodies import BodyModel, Payloads, as_gravity
from acdm.dynamics.state import body_state
from acdm.errors import ModelError
from acdm.kinematics.forward import check_q

__all__ = ["rne"]

F64 = NDArray[np.float64]


def _inertia_times(mass: F64, com: F64, inertia: F64, V: F64) -> F64:
    """``I·V`` for bodies with ``mass (B,)``, ``com (N, B, 3)``, ``inertia (N, B, 3, 3)``
    and spatial motions ``V (N, B, 6)``."""
    w, v = V[..., :3], V[..., 3:]
    lin = mass[:, None] * (v + np.cross(w, com))
    ang = np.einsum("nbij,nbj->nbi", inertia, w) + np.cross(com, lin)
    return np.concatenate([ang, lin], axis=-1)


def _cross_motion(V: F64, M: F64) -> F64:
    """``V ×m M`` (spatial motion cross product)."""
    w, v = V[..., :3], V[..., 3:]
    return np.concatenate([np.cross(w, M[..., :3]),
                           np.cross(v, M[..., :3]) + np.cross(w, M[..., 3:])], axis=-1)


def _cross_force(V: F64, F: F64) -> F64:
    """``V ×* F`` (spatial force cross product)."""
    w, v = V[..., :3], V[..., 3:]
    return np.concatenate([np.cross(w, F[..., :3]) + np.cross(v, F[..., 3:]),
                           np.cross(w, F[..., 3:])], axis=-1)


def _same_shape(bm: BodyModel, q: ArrayLike, what: str, like: F64) -> F64:
    arr = check_q(bm.model, q)
    if arr.shape != like.shape:
        raise ModelError(f"{what} must have the shape of q {like.shape}, got {arr.shape}")
    return arr


def rne(bm: BodyModel, q: ArrayLike, qd: ArrayLike, qdd: ArrayLike, *,
        payload: Payloads = None, gravity: ArrayLike | None = None) -> F64:
    """Joint torques (N·m) and forces (N) for motion ``(q, q̇, q̈)``.

    Args:
        bm: The body model (``robot.bodies``).
        q: Joint values ``(dof,)`` or ``(N, dof)``: rad (R), robot length unit (D).
        qd: Joint rates, same shape: rad/s, unit/s.
        qdd: Joint accelerations, same shape: rad/s², unit/s².
        payload: Payload(s) at the tool frame.
        gravity: Gravity in the base frame, m/s² (default ``(0, 0, −9.80665)``).

    Returns:
        Torques of the shape of ``q``.

    >>> import acdm
    >>> robot = acdm.load({"name": "pendulum", "expression": "R1_2 · L2",
    ...     "modules": {"R1": {"type": "Type3"}, "L2": {"type": "Link100"}}})
    >>> bm = robot.bodies
    >>> tau = rne(bm, [0.0], [0.0], [0.0], gravity=(0, 0, 0))
    >>> float(tau[0])
    0.0
    """
    qa = check_q(bm.model, q)
    qda = _same_shape(bm, qd, "qd", qa)
    qdda = _same_shape(bm, qdd, "qdd", qa)
    g = as_gravity(gravity)
    single = qa.ndim == 1
    qa, qda, qdda = (np.atleast_2d(a) for a in (qa, qda, qdda))
    scale = bm.si_scale
    qda, qdda = qda * scale, qdda * scale
    bodies = bm.with_payload(payload)
    st = body_state(bm, bodies, qa)
    S, M, U = st.screws, st.moved_by, st.upstream
    rates = S * qda[..., None]                                 # S_j q̇_j
    v_joint = np.einsum("ji,nik->njk", U, rates)               # velocity after joint j
    terms = S * qdda[..., None] + _cross_motion(v_joint, rates)
    a0 = np.concatenate([np.zeros(3), -g])
    A = a0 + np.einsum("bj,njk->nbk", M, terms)
    V = np.einsum("bj,njk->nbk", M, rates)
    f = (_inertia_times(st.mass, st.com, st.inertia, A)
         + _cross_force(V, _inertia_times(st.mass, st.com, st.inertia, V)))
    F = np.einsum("bj,nbk->njk", M, f)
    tau: F64 = np.einsum("njk,njk->nj", S, F)
    return tau[0] if single else tau
