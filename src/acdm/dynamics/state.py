"""World-frame kinematic state of the bodies and joint axes for a batch of poses.

Spatial vectors are Plücker coordinates in the base frame at its origin, angular part
first: a motion ``(ω, v_O)`` (``v_O``: velocity of the body point at the origin), a
force ``(n_O, f)``. In these coordinates a joint's motion subspace is
``S = (u, p × u)`` for a revolute joint with unit axis ``u`` through ``p`` and
``S = (0, u)`` for a prismatic joint, and no transform between bodies is needed: this
is what lets the algorithms handle trees (each body moves with the joints on its
path only).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from acdm.dynamics.bodies import Body, BodyModel
from acdm.kinematics.chain import fk_all

__all__ = ["BodyState", "body_state"]

F64 = NDArray[np.float64]


@dataclass(frozen=True)
class BodyState:
    """Bodies and joints in the base frame, for ``N`` poses (SI units).

    Attributes:
        screws: ``(N, n, 6)`` joint motion subspaces (per rad/s or per m/s).
        com: ``(N, B, 3)`` centres of mass, m.
        inertia: ``(N, B, 3, 3)`` inertias about the centres of mass, base axes, kg·m².
        mass: ``(B,)`` masses, kg.
        moved_by: ``(B, n)``: ``moved_by[b, j]`` is 1.0 if joint ``j`` moves body ``b``.
        upstream: ``(n, n)``: ``upstream[j, i]`` is 1.0 if joint ``i`` is joint ``j``
            or lies before it on its path.
    """

    screws: F64
    com: F64
    inertia: F64
    mass: F64
    moved_by: F64
    upstream: F64


def _branch_frames(bm: BodyModel, q: F64, branches: set[int]) -> dict[int, F64]:
    out = {}
    for b in branches:
        chain = bm.model.chain(b)
        frames = fk_all(chain, q[:, list(bm.model.joints(b))])
        frames = frames.copy()
        frames[..., :3, 3] *= bm.metres
        out[b] = frames
    return out


def body_state(bm: BodyModel, bodies: tuple[Body, ...], q: F64) -> BodyState:
    """The state for joint values ``q`` of shape ``(N, dof)`` (robot units).

    Args:
        bm: The body model.
        bodies: The bodies to include (e.g. ``bm.with_payload(payload)``).
        q: Joint values, ``(N, dof)``: rad for R, robot length unit for D.
    """
    n, count = bm.dof, q.shape[0]
    frames = _branch_frames(bm, q, {b.branch for b in bodies} | {j.branch for j in bm.joints})
    screws = np.zeros((count, n, 6))
    upstream = np.zeros((n, n))
    for j, jp in enumerate(bm.joints):
        T = frames[jp.branch][:, jp.frame]
        u = T[:, :3, :3] @ np.array(jp.axis)
        if jp.kind == "R":
            p = T[:, :3, :3] @ np.array(jp.point) + T[:, :3, 3]
            screws[:, j, :3] = u
            screws[:, j, 3:] = np.cross(p, u)
        else:
            screws[:, j, 3:] = u
        upstream[j, [*jp.parents, j]] = 1.0
    nb = len(bodies)
    com = np.zeros((count, nb, 3))
    inertia = np.zeros((count, nb, 3, 3))
    moved_by = np.zeros((nb, n))
    for k, body in enumerate(bodies):
        T = frames[body.branch][:, body.frame]
        R = T[:, :3, :3]
        com[:, k] = R @ np.array(body.com) + T[:, :3, 3]
        inertia[:, k] = R @ np.array(body.inertia) @ np.swapaxes(R, -1, -2)
        moved_by[k, list(body.joints)] = 1.0
    mass = np.array([b.mass for b in bodies], dtype=np.float64)
    return BodyState(screws, com, inertia, mass, moved_by, upstream)
