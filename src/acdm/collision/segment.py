"""Whether a straight joint-space segment is free of collisions: conservative
advancement with a Lipschitz bound of the links' motion (compiled).

Along ``q(s) = qa + s (qb − qa)``, ``s ∈ [0, 1]``, no point of a shape on link ``k``
moves faster (robot length unit per unit of ``s``) than

    L_k = Σ_j |Δq_j| · r_jk   (revolute joints j on the path from the base to k)
        + Σ_j |Δq_j|          (prismatic joints j on that path),

where ``r_jk`` bounds the distance of the shape's points from joint ``j``'s axis: the
shape's bounding box seen from its link frame (``ρ``), plus the lengths of the
constant offsets between the joint frames on the way (``|C_i|`` of
:mod:`acdm.kinematics.compiled`' folding), plus, for a prismatic joint on the way, its
largest ``|q|`` on the segment (triangle inequality: true at every ``s``). Shapes fixed
to the base and obstacles do not move (``L = 0``). The distance of two shapes therefore
changes by at most ``(L_a + L_b) · Δs`` over ``Δs``.

At ``s``, every moving pair's distance has a certified lower bound ``d``
(:func:`acdm.collision.gjk.distance_bound`: GJK on the convex parts, a mesh counted as
the hulls of its pieces), so the pair keeps at least ``clearance`` up to
``s + (d − clearance) / (L_a + L_b)``; each pair is re-measured when its horizon is
reached, until every horizon passes ``s = 1``. A pair found within ``clearance`` stops
the check ("not free"). Pairs that do not move relative to each other (both on the
base or an obstacle) and both end configurations are checked by the configuration rule
(:meth:`acdm.collision.model.CollisionModel.collides_one`) by the caller.

**Guarantee** (sound): "free" means that at every ``s ∈ [0, 1]`` every moving checked
pair is more than ``clearance`` apart (their hulls, for meshes); it is never "free"
when the segment has a collision. It may say "not free" for a segment without a
collision (a pair closer than ``clearance``, a mesh's hulls closer than its triangles,
or more than ``max_steps`` re-measurements).
"""

from __future__ import annotations

import math

import numpy as np
from numba import types
from numpy.typing import NDArray

from acdm.collision.gjk import distance_bound
from acdm.collision.kernel import joint_frames, place, unpack, unpack_parts
from acdm.kinematics.kernels.jit import F1, I1, jit, jit_callee

__all__ = ["FREE", "NEAR", "NOT_FINITE", "STEPS", "segment"]

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]
#: Outcomes of :func:`segment`.
FREE, NEAR, STEPS, NOT_FINITE = 1, 0, -1, -2


@jit_callee
def _speeds(parent: IntArray, kind: IntArray, C: Array, link: IntArray, rho: Array,
            qa: Array, qb: Array, out: Array) -> None:
    """Each shape's speed bound ``L`` (module docstring) into ``out`` ``(S,)``."""
    for s in range(link.shape[0]):
        j = link[s]
        speed, reach = 0.0, rho[s]
        while j >= 0:
            dq = abs(qb[j] - qa[j])
            if kind[j] == 0:
                speed += dq * reach
            else:
                speed += dq
                reach += max(abs(qa[j]), abs(qb[j]))
            reach += math.sqrt(C[j, 3] ** 2 + C[j, 7] ** 2 + C[j, 11] ** 2)
            j = parent[j]
        out[s] = speed


@jit(types.int64(I1, F1, F1, F1, F1, types.float64, types.int64, F1))
def segment(ints: IntArray, floats: Array, rho: Array, qa: Array, qb: Array,
            clearance: float, max_steps: int, where: Array) -> int:
    """Conservative advancement along ``qa → qb`` (module docstring).

    Args:
        ints: The model's packed integers (:func:`acdm.collision.kernel.pack`).
        floats: Its packed floats.
        rho: ``(S,)``: how far each shape reaches from its link frame's origin.
        qa: Start ``(J,)``.
        qb: End ``(J,)``.
        clearance: Distance every moving pair must keep (robot length unit, > 0).
        max_steps: Most re-measurements of a pair's distance.
        where: ``(1,)``: set to the ``s`` where the check stopped.

    Returns:
        :data:`FREE`, :data:`NEAR` (a pair within ``clearance`` at ``where[0]``),
        :data:`STEPS` (``max_steps`` reached) or :data:`NOT_FINITE`.
    """
    parent, kind, link, _, pa, pb, C, G, _, _, _ = unpack(ints, floats)
    pstart, pkind, vint, pdims, pbox, verts = unpack_parts(ints, floats)
    J, S, npairs = parent.shape[0], link.shape[0], pa.shape[0]
    for j in range(J):
        if not (math.isfinite(qa[j]) and math.isfinite(qb[j])):
            return NOT_FINITE
    L = np.empty(S)
    _speeds(parent, kind, C, link, rho, qa, qb, L)
    horizon = np.zeros(npairs)
    for k in range(npairs):
        if L[pa[k]] + L[pb[k]] == 0.0:
            horizon[k] = math.inf  # no relative motion: the caller's configuration check
    P = np.empty((max(J, 1), 12))
    W = np.empty((S, 12))
    q = np.empty(J)
    work, keep = np.empty((8, 3)), np.empty(4, dtype=np.int64)
    tolerance = 0.1 * clearance
    steps = 0
    while True:
        s = horizon.min()
        where[0] = s
        if s >= 1.0:
            return FREE
        for j in range(J):
            q[j] = qa[j] + s * (qb[j] - qa[j])
        joint_frames(parent, kind, C, q, P)
        place(P, link, G, W)
        for k in range(npairs):
            if horizon[k] > s:
                continue
            steps += 1
            if steps > max_steps:
                return STEPS
            a, b = pa[k], pb[k]
            d = distance_bound(W, a, b, pstart, pkind, pdims, pbox, vint, verts, tolerance,
                               work, keep)
            if not d > clearance:
                return NEAR
            horizon[k] = s + (d - clearance) / (L[a] + L[b])
