"""Compiled broad phase of the collision checks: shape poses from the joint values and
oriented bounding boxes that prove pairs apart.

Data (built by :mod:`acdm.collision.model`, robot length unit):

- the joint tree: for joint ``j`` its parent joint ``parent[j]`` (``-1``: the base),
  kind (0 R, 1 D) and the constant ``C[j]`` (12 numbers, a 3×4 row-major pose) from
  the frame after the parent joint to the frame before joint ``j``, whose z axis is
  the joint axis (:mod:`acdm.kinematics.compiled`' folding). The frame after joint ``j`` is
  ``P[j] = P[parent[j]] · C[j] · Z_j(q_j)``;
- per shape: its link (the joint whose frame carries it, ``-1``: the base frame), the
  constant ``G`` (3×4) from that frame to the shape's frame, and its bounding box in
  its own frame (centre ``c``, half sizes ``e``);
- the pairs to check.

Each pair gets a status (:func:`_status`):

- **0, apart**: the bounding spheres, or one of the 15 separating axes of the two
  bounding boxes (Gottschalk's OBB test, as in Ericson, *Real-Time Collision
  Detection*, 4.4.1, with his small epsilon on the rotation entries against
  near-parallel edges), leave a gap larger than ``margin``: the shapes inside are
  certainly apart.
- **2, colliding**: two boxes, two spheres, or a box and a sphere that overlap by more
  than ``margin`` by the exact tests of those primitives (for two boxes: the same 15-axis
  test finds no separating axis of the boxes shrunk by the margin, so they intersect).
- **1**: everything else (within the margin of touching, or a cylinder or a mesh):
  decided by coal (:mod:`acdm.collision.model`).

The margin (10 µm) is three orders above coal's GJK tolerance and fifteen above the
rounding of these tests, so a 0 or a 2 is always coal's answer too (tested pair for
pair against coal and against pinocchio's computeCollisions).
"""

from __future__ import annotations

import math

import numpy as np
from numba import types
from numpy.typing import NDArray

from acdm.collision.gjk import shapes_apart, shapes_overlap
from acdm.collision.obb import EPS as _EPS
from acdm.collision.obb import separated as _separated
from acdm.collision.parts import ConvexParts
from acdm.kinematics.kernels.fk_kernel import compose, turn
from acdm.kinematics.kernels.jit import (
    BOOL,
    F1,
    F2,
    F3,
    I1,
    jit,
    jit_callee,
    jit_inline_callee,
    jit_numba_inline,
)
from acdm.kinematics.kernels.trig import cos_sin

__all__ = ["BATCH", "BATCH_FIRST", "KIND_BOX", "KIND_OTHER", "KIND_SPHERE", "ONE",
           "joint_frames", "pack", "pairs_pass", "place", "shape_poses", "unpack",
           "unpack_parts"]

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]
#: Shape kind codes of the exact tests (every other shape is left to coal).
KIND_BOX, KIND_SPHERE, KIND_OTHER = 0, 1, 2
U2 = types.uint8[:, ::1]


@jit(None)
def joint_frames(parent: IntArray, kind: IntArray, C: Array, q: Array, P: Array) -> None:
    """Frames after every joint (``P`` ``(J, 12)``) for one joint vector ``q``."""
    for j in range(parent.shape[0]):
        p = parent[j]
        if p < 0:
            r00, r01, r02, px = 1.0, 0.0, 0.0, 0.0
            r10, r11, r12, py = 0.0, 1.0, 0.0, 0.0
            r20, r21, r22, pz = 0.0, 0.0, 1.0, 0.0
        else:
            r00, r01, r02, px = P[p, 0], P[p, 1], P[p, 2], P[p, 3]
            r10, r11, r12, py = P[p, 4], P[p, 5], P[p, 6], P[p, 7]
            r20, r21, r22, pz = P[p, 8], P[p, 9], P[p, 10], P[p, 11]
        r00, r01, r02, px, r10, r11, r12, py, r20, r21, r22, pz = compose(
            r00, r01, r02, px, r10, r11, r12, py, r20, r21, r22, pz, C[j])
        if kind[j] == 0:
            c, s = cos_sin(q[j])
            r00, r01, r10, r11, r20, r21 = turn(r00, r01, r10, r11, r20, r21, c, s)
        else:
            px += q[j] * r02
            py += q[j] * r12
            pz += q[j] * r22
        P[j, 0], P[j, 1], P[j, 2], P[j, 3] = r00, r01, r02, px
        P[j, 4], P[j, 5], P[j, 6], P[j, 7] = r10, r11, r12, py
        P[j, 8], P[j, 9], P[j, 10], P[j, 11] = r20, r21, r22, pz


@jit_callee
def place(P: Array, link: IntArray, G: Array, W: Array) -> None:
    """World poses ``W`` ``(S, 12)`` of the shapes from the joint frames ``P``."""
    for k in range(link.shape[0]):
        j = link[k]
        if j < 0:
            for e in range(12):
                W[k, e] = G[k, e]
            continue
        W[k, 0], W[k, 1], W[k, 2], W[k, 3], W[k, 4], W[k, 5], W[k, 6], W[k, 7], W[k, 8], \
            W[k, 9], W[k, 10], W[k, 11] = compose(
                P[j, 0], P[j, 1], P[j, 2], P[j, 3], P[j, 4], P[j, 5], P[j, 6], P[j, 7],
                P[j, 8], P[j, 9], P[j, 10], P[j, 11], G[k])


@jit_numba_inline
def _box_sphere(W: Array, box: int, centre: tuple[float, float, float], e: Array,
                sx: float, sy: float, sz: float) -> float:
    """Distance from the sphere centre ``s`` to box ``box`` (0 inside)."""
    dx, dy, dz = sx - centre[0], sy - centre[1], sz - centre[2]
    out = 0.0
    for i in range(3):  # the centre in the box's axes, clamped to its half sizes
        v = W[box, i] * dx + W[box, 4 + i] * dy + W[box, 8 + i] * dz
        h = e[box, i]
        if v > h:
            out += (v - h) ** 2
        elif v < -h:
            out += (v + h) ** 2
    return math.sqrt(out)


@jit_numba_inline
def _status(W: Array, a: int, b: int, c: Array, e: Array, kind: IntArray,
            margin: float) -> int:
    """0: shapes ``a`` and ``b`` are certainly more than ``margin`` apart (bounding
    spheres, then the bounding boxes' 15 axes); 2: they certainly overlap by more than
    ``margin`` (exact tests of two boxes, two spheres, a box and a sphere); 1: coal
    decides (near contact, cylinders, meshes).

    Each helper numba inlines has one call site here (the separating-axis test runs in
    a loop of two passes rather than at two sites): numba types the caller again for
    every site it inlines, which cost most of the collision kernels' compile (issue 31).
    """
    # the bounding-box centres in the world
    ax = W[a, 0] * c[a, 0] + W[a, 1] * c[a, 1] + W[a, 2] * c[a, 2] + W[a, 3]
    ay = W[a, 4] * c[a, 0] + W[a, 5] * c[a, 1] + W[a, 6] * c[a, 2] + W[a, 7]
    az = W[a, 8] * c[a, 0] + W[a, 9] * c[a, 1] + W[a, 10] * c[a, 2] + W[a, 11]
    bx = W[b, 0] * c[b, 0] + W[b, 1] * c[b, 1] + W[b, 2] * c[b, 2] + W[b, 3]
    by = W[b, 4] * c[b, 0] + W[b, 5] * c[b, 1] + W[b, 6] * c[b, 2] + W[b, 7]
    bz = W[b, 8] * c[b, 0] + W[b, 9] * c[b, 1] + W[b, 10] * c[b, 2] + W[b, 11]
    dx, dy, dz = bx - ax, by - ay, bz - az
    dist = math.sqrt(dx * dx + dy * dy + dz * dz)
    ka, kb = kind[a], kind[b]
    ra = e[a, 0] if ka == KIND_SPHERE else math.sqrt(e[a, 0] ** 2 + e[a, 1] ** 2
                                                     + e[a, 2] ** 2)
    rb = e[b, 0] if kb == KIND_SPHERE else math.sqrt(e[b, 0] ** 2 + e[b, 1] ** 2
                                                     + e[b, 2] ** 2)
    if dist > ra + rb + margin:
        return 0
    if ka == KIND_SPHERE and kb == KIND_SPHERE:
        return 2 if dist < ra + rb - margin else 1
    # Pass 0: the boxes with the margin (a separating axis: apart). Pass 1, two boxes
    # only: the boxes shrunk by the margin, no epsilon (no separating axis: they
    # intersect).
    s0, s1, s2, u0, u1, u2 = e[a, 0], e[a, 1], e[a, 2], e[b, 0], e[b, 1], e[b, 2]
    gap, eps = margin, _EPS
    for shrunk in range(2):
        apart = _separated(W, a, b, dx, dy, dz, s0, s1, s2, u0, u1, u2, gap, eps)
        if shrunk == 1:
            return 1 if apart else 2
        if apart:
            return 0
        if not (ka == KIND_BOX and kb == KIND_BOX):
            break
        s0, s1, s2 = e[a, 0] - margin, e[a, 1] - margin, e[a, 2] - margin
        u0, u1, u2 = e[b, 0] - margin, e[b, 1] - margin, e[b, 2] - margin
        if not min(s0, s1, s2, u0, u1, u2) > 0.0:
            return 1
        gap, eps = 0.0, 0.0
    # a box and a sphere
    if ka == KIND_BOX and kb == KIND_SPHERE:
        box, cx, cy, cz, sx, sy, sz, r = a, ax, ay, az, bx, by, bz, rb
    elif ka == KIND_SPHERE and kb == KIND_BOX:
        box, cx, cy, cz, sx, sy, sz, r = b, bx, by, bz, ax, ay, az, ra
    else:
        return 1
    return 2 if _box_sphere(W, box, (cx, cy, cz), e, sx, sy, sz) < r - margin else 1


def pack(parent: IntArray, kind: IntArray, C: Array, link: IntArray, G: Array, c: Array,
         e: Array, shape_kind: IntArray, pa: IntArray, pb: IntArray, margin: float,
         parts: ConvexParts) -> tuple[IntArray, Array]:
    """The data of a collision model in the two vectors the kernels take (a numba call
    costs a fraction of a microsecond per argument): ``ints = [J, S, P, NP, NV, parent,
    kind, link, shape kind, pa, pb, part starts, part kinds, the parts' vertex starts and
    neighbours]`` and
    ``floats = [margin, C (J×12), G (S×12), c (S×3), e (S×3), part dims (NP×3), part
    boxes (NP×6), vertices (NV×3)]`` (``parts``: :mod:`acdm.collision.parts`).

    >>> from acdm.catalog.parts import Shape, translation
    >>> from acdm.collision.parts import convex_parts
    >>> parts = convex_parts([Shape("box", (1.0, 1.0, 1.0), translation(0, 0, 0))] * 2)
    >>> ints, floats = pack(np.array([-1]), np.array([0]), np.zeros((1, 12)),
    ...     np.array([0, -1]), np.zeros((2, 12)), np.zeros((2, 3)), np.ones((2, 3)),
    ...     np.array([0, 0]), np.array([0]), np.array([1]), 1e-2, parts)
    >>> ints[:16].tolist(), ints[16:].tolist() == [0] * 17 + [16], floats.shape
    ([1, 2, 1, 2, 0, -1, 0, 0, -1, 0, 0, 0, 1, 0, 1, 2], True, (67,))
    """
    J, S, P = parent.shape[0], link.shape[0], pa.shape[0]
    NP, NV = parts.kind.shape[0], parts.verts.shape[0]
    ints = np.concatenate([[J, S, P, NP, NV], parent, kind, link, shape_kind, pa, pb,
                           parts.start, parts.kind, parts.vint()]).astype(np.int64)
    floats = np.concatenate([[margin], C.reshape(-1), G.reshape(-1), c.reshape(-1),
                             e.reshape(-1), parts.dims.reshape(-1), parts.box.reshape(-1),
                             parts.verts.reshape(-1)]).astype(np.float64)
    return np.ascontiguousarray(ints), np.ascontiguousarray(floats)


@jit_inline_callee
def unpack(ints: IntArray, floats: Array) -> tuple[IntArray, IntArray, IntArray, IntArray,
                                                     IntArray, IntArray, Array, Array, Array,
                                                     Array, float]:
    J, S, P = ints[0], ints[1], ints[2]
    o = 5
    parent, kind = ints[o:o + J], ints[o + J:o + 2 * J]
    o += 2 * J
    link, shape_kind = ints[o:o + S], ints[o + S:o + 2 * S]
    o += 2 * S
    pa, pb = ints[o:o + P], ints[o + P:o + 2 * P]
    f = 1
    C = floats[f:f + 12 * J].reshape((J, 12))
    f += 12 * J
    G = floats[f:f + 12 * S].reshape((S, 12))
    f += 12 * S
    c = floats[f:f + 3 * S].reshape((S, 3))
    e = floats[f + 3 * S:f + 6 * S].reshape((S, 3))
    return parent, kind, link, shape_kind, pa, pb, C, G, c, e, floats[0]


@jit_inline_callee
def unpack_parts(ints: IntArray, floats: Array) -> tuple[IntArray, IntArray, IntArray,
                                                           Array, Array, Array]:
    """The convex parts (:mod:`acdm.collision.parts`) from the packed vectors."""
    J, S, P, NP, NV = ints[0], ints[1], ints[2], ints[3], ints[4]
    o = 5 + 2 * J + 2 * S + 2 * P
    pstart = ints[o:o + S + 1]
    o += S + 1
    pkind = ints[o:o + NP]
    vint = ints[o + NP:]
    f = 1 + 12 * J + 18 * S
    pdims = floats[f:f + 3 * NP].reshape((NP, 3))
    f += 3 * NP
    pbox = floats[f:f + 6 * NP].reshape((NP, 6))
    f += 6 * NP
    verts = floats[f:f + 3 * NV].reshape((NV, 3))
    return pstart, pkind, vint, pdims, pbox, verts


@jit_numba_inline
def _decide(W: Array, a: int, b: int, ints: IntArray, floats: Array, margin: float,
            work: Array, keep: IntArray) -> int:
    """The status of a pair the box tests left open, by GJK on the convex parts
    (:mod:`acdm.collision.gjk`): 0 when every part pair is more than ``margin`` apart,
    2 when two primitives shrunk by ``margin`` still overlap, else 1 (coal)."""
    pstart, pkind, vint, pdims, pbox, verts = unpack_parts(ints, floats)
    if shapes_apart(W, a, b, pstart, pkind, pdims, pbox, vint, verts, margin, work, keep):
        return 0
    if shapes_overlap(W, a, b, pstart, pkind, pdims, vint, verts, margin, work, keep):
        return 2
    return 1


@jit_inline_callee
def _pair_status(W: Array, a: int, b: int, c: Array, e: Array, kind: IntArray, margin: float,
                 ints: IntArray, floats: Array, work: Array, keep: IntArray) -> int:
    """:func:`_status`, then :func:`_decide` for an open pair with a cylinder or mesh
    (``work``, ``keep``: :func:`acdm.collision.gjk.gjk`'s work arrays)."""
    status = _status(W, a, b, c, e, kind, margin)
    if status == 1 and (kind[a] == KIND_OTHER or kind[b] == KIND_OTHER):
        return _decide(W, a, b, ints, floats, margin, work, keep)
    return status


#: Modes of :func:`pairs_pass`: every pair of every row, every row up to its first
#: certain collision, one joint vector with the pairs for coal listed.
BATCH, BATCH_FIRST, ONE = 0, 1, 2


@jit(types.int64(I1, F1, F1, U2, types.int64, F2, I1))
def pairs_pass(ints: IntArray, floats: Array, q: Array, out: NDArray[np.uint8], mode: int,
               W: Array, todo: IntArray) -> int:
    """The broad phase, the model's data as :func:`pack` made it, ``q`` the joint
    vectors one after the other (``(N·J,)``), ``W`` ``(S, 12)`` the shapes' poses (work
    array, or the output of :data:`ONE`). One entry point for both uses (each entry point
    compiles the pair tests and GJK again; issue 31).

    - :data:`BATCH`, :data:`BATCH_FIRST`: for every row ``n < N = out.shape[0]`` and pair
      ``k``, ``out[n, k]`` the pair's status (0 apart, 1 for coal, 2 colliding; ``out``
      ``(N, P)`` uint8, zeros on entry); :data:`BATCH_FIRST`: a row stops at its first
      certain collision (the later pairs stay 0). Returns 0.
    - :data:`ONE`: one joint vector (``N = 1``, ``out`` unused): the shape poses into
      ``W`` and the pairs coal must decide into ``todo``; returns their number, ``-1``
      when a pair certainly collides (the rest is then skipped).

    Returns ``-2`` when a row (the rows before it done) holds a non-finite value."""
    parent, kind, link, shape_kind, pa, pb, C, G, c, e, margin = unpack(ints, floats)
    J = parent.shape[0]
    one = mode == ONE
    first = mode == BATCH_FIRST
    rows = 1 if one else out.shape[0]
    P = np.empty((max(J, 1), 12))
    work, keep = np.empty((8, 3)), np.empty(4, dtype=np.int64)
    count = 0
    for n in range(rows):
        qn = q[n * J:(n + 1) * J]
        for j in range(J):
            if not math.isfinite(qn[j]):
                return -2
        joint_frames(parent, kind, C, qn, P)
        place(P, link, G, W)
        for k in range(pa.shape[0]):
            status = _pair_status(W, pa[k], pb[k], c, e, shape_kind, margin, ints, floats,
                                  work, keep)
            if one:
                if status == 2:
                    return -1
                if status == 1:
                    todo[count] = k
                    count += 1
                continue
            out[n, k] = status
            if first and status == 2:
                break
    return count


@jit(BOOL(I1, F1, F2, F3))
def shape_poses(ints: IntArray, floats: Array, q: Array, out: Array) -> bool:
    """World poses (3×4 row-major) of every shape for every row of ``q``: ``out``
    ``(N, S, 12)``. False when ``q`` holds a non-finite value."""
    parent, kind, link, _, _, _, C, G, _, _, _ = unpack(ints, floats)
    J = parent.shape[0]
    P = np.empty((max(J, 1), 12))
    for n in range(q.shape[0]):
        for j in range(J):
            if not math.isfinite(q[n, j]):
                return False
        joint_frames(parent, kind, C, q[n], P)
        place(P, link, G, out[n])
    return True
