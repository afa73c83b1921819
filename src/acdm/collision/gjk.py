"""Compiled GJK on convex parts: certified lower bounds of distances, and overlaps.

Every collision shape is one or more convex **parts** (built by
:mod:`acdm.collision.parts`): a box, sphere or cylinder is one part; a mesh is the convex
hull of each of its connected pieces (the CoBRA meshes are convex decompositions). A
part is given in its shape's frame; the shape's world pose is a row of ``W``
(3×4 row-major, :mod:`acdm.collision.kernel`).

:func:`gjk` runs the Gilbert–Johnson–Keerthi iteration on the Minkowski difference
``A − B`` of two parts (Ericson, *Real-Time Collision Detection*, 9.5; van den Bergen's
lower bound). What it returns is **certified**, whatever the iteration count or
rounding of the simplex step:

- the lower bound ``v·w / |v|`` with ``w`` the support point of ``A − B`` in direction
  ``−v``: every point ``x`` of ``A − B`` has ``v·x ≥ v·w``, so the distance of the
  parts is at least that (the support points are exact points of the parts);
- *overlap* only when the origin lies strictly inside a tetrahedron of support points
  (its four barycentric coordinates positive), i.e. inside ``A − B``.

Written by hand (coal has no batch or numba interface): the broad phase calls it for
every pair its bounding boxes leave open, and the path check for distance bounds.
:func:`gjk` is one compiled function its three callers share (inlined into each, it
tripled the collision kernels' compile time, issue 31; the call costs no measurable time
in ``in_collision``), with the support function inlined at its two call sites (four
before: each inlined copy is typed again by numba).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from acdm.collision.obb import EPS, separated
from acdm.collision.part_kinds import PART_BOX, PART_CYLINDER, PART_HULL, PART_SPHERE
from acdm.kinematics.kernels.jit import jit, jit_callee, jit_inline_callee, jit_numba_inline

__all__ = ["APART", "CONVERGED", "NEAR", "OVERLAP", "PART_BOX", "PART_CYLINDER", "PART_HULL",
           "PART_SPHERE", "UNKNOWN", "distance_bound", "gjk", "probe", "shapes_apart",
           "shapes_overlap"]

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]
#: Outcomes of :func:`gjk`.
APART, CONVERGED, OVERLAP, UNKNOWN, NEAR = 0, 1, 2, 3, 4
_ITERATIONS = 64


@jit_inline_callee
def _support(W: Array, k: int, kind: int, d0: float, d1: float, d2: float, erode: float,
             verts: Array, vint: IntArray, nb: int, hint: int, seed: int, dx: float,
             dy: float, dz: float) -> tuple[float, float, float, int]:
    """The point of a part of shape ``k`` (sizes ``d``, shrunk by ``erode``) farthest
    along the world direction ``d``, in world coordinates, and for a hull its vertex.

    A hull's support is found by climbing its edges from vertex ``hint`` (vertex ``u``'s
    neighbours are ``vint[vint[nb + u]:vint[nb + u + 1]]``, :func:`gjk`), or, when
    ``hint < 0``, from the vertex farthest along the shape-frame axis nearest to the
    direction (``vint[seed:seed + 6]``: along +x, −x, +y, −y, +z, −z): a linear
    function's local maximum on the edge graph of a convex polytope is its maximum, so
    the climb ends at an exact support vertex.
    """
    lx = W[k, 0] * dx + W[k, 4] * dy + W[k, 8] * dz
    ly = W[k, 1] * dx + W[k, 5] * dy + W[k, 9] * dz
    lz = W[k, 2] * dx + W[k, 6] * dy + W[k, 10] * dz
    cur = -1
    if kind == 0:
        sx = d0 - erode if lx >= 0 else erode - d0
        sy = d1 - erode if ly >= 0 else erode - d1
        sz = d2 - erode if lz >= 0 else erode - d2
    elif kind == 1:
        n = math.sqrt(lx * lx + ly * ly + lz * lz)
        r = d0 - erode
        if n > 0:
            sx, sy, sz = r * lx / n, r * ly / n, r * lz / n
        else:
            sx, sy, sz = r, 0.0, 0.0
    elif kind == 2:
        n = math.sqrt(lx * lx + ly * ly)
        r = d0 - erode
        sz = d1 - erode if lz >= 0 else erode - d1
        if n > 0:
            sx, sy = r * lx / n, r * ly / n
        else:
            sx, sy = r, 0.0
    else:
        cur = hint
        if cur < 0:
            ax, ay, az = abs(lx), abs(ly), abs(lz)
            if ax >= ay and ax >= az:
                cur = vint[seed + (0 if lx >= 0 else 1)]
            elif ay >= az:
                cur = vint[seed + (2 if ly >= 0 else 3)]
            else:
                cur = vint[seed + (4 if lz >= 0 else 5)]
        best = verts[cur, 0] * lx + verts[cur, 1] * ly + verts[cur, 2] * lz
        moved = True
        while moved:
            moved = False
            for t in range(vint[nb + cur], vint[nb + cur + 1]):
                u = vint[t]
                p = verts[u, 0] * lx + verts[u, 1] * ly + verts[u, 2] * lz
                if p > best:
                    best, cur, moved = p, u, True
        sx, sy, sz = verts[cur, 0], verts[cur, 1], verts[cur, 2]
    return (W[k, 0] * sx + W[k, 1] * sy + W[k, 2] * sz + W[k, 3],
            W[k, 4] * sx + W[k, 5] * sy + W[k, 6] * sz + W[k, 7],
            W[k, 8] * sx + W[k, 9] * sy + W[k, 10] * sz + W[k, 11], cur)


@jit_callee
def _inside(Y: Array) -> bool:
    """Whether the origin lies strictly inside the tetrahedron ``Y[0:4]``."""
    ax, ay, az = Y[1, 0] - Y[0, 0], Y[1, 1] - Y[0, 1], Y[1, 2] - Y[0, 2]
    bx, by, bz = Y[2, 0] - Y[0, 0], Y[2, 1] - Y[0, 1], Y[2, 2] - Y[0, 2]
    cx, cy, cz = Y[3, 0] - Y[0, 0], Y[3, 1] - Y[0, 1], Y[3, 2] - Y[0, 2]
    det = ax * (by * cz - bz * cy) - ay * (bx * cz - bz * cx) + az * (bx * cy - by * cx)
    if det == 0.0:
        return False
    px, py, pz = -Y[0, 0], -Y[0, 1], -Y[0, 2]
    # Cramer's rule: p = u a + v b + w c; inside when u, v, w > 0 and u + v + w < 1.
    u = (px * (by * cz - bz * cy) - py * (bx * cz - bz * cx) + pz * (bx * cy - by * cx)) / det
    v = (ax * (py * cz - pz * cy) - ay * (px * cz - pz * cx) + az * (px * cy - py * cx)) / det
    w = (ax * (by * pz - bz * py) - ay * (bx * pz - bz * px) + az * (bx * py - by * px)) / det
    eps = 1e-12
    return bool(u > eps and v > eps and w > eps and u + v + w < 1.0 - eps)


@jit_callee
def _closest(Y: Array, n: int, keep: IntArray, G: Array,
             r: Array) -> tuple[float, float, float, int]:
    """The point of the simplex ``Y[0:n]`` closest to the origin, by every face's
    projection with positive barycentric coordinates (the nearest of them); the simplex
    is reduced to that face (``Y`` rewritten, its size returned). First only the faces
    with the last vertex (GJK's closest face has it), then, when none is found, all."""
    best = math.inf
    bx, by, bz, bmask = Y[0, 0], Y[0, 1], Y[0, 2], 0
    last = 1 << (n - 1)
    for attempt in range(2):
        for mask in range(1, 1 << n):
            if attempt == 0 and not mask & last:
                continue
            m = 0
            for i in range(n):
                if mask >> i & 1:
                    keep[m] = i
                    m += 1
            ok, px, py, pz = _project(Y, keep, m, G, r)
            if ok:
                d = px * px + py * py + pz * pz
                if d < best:
                    best, bx, by, bz, bmask = d, px, py, pz, mask
        if bmask:
            break
    if bmask == 0:
        bmask = 1
    m = 0
    for i in range(n):
        if bmask >> i & 1:
            for c in range(3):
                Y[m, c] = Y[i, c]
            m += 1
    return bx, by, bz, m


@jit_numba_inline
def _project(Y: Array, keep: IntArray, m: int, G: Array,
             r: Array) -> tuple[bool, float, float, float]:
    """The projection of the origin on the affine hull of ``Y[keep[0:m]]``, and whether
    its barycentric coordinates are all positive."""
    o = keep[0]
    for i in range(1, m):
        ei = keep[i]
        for j in range(1, m):
            ej = keep[j]
            G[i - 1, j - 1] = ((Y[ei, 0] - Y[o, 0]) * (Y[ej, 0] - Y[o, 0])
                               + (Y[ei, 1] - Y[o, 1]) * (Y[ej, 1] - Y[o, 1])
                               + (Y[ei, 2] - Y[o, 2]) * (Y[ej, 2] - Y[o, 2]))
        r[i - 1] = -((Y[ei, 0] - Y[o, 0]) * Y[o, 0] + (Y[ei, 1] - Y[o, 1]) * Y[o, 1]
                     + (Y[ei, 2] - Y[o, 2]) * Y[o, 2])
    mu0, mu1, mu2 = 0.0, 0.0, 0.0
    if m == 2:
        if G[0, 0] <= 0:
            return False, 0.0, 0.0, 0.0
        mu0 = r[0] / G[0, 0]
    elif m == 3:
        det = G[0, 0] * G[1, 1] - G[0, 1] * G[1, 0]
        if det <= 1e-300:
            return False, 0.0, 0.0, 0.0
        mu0 = (r[0] * G[1, 1] - G[0, 1] * r[1]) / det
        mu1 = (G[0, 0] * r[1] - r[0] * G[1, 0]) / det
    elif m == 4:
        det = (G[0, 0] * (G[1, 1] * G[2, 2] - G[1, 2] * G[2, 1])
               - G[0, 1] * (G[1, 0] * G[2, 2] - G[1, 2] * G[2, 0])
               + G[0, 2] * (G[1, 0] * G[2, 1] - G[1, 1] * G[2, 0]))
        if det <= 1e-300:
            return False, 0.0, 0.0, 0.0
        mu0 = (r[0] * (G[1, 1] * G[2, 2] - G[1, 2] * G[2, 1])
               - G[0, 1] * (r[1] * G[2, 2] - G[1, 2] * r[2])
               + G[0, 2] * (r[1] * G[2, 1] - G[1, 1] * r[2])) / det
        mu1 = (G[0, 0] * (r[1] * G[2, 2] - G[1, 2] * r[2])
               - r[0] * (G[1, 0] * G[2, 2] - G[1, 2] * G[2, 0])
               + G[0, 2] * (G[1, 0] * r[2] - r[1] * G[2, 0])) / det
        mu2 = (G[0, 0] * (G[1, 1] * r[2] - r[1] * G[2, 1])
               - G[0, 1] * (G[1, 0] * r[2] - r[1] * G[2, 0])
               + r[0] * (G[1, 0] * G[2, 1] - G[1, 1] * G[2, 0])) / det
    if m >= 2 and (mu0 <= 0 or (m >= 3 and mu1 <= 0) or (m == 4 and mu2 <= 0)
                   or mu0 + mu1 + mu2 >= 1):
        return False, 0.0, 0.0, 0.0
    px, py, pz = Y[o, 0], Y[o, 1], Y[o, 2]
    if m >= 2:
        e = keep[1]
        px += mu0 * (Y[e, 0] - Y[o, 0])
        py += mu0 * (Y[e, 1] - Y[o, 1])
        pz += mu0 * (Y[e, 2] - Y[o, 2])
    if m >= 3:
        e = keep[2]
        px += mu1 * (Y[e, 0] - Y[o, 0])
        py += mu1 * (Y[e, 1] - Y[o, 1])
        pz += mu1 * (Y[e, 2] - Y[o, 2])
    if m == 4:
        e = keep[3]
        px += mu2 * (Y[e, 0] - Y[o, 0])
        py += mu2 * (Y[e, 1] - Y[o, 1])
        pz += mu2 * (Y[e, 2] - Y[o, 2])
    return True, px, py, pz


@jit_callee
def gjk(W: Array, a: int, b: int, pa: int, pb: int, kind: IntArray, dims: Array,
        vint: IntArray, verts: Array, erode: float, threshold: float, below: float,
        tolerance: float, start: tuple[float, float, float], work: Array,
        keep: IntArray) -> tuple[float, int]:
    """GJK of part ``pa`` of shape ``a`` and part ``pb`` of shape ``b`` (both shrunk by
    ``erode``, which must be 0 for hulls).

    Returns:
        ``(lower, outcome)``: ``lower`` a certified lower bound of their distance
        (robot length unit; may be negative: no bound); ``outcome`` :data:`APART`
        (``lower > threshold``, stopped early), :data:`NEAR` (their distance is certainly
        at most ``below``: a point of ``A − B`` is that close to the origin; stopped
        early), :data:`CONVERGED` (``lower`` within ``tolerance`` of the distance),
        :data:`OVERLAP` (certainly overlapping) or :data:`UNKNOWN` (degenerate, or out
        of iterations).

    ``start`` is the first search direction (the difference of the parts' centres);
    ``work`` ``(8, 3)`` and ``keep`` ``(4,)`` are work arrays.
    """
    ka, kb = kind[pa], kind[pb]
    a0, a1, a2 = dims[pa, 0], dims[pa, 1], dims[pa, 2]
    b0, b1, b2 = dims[pb, 0], dims[pb, 1], dims[pb, 2]
    # A hull's vertices are verts[vint[p]:vint[p + 1]] (p < NP), its six seed vertices
    # vint[NP + 1 + 6 p:NP + 7 + 6 p]; the neighbours of vertex u are
    # vint[vint[7 NP + 1 + u]:vint[7 NP + 2 + u]] (ConvexParts.vint, offsets into vint).
    # ``ha``/``hb``: where the climbs start (-1: at a seed; then the last support).
    NP = kind.shape[0]
    nb = 7 * NP + 1
    ha, hb = -1, -1
    sa, sb = NP + 1 + 6 * pa, NP + 1 + 6 * pb
    Y, G, r = work[0:4], work[4:7], work[7]
    vx, vy, vz = start  # the search direction; then the simplex's point nearest 0
    if vx == 0.0 and vy == 0.0 and vz == 0.0:
        vx = 1.0
    n = 0
    lower = -math.inf
    nv = 0.0
    # The first pass only finds the first support point (n = 0), so that _support has
    # two call sites, not four: each inlined copy costs compile time.
    for _ in range(_ITERATIONS + 1):
        if n > 0:
            vv = vx * vx + vy * vy + vz * vz
            nv = math.sqrt(vv)
            if nv <= below:
                return lower, NEAR
            if vv <= 1e-30:
                return lower, UNKNOWN  # the origin on the simplex: touching, or nearly
        sx, sy, sz, ha = _support(W, a, ka, a0, a1, a2, erode, verts, vint, nb, ha, sa, -vx, -vy,
                                  -vz)
        tx, ty, tz, hb = _support(W, b, kb, b0, b1, b2, erode, verts, vint, nb, hb, sb, vx, vy, vz)
        wx, wy, wz = sx - tx, sy - ty, sz - tz
        if n == 0:
            vx, vy, vz = wx, wy, wz
            Y[0, 0], Y[0, 1], Y[0, 2] = vx, vy, vz
            n = 1
            continue
        bound = (vx * wx + vy * wy + vz * wz) / nv
        if bound > lower:
            lower = bound
        if lower > threshold:
            return lower, APART
        if nv - lower <= tolerance:
            return lower, CONVERGED
        for i in range(n):  # no progress: w is already a vertex
            if Y[i, 0] == wx and Y[i, 1] == wy and Y[i, 2] == wz:
                return lower, CONVERGED if nv - lower <= 1e3 * tolerance else UNKNOWN
        Y[n, 0], Y[n, 1], Y[n, 2] = wx, wy, wz
        n += 1
        if n == 4 and _inside(Y):
            return lower, OVERLAP
        vx, vy, vz, n = _closest(Y, n, keep, G, r)
        if n == 4:  # the origin in the tetrahedron within rounding, not certainly
            return lower, UNKNOWN
    return lower, UNKNOWN


@jit_numba_inline
def _at(W: Array, k: int, box: Array, p: int) -> tuple[float, float, float]:
    """The world position of part ``p``'s box centre (shape ``k``)."""
    return (W[k, 0] * box[p, 0] + W[k, 1] * box[p, 1] + W[k, 2] * box[p, 2] + W[k, 3],
            W[k, 4] * box[p, 0] + W[k, 5] * box[p, 1] + W[k, 6] * box[p, 2] + W[k, 7],
            W[k, 8] * box[p, 0] + W[k, 9] * box[p, 1] + W[k, 10] * box[p, 2] + W[k, 11])


@jit_callee
def shapes_apart(W: Array, a: int, b: int, pstart: IntArray, kind: IntArray, dims: Array,
                 box: Array, vint: IntArray, verts: Array, margin: float, work: Array,
                 keep: IntArray) -> bool:
    """Whether every part of shape ``a`` is certainly more than ``margin`` from every
    part of shape ``b`` (the parts' boxes by the separating-axis test, then
    :func:`gjk`); ``box`` ``(P, 6)``: each part's box in its shape's frame (centre, half
    sizes)."""
    tol = 1e-3 * margin
    single = pstart[a + 1] - pstart[a] == 1 and pstart[b + 1] - pstart[b] == 1
    for pa in range(pstart[a], pstart[a + 1]):
        ax, ay, az = _at(W, a, box, pa)
        for pb in range(pstart[b], pstart[b + 1]):
            bx, by, bz = _at(W, b, box, pb)
            # (one part each: the caller's test of the shapes' boxes was this one)
            if not single and separated(W, a, b, bx - ax, by - ay, bz - az, box[pa, 3],
                                        box[pa, 4], box[pa, 5], box[pb, 3], box[pb, 4],
                                        box[pb, 5], margin, EPS):
                continue
            lower, _ = gjk(W, a, b, pa, pb, kind, dims, vint, verts, 0.0, margin, margin,
                           tol, (bx - ax, by - ay, bz - az), work, keep)
            if not lower > margin:
                return False
    return True


@jit_callee
def shapes_overlap(W: Array, a: int, b: int, pstart: IntArray, kind: IntArray,
                   dims: Array, vint: IntArray, verts: Array, erode: float, work: Array,
                   keep: IntArray) -> bool:
    """Whether two single-part primitives certainly penetrate by at least ``erode``:
    their parts shrunk by ``erode`` are at most ``erode`` apart (points ``x``, ``y`` of
    the shrunk parts, ``|x − y| = d``: the balls of radius ``erode`` around them lie in
    the parts, and separating two such balls takes a move of ``2·erode − d``), or
    overlap."""
    pa, pb = pstart[a], pstart[b]
    if pstart[a + 1] != pa + 1 or pstart[b + 1] != pb + 1:
        return False
    if kind[pa] == PART_HULL or kind[pb] == PART_HULL:
        return False
    for p in (pa, pb):
        if dims[p, 0] <= erode or (kind[p] != PART_SPHERE and dims[p, 1] <= erode) or (
                kind[p] == PART_BOX and dims[p, 2] <= erode):
            return False
    start = (W[b, 3] - W[a, 3], W[b, 7] - W[a, 7], W[b, 11] - W[a, 11])
    _, outcome = gjk(W, a, b, pa, pb, kind, dims, vint, verts, erode, erode, erode,
                     1e-3 * erode, start, work, keep)
    return bool(outcome == OVERLAP or outcome == NEAR)  # noqa: SIM109 (plain compares for numba)


@jit_callee
def distance_bound(W: Array, a: int, b: int, pstart: IntArray, kind: IntArray, dims: Array,
                   box: Array, vint: IntArray, verts: Array, tolerance: float,
                   work: Array, keep: IntArray) -> float:
    """A certified lower bound of the distance of shapes ``a`` and ``b`` (their convex
    parts: a mesh counts as the hulls of its pieces), within about ``tolerance`` of
    it; ``≤ 0`` when they may touch."""
    out = math.inf
    for pa in range(pstart[a], pstart[a + 1]):
        ax, ay, az = _at(W, a, box, pa)
        for pb in range(pstart[b], pstart[b + 1]):
            bx, by, bz = _at(W, b, box, pb)
            lower, outcome = gjk(W, a, b, pa, pb, kind, dims, vint, verts, 0.0, math.inf,
                                 -1.0, tolerance, (bx - ax, by - ay, bz - az), work, keep)
            if outcome == OVERLAP:
                return 0.0
            if lower < out:
                out = lower
    return out


@jit(None)
def probe(W: Array, a: int, b: int, pstart: IntArray, kind: IntArray, dims: Array,
          box: Array, vint: IntArray, verts: Array, margin: float, tolerance: float,
          work: Array, keep: IntArray) -> tuple[float, bool, bool]:
    """:func:`distance_bound` (within ``tolerance``), :func:`shapes_apart` and
    :func:`shapes_overlap` (both with ``margin``) of shapes ``a`` and ``b``, callable from
    Python (the three have no Python wrappers: building them cost compile time in every
    warm-up). For tests: compiled on its first call, in no kernel group."""
    return (distance_bound(W, a, b, pstart, kind, dims, box, vint, verts, tolerance, work,
                           keep),
            shapes_apart(W, a, b, pstart, kind, dims, box, vint, verts, margin, work, keep),
            shapes_overlap(W, a, b, pstart, kind, dims, vint, verts, margin, work, keep))
