"""Static gravity torques: what each joint must exert to hold a pose.

``τ = −Σ_b J_b(c_b)ᵀ m_b g`` over every body ``b`` (module bodies and payloads), with
``J_b`` the Jacobian of the body's centre of mass. Written per joint: a revolute
joint with unit axis ``u`` through ``p`` carries ``u · Σ (c_b − p) × (−m_b g)`` over
the bodies it moves; a prismatic joint ``u · Σ (−m_b g)``. For a tree each body is
counted once, by the joints on its own path. Results in N·m (R) and N (D).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from acdm.dynamics.bodies import Body, BodyModel, Payload, Payloads, as_gravity
from acdm.dynamics.state import body_state
from acdm.kinematics.forward import check_q

__all__ = ["body_gravload", "gravload", "payload_gravload"]

F64 = NDArray[np.float64]


def body_gravload(bm: BodyModel, bodies: tuple[Body, ...], q: ArrayLike,
                  gravity: ArrayLike | None = None) -> F64:
    """Gravity torques of the given ``bodies`` only, shape of ``q``."""
    qa = check_q(bm.model, q)
    single = qa.ndim == 1
    qa = np.atleast_2d(qa)
    g = as_gravity(gravity)
    st = body_state(bm, bodies, qa)
    weight = -st.mass[:, None] * g                             # (B, 3) forces, N
    moment = np.cross(st.com, weight)                          # (N, B, 3) about the origin
    force = np.einsum("bj,bk->jk", st.moved_by, weight)        # (n, 3)
    torque = np.einsum("bj,nbk->njk", st.moved_by, moment)     # (N, n, 3)
    S = st.screws
    tau: F64 = (np.einsum("njk,njk->nj", S[..., :3], torque)
                + np.einsum("njk,jk->nj", S[..., 3:], force))
    return tau[0] if single else tau


def gravload(bm: BodyModel, q: ArrayLike, *, payload: Payloads = None,
             gravity: ArrayLike | None = None) -> F64:
    """Gravity torque (N·m) or force (N) at every joint, for one pose or a batch.

    Args:
        bm: The body model (``robot.bodies``).
        q: ``(dof,)`` or ``(N, dof)`` joint values (rad; robot length unit for D).
        payload: Payload(s) at the tool frame.
        gravity: Gravity in the base frame, m/s² (default ``(0, 0, −9.80665)``).

    A horizontal joint axis (the base turned by 90° about x) with a 0.8 kg link whose
    centre is 95 mm from the axis:

    >>> import acdm
    >>> robot = acdm.load({"name": "pendulum", "expression": "R1_2 · L2",
    ...     "base": {"rpy": ["pi/2", 0, 0]},
    ...     "modules": {"R1": {"type": "Type3"}, "L2": {"type": "Link100"}}})
    >>> round(float(gravload(robot.bodies, [0.0])[0]), 6), round(0.8 * 9.80665 * 0.095, 6)
    (0.745305, 0.745305)
    """
    return body_gravload(bm, bm.with_payload(payload), q, gravity)


def payload_gravload(bm: BodyModel, q: ArrayLike, com: tuple[float, float, float] = (0, 0, 0),
                     end_effector: str | int | None = None,
                     gravity: ArrayLike | None = None) -> F64:
    """Gravity torques per kg of payload at ``com`` (tool frame, length unit): N·m/kg.

    Torques are linear in the payload mass: ``τ(m) = gravload(q) + m · payload_gravload(q)``.
    """
    unit = Payload(1.0, com, end_effector)
    return body_gravload(bm, (bm.payload_body(unit),), q, gravity)
