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

A pair is *apart* when the bounding spheres or one of the 15 separating axes of the two
boxes (Gottschalk's OBB test, as in Ericson, *Real-Time Collision Detection*, 4.4.1,
with his small epsilon on the rotation entries against near-parallel edges) leave a
gap larger than ``margin``: the shapes inside are then certainly apart. Every other
pair is a *candidate*, decided by coal (:mod:`acdm.collision.model`): the broad phase
only ever skips pairs that cannot touch.
"""

from __future__ import annotations

import math

import numpy as np
from numba import types
from numpy.typing import NDArray

from acdm.kinematics.kernels.fk_kernel import compose, turn
from acdm.kinematics.kernels.jit import BOOL, F1, F2, F3, I1, jit, jit_inline
from acdm.kinematics.kernels.trig import cos_sin

__all__ = ["broad_phase", "joint_frames", "shape_poses"]

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]
#: Added to every |rotation entry| of the OBB test (Ericson's epsilon).
_EPS = 1e-9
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
def _apart(W: Array, a: int, b: int, c: Array, e: Array, margin: float) -> bool:
    """Whether the bounding boxes of shapes ``a`` and ``b`` (poses in ``W``) are more
    than ``margin`` apart (conservative: True only when they are)."""
    # Box centres in the world.
    ax = W[a, 0] * c[a, 0] + W[a, 1] * c[a, 1] + W[a, 2] * c[a, 2] + W[a, 3]
    ay = W[a, 4] * c[a, 0] + W[a, 5] * c[a, 1] + W[a, 6] * c[a, 2] + W[a, 7]
    az = W[a, 8] * c[a, 0] + W[a, 9] * c[a, 1] + W[a, 10] * c[a, 2] + W[a, 11]
    bx = W[b, 0] * c[b, 0] + W[b, 1] * c[b, 1] + W[b, 2] * c[b, 2] + W[b, 3]
    by = W[b, 4] * c[b, 0] + W[b, 5] * c[b, 1] + W[b, 6] * c[b, 2] + W[b, 7]
    bz = W[b, 8] * c[b, 0] + W[b, 9] * c[b, 1] + W[b, 10] * c[b, 2] + W[b, 11]
    dx, dy, dz = bx - ax, by - ay, bz - az
    ra = math.sqrt(e[a, 0] ** 2 + e[a, 1] ** 2 + e[a, 2] ** 2)
    rb = math.sqrt(e[b, 0] ** 2 + e[b, 1] ** 2 + e[b, 2] ** 2)
    reach = ra + rb + margin
    if dx * dx + dy * dy + dz * dz > reach * reach:
        return True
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
    Q00, Q01, Q02 = abs(R00) + _EPS, abs(R01) + _EPS, abs(R02) + _EPS
    Q10, Q11, Q12 = abs(R10) + _EPS, abs(R11) + _EPS, abs(R12) + _EPS
    Q20, Q21, Q22 = abs(R20) + _EPS, abs(R21) + _EPS, abs(R22) + _EPS
    t0 = a0 * dx + a4 * dy + a8 * dz
    t1 = a1 * dx + a5 * dy + a9 * dz
    t2 = a2 * dx + a6 * dy + a10 * dz
    eb0, eb1, eb2 = e[b, 0], e[b, 1], e[b, 2]
    A0, A1, A2 = e[a, 0], e[a, 1], e[a, 2]
    # A's axes.
    if abs(t0) > A0 + eb0 * Q00 + eb1 * Q01 + eb2 * Q02 + margin:
        return True
    if abs(t1) > A1 + eb0 * Q10 + eb1 * Q11 + eb2 * Q12 + margin:
        return True
    if abs(t2) > A2 + eb0 * Q20 + eb1 * Q21 + eb2 * Q22 + margin:
        return True
    # B's axes.
    if abs(t0 * R00 + t1 * R10 + t2 * R20) > A0 * Q00 + A1 * Q10 + A2 * Q20 + eb0 + margin:
        return True
    if abs(t0 * R01 + t1 * R11 + t2 * R21) > A0 * Q01 + A1 * Q11 + A2 * Q21 + eb1 + margin:
        return True
    if abs(t0 * R02 + t1 * R12 + t2 * R22) > A0 * Q02 + A1 * Q12 + A2 * Q22 + eb2 + margin:
        return True
    # The nine edge-edge axes A_i × B_j (not unit: a gap along them is at least as
    # large in space, so the test stays conservative).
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


@jit(BOOL(I1, I1, F2, F2, I1, F2, F2, F2, I1, I1, F1, U2))
def broad_phase(parent: IntArray, kind: IntArray, C: Array, q: Array, link: IntArray,
                G: Array, c: Array, e: Array, pa: IntArray, pb: IntArray, margin: Array,
                out: NDArray[np.uint8]) -> bool:
    """For every row of ``q`` ``(N, J)``: ``out[n, k] = 1`` when pair ``k`` is a
    candidate, ``0`` when it is apart (``out`` ``(N, P)`` uint8). ``margin`` is a
    one-element array (robot length unit). False when ``q`` holds a non-finite value."""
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
            out[n, k] = 0 if _apart(W, pa[k], pb[k], c, e, margin[0]) else 1
    return True


@jit(BOOL(I1, I1, F2, F2, I1, F2, F3))
def shape_poses(parent: IntArray, kind: IntArray, C: Array, q: Array, link: IntArray,
                G: Array, out: Array) -> bool:
    """World poses (3×4 row-major) of every shape for every row of ``q``: ``out``
    ``(N, S, 12)``. False when ``q`` holds a non-finite value."""
    J = parent.shape[0]
    P = np.empty((max(J, 1), 12))
    for n in range(q.shape[0]):
        for j in range(J):
            if not math.isfinite(q[n, j]):
                return False
        joint_frames(parent, kind, C, q[n], P)
        _place(P, link, G, out[n])
    return True
