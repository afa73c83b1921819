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

from acdm.kinematics.kernels.fk_kernel import compose, turn
from acdm.kinematics.kernels.jit import BOOL, F1, F2, F3, I1, jit, jit_inline
from acdm.kinematics.kernels.trig import cos_sin

__all__ = ["KIND_BOX", "KIND_OTHER", "KIND_SPHERE", "broad_phase", "joint_frames", "one_pass",
           "pack", "shape_poses"]

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]
#: Added to every |rotation entry| of the OBB test (Ericson's epsilon).
_EPS = 1e-9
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


@jit(None)
def _place(P: Array, link: IntArray, G: Array, W: Array) -> None:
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


@jit_inline
def _centre(W: Array, k: int, c: Array) -> tuple[float, float, float]:
    """World position of shape ``k``'s bounding-box centre."""
    return (W[k, 0] * c[k, 0] + W[k, 1] * c[k, 1] + W[k, 2] * c[k, 2] + W[k, 3],
            W[k, 4] * c[k, 0] + W[k, 5] * c[k, 1] + W[k, 6] * c[k, 2] + W[k, 7],
            W[k, 8] * c[k, 0] + W[k, 9] * c[k, 1] + W[k, 10] * c[k, 2] + W[k, 11])


@jit_inline
def _separated(W: Array, a: int, b: int, dx: float, dy: float, dz: float, A0: float,
               A1: float, A2: float, eb0: float, eb1: float, eb2: float, margin: float,
               eps: float) -> bool:
    """The separating-axis test of two boxes (half sizes ``A`` and ``eb``, axes the
    rotations of shapes ``a`` and ``b`` in ``W``, centres ``d`` apart): True when one of
    the 15 axes shows a gap larger than ``margin``. With ``eps > 0`` (Ericson's guard
    against near-parallel edges) a True is certain; with ``eps = 0`` and no axis
    separating, the boxes certainly intersect."""
    # R_ij = A_i · B_j (columns of the two rotations), Q_ij = |R_ij| + eps; t = d in A.
    a0, a1, a2, a4, a5, a6, a8, a9, a10 = (W[a, 0], W[a, 1], W[a, 2], W[a, 4], W[a, 5],
                                           W[a, 6], W[a, 8], W[a, 9], W[a, 10])
    b0, b1, b2, b4, b5, b6, b8, b9, b10 = (W[b, 0], W[b, 1], W[b, 2], W[b, 4], W[b, 5],
                                           W[b, 6], W[b, 8], W[b, 9], W[b, 10])
    R00, R01, R02 = a0 * b0 + a4 * b4 + a8 * b8, a0 * b1 + a4 * b5 + a8 * b9, \
        a0 * b2 + a4 * b6 + a8 * b10
    R10, R11, R12 = a1 * b0 + a5 * b4 + a9 * b8, a1 * b1 + a5 * b5 + a9 * b9, \
        a1 * b2 + a5 * b6 + a9 * b10
    R20, R21, R22 = a2 * b0 + a6 * b4 + a10 * b8, a2 * b1 + a6 * b5 + a10 * b9, \
        a2 * b2 + a6 * b6 + a10 * b10
    Q00, Q01, Q02 = abs(R00) + eps, abs(R01) + eps, abs(R02) + eps
    Q10, Q11, Q12 = abs(R10) + eps, abs(R11) + eps, abs(R12) + eps
    Q20, Q21, Q22 = abs(R20) + eps, abs(R21) + eps, abs(R22) + eps
    t0 = a0 * dx + a4 * dy + a8 * dz
    t1 = a1 * dx + a5 * dy + a9 * dz
    t2 = a2 * dx + a6 * dy + a10 * dz
    # A's axes, then B's.
    if abs(t0) > A0 + eb0 * Q00 + eb1 * Q01 + eb2 * Q02 + margin:
        return True
    if abs(t1) > A1 + eb0 * Q10 + eb1 * Q11 + eb2 * Q12 + margin:
        return True
    if abs(t2) > A2 + eb0 * Q20 + eb1 * Q21 + eb2 * Q22 + margin:
        return True
    if abs(t0 * R00 + t1 * R10 + t2 * R20) > A0 * Q00 + A1 * Q10 + A2 * Q20 + eb0 + margin:
        return True
    if abs(t0 * R01 + t1 * R11 + t2 * R21) > A0 * Q01 + A1 * Q11 + A2 * Q21 + eb1 + margin:
        return True
    if abs(t0 * R02 + t1 * R12 + t2 * R22) > A0 * Q02 + A1 * Q12 + A2 * Q22 + eb2 + margin:
        return True
    # The nine edge-edge axes A_i × B_j (not unit: a gap along them is at least as
    # large in space, so a separation found here is real).
    if abs(t2 * R10 - t1 * R20) > A1 * Q20 + A2 * Q10 + eb1 * Q02 + eb2 * Q01 + margin:
        return True
    if abs(t2 * R11 - t1 * R21) > A1 * Q21 + A2 * Q11 + eb0 * Q02 + eb2 * Q00 + margin:
        return True
    if abs(t2 * R12 - t1 * R22) > A1 * Q22 + A2 * Q12 + eb0 * Q01 + eb1 * Q00 + margin:
        return True
    if abs(t0 * R20 - t2 * R00) > A0 * Q20 + A2 * Q00 + eb1 * Q12 + eb2 * Q11 + margin:
        return True
    if abs(t0 * R21 - t2 * R01) > A0 * Q21 + A2 * Q01 + eb0 * Q12 + eb2 * Q10 + margin:
        return True
    if abs(t0 * R22 - t2 * R02) > A0 * Q22 + A2 * Q02 + eb0 * Q11 + eb1 * Q10 + margin:
        return True
    if abs(t1 * R00 - t0 * R10) > A0 * Q10 + A1 * Q00 + eb1 * Q22 + eb2 * Q21 + margin:
        return True
    if abs(t1 * R01 - t0 * R11) > A0 * Q11 + A1 * Q01 + eb0 * Q22 + eb2 * Q20 + margin:
        return True
    return bool(abs(t1 * R02 - t0 * R12) > A0 * Q12 + A1 * Q02 + eb0 * Q21 + eb1 * Q20
                + margin)


@jit_inline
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


@jit_inline
def _status(W: Array, a: int, b: int, c: Array, e: Array, kind: IntArray,
            margin: float) -> int:
    """0: shapes ``a`` and ``b`` are certainly more than ``margin`` apart (bounding
    spheres, then the bounding boxes' 15 axes); 2: they certainly overlap by more than
    ``margin`` (exact tests of two boxes, two spheres, a box and a sphere); 1: coal
    decides (near contact, cylinders, meshes)."""
    ax, ay, az = _centre(W, a, c)
    bx, by, bz = _centre(W, b, c)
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
    if _separated(W, a, b, dx, dy, dz, e[a, 0], e[a, 1], e[a, 2], e[b, 0], e[b, 1], e[b, 2],
                  margin, _EPS):
        return 0
    if ka == KIND_BOX and kb == KIND_BOX:
        s0, s1, s2 = e[a, 0] - margin, e[a, 1] - margin, e[a, 2] - margin
        u0, u1, u2 = e[b, 0] - margin, e[b, 1] - margin, e[b, 2] - margin
        if min(s0, s1, s2, u0, u1, u2) > 0.0 and not _separated(
                W, a, b, dx, dy, dz, s0, s1, s2, u0, u1, u2, 0.0, 0.0):
            return 2  # the boxes shrunk by the margin intersect
        return 1
    if ka == KIND_BOX and kb == KIND_SPHERE:
        return 2 if _box_sphere(W, a, (ax, ay, az), e, bx, by, bz) < rb - margin else 1
    if ka == KIND_SPHERE and kb == KIND_BOX:
        return 2 if _box_sphere(W, b, (bx, by, bz), e, ax, ay, az) < ra - margin else 1
    return 1


def pack(parent: IntArray, kind: IntArray, C: Array, link: IntArray, G: Array, c: Array,
         e: Array, shape_kind: IntArray, pa: IntArray, pb: IntArray,
         margin: float) -> tuple[IntArray, Array]:
    """The data of a collision model in the two vectors the kernels take (a numba call
    costs a fraction of a microsecond per argument): ``ints = [J, S, P, parent, kind,
    link, shape kind, pa, pb]`` and ``floats = [margin, C (J×12), G (S×12), c (S×3),
    e (S×3)]``.

    >>> ints, floats = pack(np.array([-1]), np.array([0]), np.zeros((1, 12)),
    ...     np.array([0, -1]), np.zeros((2, 12)), np.zeros((2, 3)), np.ones((2, 3)),
    ...     np.array([0, 0]), np.array([0]), np.array([1]), 1e-2)
    >>> ints.tolist(), floats.shape
    ([1, 2, 1, -1, 0, 0, -1, 0, 0, 0, 1], (49,))
    """
    J, S, P = parent.shape[0], link.shape[0], pa.shape[0]
    ints = np.concatenate([[J, S, P], parent, kind, link, shape_kind, pa, pb]).astype(np.int64)
    floats = np.concatenate([[margin], C.reshape(-1), G.reshape(-1), c.reshape(-1),
                             e.reshape(-1)]).astype(np.float64)
    return np.ascontiguousarray(ints), np.ascontiguousarray(floats)


@jit_inline
def _unpack(ints: IntArray, floats: Array) -> tuple[IntArray, IntArray, IntArray, IntArray,
                                                     IntArray, IntArray, Array, Array, Array,
                                                     Array, float]:
    J, S, P = ints[0], ints[1], ints[2]
    o = 3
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


@jit(BOOL(I1, F1, F2, U2))
def broad_phase(ints: IntArray, floats: Array, q: Array, out: NDArray[np.uint8]) -> bool:
    """For every row of ``q`` ``(N, J)`` and pair ``k``: ``out[n, k]`` is the pair's
    :func:`_status` (0 apart, 1 for coal, 2 colliding; ``out`` ``(N, P)`` uint8), the
    model's data as :func:`pack` made it. False when ``q`` holds a non-finite value."""
    parent, kind, link, shape_kind, pa, pb, C, G, c, e, margin = _unpack(ints, floats)
    J, S = parent.shape[0], link.shape[0]
    P = np.empty((max(J, 1), 12))
    W = np.empty((S, 12))
    for n in range(q.shape[0]):
        for j in range(J):
            if not math.isfinite(q[n, j]):
                return False
        joint_frames(parent, kind, C, q[n], P)
        _place(P, link, G, W)
        for k in range(pa.shape[0]):
            out[n, k] = _status(W, pa[k], pb[k], c, e, shape_kind, margin)
    return True


@jit(types.int64(I1, F1, F1, F2, I1))
def one_pass(ints: IntArray, floats: Array, q: Array, W: Array, todo: IntArray) -> int:
    """One joint vector ``q`` ``(J,)``: shape poses into ``W`` ``(S, 12)`` and the pairs
    coal must decide into ``todo``; returns their number, ``-1`` when a pair certainly
    collides (the rest is then skipped), ``-2`` for a non-finite ``q``."""
    parent, kind, link, shape_kind, pa, pb, C, G, c, e, margin = _unpack(ints, floats)
    J = parent.shape[0]
    for j in range(J):
        if not math.isfinite(q[j]):
            return -2
    P = np.empty((max(J, 1), 12))
    joint_frames(parent, kind, C, q, P)
    _place(P, link, G, W)
    count = 0
    for k in range(pa.shape[0]):
        status = _status(W, pa[k], pb[k], c, e, shape_kind, margin)
        if status == 2:
            return -1
        if status == 1:
            todo[count] = k
            count += 1
    return count


@jit(BOOL(I1, F1, F2, F3))
def shape_poses(ints: IntArray, floats: Array, q: Array, out: Array) -> bool:
    """World poses (3×4 row-major) of every shape for every row of ``q``: ``out``
    ``(N, S, 12)``. False when ``q`` holds a non-finite value."""
    parent, kind, link, _, _, _, C, G, _, _, _ = _unpack(ints, floats)
    J = parent.shape[0]
    P = np.empty((max(J, 1), 12))
    for n in range(q.shape[0]):
        for j in range(J):
            if not math.isfinite(q[n, j]):
                return False
        joint_frames(parent, kind, C, q[n], P)
        _place(P, link, G, out[n])
    return True
