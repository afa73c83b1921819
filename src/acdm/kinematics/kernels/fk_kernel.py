"""Compiled forward kinematics over a chain's packed parameters.

Every kernel takes ``params`` (:attr:`acdm.kinematics.compiled.CompiledChain.params`: joint
count, DOF, kinds, q columns and the constants ``C_0 … C_n``), ``bounds`` (``2·dof``
values: the lowest values of ``q``'s columns, then the highest;
:attr:`~acdm.kinematics.compiled.CompiledChain.free` for none), the full joint
vector(s) ``q`` and a preallocated output, and returns whether ``q`` has the expected
length and only finite entries within the bounds (when it returns False the output is
meaningless and the caller reports the bad input or the values out of range). Checking
the ranges here costs a comparison a joint; in Python before the call it cost more than
the kinematics. Kernels release the GIL, so that threads can share a
batch (:mod:`acdm.kinematics.kernels.threads`). The signatures are fixed (float64, C
order), so nothing is ever compiled per call or per robot; another dtype or layout
raises ``TypeError`` (the caller converts and retries).

The pose is carried as twelve scalars (rotation rows and origin): a step costs a 3×4
affine product and, for an R joint, a rotation of two columns.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from acdm.kinematics.kernels.jit import BOOL, F1, F2, F3, jit, jit_callee, jit_inline
from acdm.kinematics.kernels.trig import cos_sin, cos_sin_into

__all__ = ["BLOCK", "compose", "fk_batch", "fk_one", "fk_pose", "fk_rows", "pose_cs", "q_ok",
           "rows_ok",
           "turn"]

#: Rows per block of a batch (their cosines and sines are computed together).
BLOCK = 256

Array = NDArray[np.float64]


@jit(BOOL(F1, F1, F1))
def q_ok(params: Array, bounds: Array, q: Array) -> bool:
    """Whether ``q`` ``(dof,)`` has the chain's DOF and only finite entries within
    ``bounds`` (``2·dof``: lowest values, then highest)."""
    n = q.shape[0]
    if n != int(params[1]) or bounds.shape[0] != 2 * n:
        return False
    for k in range(n):
        v = q[k]
        if not (math.isfinite(v) and bounds[k] <= v <= bounds[n + k]):
            return False
    return True


@jit_inline
def rows_ok(params: Array, bounds: Array, q: Array) -> bool:
    """:func:`q_ok` for every row of ``q`` ``(N, dof)``, in one loop over the batch."""
    n = q.shape[1]
    if n != int(params[1]) or bounds.shape[0] != 2 * n:
        return False
    for i in range(q.shape[0]):
        for k in range(n):
            v = q[i, k]
            if not (math.isfinite(v) and bounds[k] <= v <= bounds[n + k]):
                return False
    return True


@jit_inline
def compose(r00: float, r01: float, r02: float, px: float, r10: float, r11: float,
            r12: float, py: float, r20: float, r21: float, r22: float, pz: float,
            k: Array) -> tuple[float, float, float, float, float, float, float, float,
                               float, float, float, float]:
    """The pose ``[R | p]`` (twelve scalars, rows then origin) times the constant
    transform whose top 3×4 rows are ``k`` (12 values, row-major): ``[R·K | p + R·k]``.
    Inlined, so the pose stays in registers."""
    px += r00 * k[3] + r01 * k[7] + r02 * k[11]
    py += r10 * k[3] + r11 * k[7] + r12 * k[11]
    pz += r20 * k[3] + r21 * k[7] + r22 * k[11]
    a0 = r00 * k[0] + r01 * k[4] + r02 * k[8]
    a1 = r00 * k[1] + r01 * k[5] + r02 * k[9]
    r02 = r00 * k[2] + r01 * k[6] + r02 * k[10]
    a3 = r10 * k[0] + r11 * k[4] + r12 * k[8]
    a4 = r10 * k[1] + r11 * k[5] + r12 * k[9]
    r12 = r10 * k[2] + r11 * k[6] + r12 * k[10]
    a6 = r20 * k[0] + r21 * k[4] + r22 * k[8]
    a7 = r20 * k[1] + r21 * k[5] + r22 * k[9]
    r22 = r20 * k[2] + r21 * k[6] + r22 * k[10]
    return a0, a1, r02, px, a3, a4, r12, py, a6, a7, r22, pz


@jit_inline
def turn(r00: float, r01: float, r10: float, r11: float, r20: float, r21: float,
         cs: float, sn: float) -> tuple[float, float, float, float, float, float]:
    """The first two columns of ``R`` after a turn by ``θ`` about its own z axis
    (``R · Rz(θ)``, with ``cs, sn = cos θ, sin θ``)."""
    return (cs * r00 + sn * r01, cs * r01 - sn * r00, cs * r10 + sn * r11,
            cs * r11 - sn * r10, cs * r20 + sn * r21, cs * r21 - sn * r20)


@jit_callee
def pose_cs(params: Array, q: Array, c: Array, s: Array, out: Array) -> None:
    """The end pose for one joint vector ``q`` ``(dof,)`` into ``out`` ``(4, 4)``, with
    ``c[j], s[j]`` the cosine and sine of R joint ``j`` (chain order)."""
    n = int(params[0])
    o = 2 + 2 * n
    r00, r01, r02, px = params[o], params[o + 1], params[o + 2], params[o + 3]
    r10, r11, r12, py = params[o + 4], params[o + 5], params[o + 6], params[o + 7]
    r20, r21, r22, pz = params[o + 8], params[o + 9], params[o + 10], params[o + 11]
    for j in range(n + 1):
        if j > 0:
            r00, r01, r02, px, r10, r11, r12, py, r20, r21, r22, pz = compose(
                r00, r01, r02, px, r10, r11, r12, py, r20, r21, r22, pz,
                params[o + 16 * j: o + 16 * j + 12])
        if j < n:
            if params[2 + j] == 0.0:
                r00, r01, r10, r11, r20, r21 = turn(r00, r01, r10, r11, r20, r21, c[j], s[j])
            else:
                v = q[int(params[2 + n + j])]
                px += v * r02
                py += v * r12
                pz += v * r22
    out[0, 0], out[0, 1], out[0, 2], out[0, 3] = r00, r01, r02, px
    out[1, 0], out[1, 1], out[1, 2], out[1, 3] = r10, r11, r12, py
    out[2, 0], out[2, 1], out[2, 2], out[2, 3] = r20, r21, r22, pz
    out[3, 0], out[3, 1], out[3, 2], out[3, 3] = 0.0, 0.0, 0.0, 1.0


@jit_callee
def fk_pose(params: Array, q: Array, out: Array) -> None:
    """The end pose for one joint vector ``q`` ``(dof,)`` into ``out`` ``(4, 4)``."""
    n = int(params[0])
    c, s = np.empty(n), np.empty(n)
    for j in range(n):
        c[j], s[j] = cos_sin(q[int(params[2 + n + j])])
    pose_cs(params, q, c, s, out)


@jit_callee
def fk_rows(params: Array, q: Array, out: Array, start: int, stop: int) -> None:
    """Poses of rows ``start…stop−1``, the block's poses side by side (one array per
    pose entry) so that every step runs as one vectorised loop over the block, the
    cosines and sines included (:func:`acdm.kinematics.kernels.trig.cos_sin_into`)."""
    n = int(params[0])
    o = 2 + 2 * n
    m = stop - start
    P = np.empty((12, m))
    for e in range(12):
        P[e, :] = params[o + e]
    v, c, s = np.empty(m), np.empty(m), np.empty(m)
    for j in range(n + 1):
        if j > 0:
            k = params[o + 16 * j: o + 16 * j + 12]
            k0, k1, k2, k3, k4, k5 = k[0], k[1], k[2], k[3], k[4], k[5]
            k6, k7, k8, k9, k10, k11 = k[6], k[7], k[8], k[9], k[10], k[11]
            for r in range(3):
                x, y, z, w = P[4 * r], P[4 * r + 1], P[4 * r + 2], P[4 * r + 3]
                for i in range(m):
                    a, b, d = x[i], y[i], z[i]
                    w[i] += a * k3 + b * k7 + d * k11
                    x[i] = a * k0 + b * k4 + d * k8
                    y[i] = a * k1 + b * k5 + d * k9
                    z[i] = a * k2 + b * k6 + d * k10
        if j < n:
            col = int(params[2 + n + j])
            for i in range(m):
                v[i] = q[start + i, col]
            if params[2 + j] == 0.0:
                cos_sin_into(v, c, s)
                for r in range(3):
                    x, y = P[4 * r], P[4 * r + 1]
                    for i in range(m):
                        a, b = x[i], y[i]
                        x[i] = c[i] * a + s[i] * b
                        y[i] = c[i] * b - s[i] * a
            else:
                for r in range(3):
                    z, w = P[4 * r + 2], P[4 * r + 3]
                    for i in range(m):
                        w[i] += v[i] * z[i]
    for i in range(m):
        T = out[start + i]
        for e in range(12):
            T[e // 4, e % 4] = P[e, i]
        T[3, 0], T[3, 1], T[3, 2], T[3, 3] = 0.0, 0.0, 0.0, 1.0


@jit(BOOL(F1, F1, F1, F2))
def fk_one(params: Array, bounds: Array, q: Array, out: Array) -> bool:
    """One pose: ``q`` ``(dof,)`` → ``out`` ``(4, 4)``."""
    if not q_ok(params, bounds, q):
        return False
    fk_pose(params, q, out)
    return True


@jit(BOOL(F1, F1, F2, F3))
def fk_batch(params: Array, bounds: Array, q: Array, out: Array) -> bool:
    """A batch on one core: ``q`` ``(N, dof)`` → ``out`` ``(N, 4, 4)``."""
    if not rows_ok(params, bounds, q):
        return False
    for start in range(0, q.shape[0], BLOCK):
        fk_rows(params, q, out, start, min(start + BLOCK, q.shape[0]))
    return True
