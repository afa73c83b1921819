"""The closed-form families, compiled: a transcription of :mod:`acdm.ik.closed.spherical`
and :mod:`acdm.ik.closed.three_parallel` on the subproblems of
:mod:`acdm.ik.kernels.subproblem_kernel`, writing the angle sets in the same order.

A chain is read from ``data`` (see :mod:`acdm.ik.kernels.closed_kernel` for the
layout): axis ``i`` at ``data[AXES + 3 i]``, its point at ``data[POINTS + 3 i]``, the
tool pose at ``q = 0`` at ``data[TOOL]`` (16, row-major). Every solver writes up to 8
rows of ``q`` ``(8, 6)`` with their ``flags`` (bit 0: every subproblem exact, bit 1:
an angle was free) and returns how many it wrote.
"""

from __future__ import annotations

from typing import Any

import numba
import numpy as np
from numpy.typing import NDArray

from acdm.ik.kernels.linked import jit_helper, jit_linked
from acdm.ik.kernels.subproblem_kernel import (
    add,
    dot,
    matmul,
    matvec,
    meeting_point,
    norm,
    perpendicular,
    rotation,
    scale,
    sp1,
    sp2,
    sp3,
    sp4,
    sub,
    transpose,
    wrap,
)
from acdm.kinematics.kernels.jit import jit_callee

__all__ = ["AXES", "FAMILY", "POINTS", "TOOL", "arm_wrist", "rotation_06", "spherical",
           "spherical_frame", "three_parallel", "tool", "vector"]

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]
V = Any
R = Any

#: Offsets in ``data``: 6 axes, 6 points (3 each), the tool pose at ``q = 0`` (16).
AXES, POINTS, TOOL = 8, 26, 44

_t: Any = numba.types
_F1, _F2, _I1 = _t.float64[::1], _t.float64[:, ::1], _t.int64[::1]
_V3 = _t.UniTuple(_t.float64, 3)
#: The signature of a family's solver ``(data, T, free, rel, q, flags) -> rows``; each is
#: compiled once and called by symbol (:mod:`acdm.ik.kernels.linked`).
FAMILY: Any = _t.int64(_F1, _F2, _F1, _t.float64, _F2, _I1)


@jit_helper
def vector(data: Array, at: int) -> V:
    return (data[at], data[at + 1], data[at + 2])


@jit_helper
def tool(data: Array, T: Array, x: V) -> V:
    """Where the point ``x`` of the last link is when the tool is at ``T``: ``T M⁻¹ x``
    (:func:`acdm.ik.closed.wrist.tool_point`)."""
    d = sub(x, (data[TOOL + 3], data[TOOL + 7], data[TOOL + 11]))
    local = (data[TOOL] * d[0] + data[TOOL + 4] * d[1] + data[TOOL + 8] * d[2],
             data[TOOL + 1] * d[0] + data[TOOL + 5] * d[1] + data[TOOL + 9] * d[2],
             data[TOOL + 2] * d[0] + data[TOOL + 6] * d[1] + data[TOOL + 10] * d[2])
    return (T[0, 0] * local[0] + T[0, 1] * local[1] + T[0, 2] * local[2] + T[0, 3],
            T[1, 0] * local[0] + T[1, 1] * local[1] + T[1, 2] * local[2] + T[1, 3],
            T[2, 0] * local[0] + T[2, 1] * local[1] + T[2, 2] * local[2] + T[2, 3])


@jit_helper
def rotation_06(data: Array, T: Array) -> R:
    """``R_T · R_Mᵀ``: the rotation the six joints make."""
    RT = ((T[0, 0], T[0, 1], T[0, 2]), (T[1, 0], T[1, 1], T[1, 2]),
          (T[2, 0], T[2, 1], T[2, 2]))
    RMt = ((data[TOOL], data[TOOL + 4], data[TOOL + 8]),
           (data[TOOL + 1], data[TOOL + 5], data[TOOL + 9]),
           (data[TOOL + 2], data[TOOL + 6], data[TOOL + 10]))
    return matmul(RT, RMt)


@jit_callee
def _wrist(h4: V, h5: V, h6: V, R: R, free4: float, rel: float, q1: float, q2: float,
           q3: float, exact: bool, degenerate: bool, q: Array, flags: IntArray,
           at: int) -> int:
    """The wrist's angle sets after the arm's ``(q1, q2, q3)`` into rows ``at…``
    (:func:`acdm.ik.closed.wrist.wrist_angles`); returns the next free row."""
    n, a0, b0, a1, b1, p_exact, p_degenerate = sp2(matvec(R, h6), h6, h4, h5, -free4, rel)
    v = perpendicular(h6, h5)
    Rv = matvec(R, v)
    for i in range(n):
        t4, q5 = (a0, b0) if i == 0 else (a1, b1)
        q4 = -t4
        w = matvec(rotation(h5, -q5), matvec(rotation(h4, -q4), Rv))
        q6, l_exact, l_degenerate = sp1(v, w, h6, 0.0, rel)
        q[at, 0], q[at, 1], q[at, 2] = q1, q2, q3
        q[at, 3], q[at, 4], q[at, 5] = q4, q5, q6
        flags[at] = (int(exact and p_exact and l_exact)
                     + 2 * int(degenerate or p_degenerate or l_degenerate))
        at += 1
    return at


@jit_linked(_t.int64(_F1, _F2, _t.UniTuple(_V3, 3), _t.float64, _t.float64, _t.float64,
                     _t.boolean, _t.boolean, _t.float64, _t.float64, _F2, _I1, _t.int64))
def arm_wrist(data: Array, T: Array, R06: R, q1: float, q2: float, q3: float, exact: bool,
              degenerate: bool, free4: float, rel: float, q: Array, flags: IntArray,
              at: int) -> int:
    """The wrist's angle sets after the arm's ``(q1, q2, q3)`` (axes 1–3 from ``data``)
    into rows ``at…``; returns the next free row."""
    h0, h1, h2 = vector(data, AXES), vector(data, AXES + 3), vector(data, AXES + 6)
    R03 = matmul(matmul(rotation(h0, q1), rotation(h1, q2)), rotation(h2, q3))
    return _wrist(vector(data, AXES + 9), vector(data, AXES + 12), vector(data, AXES + 15),
                  matmul(transpose(R03), R06), free4, rel, q1, q2, q3, exact, degenerate,
                  q, flags, at)


@jit_helper
def _elbow(h0: V, t1: float, x: V, o0: V, o1: V, o2: V, h1: V, h2: V, p: V, free1: float,
           free2: float, rel: float) -> tuple[int, float, float, int, float, float, int]:
    """Joints 2 ∥ 3 of a planar two-link arm: with joint 1 at ``−t1``, the angles
    ``(q2, q3)`` that put the point ``p`` of link 3 at ``x`` (subproblem 3 for ``q3``,
    then 1 for ``q2``, :func:`acdm.ik.closed.spherical.spherical_ik` and
    :func:`acdm.ik.closed.three_parallel.three_parallel_ik`): ``(count, q2, q3, flags)``
    of each of the ≤ 2 (flags: bit 0 exact, bit 1 degenerate)."""
    y = add(o0, matvec(rotation(h0, t1), sub(x, o0)))
    f = add(o1, scale(h1, dot(h1, sub(y, o1))))
    n3, v0, v1, e3, d3 = sp3(sub(p, o2), sub(f, o2), h2, norm(sub(y, f)), free2, rel)
    q2a, q2b, fa, fb = 0.0, 0.0, 0, 0
    for j in range(n3):
        q3 = v0 if j == 0 else v1
        p3 = add(o2, matvec(rotation(h2, q3), sub(p, o2)))
        q2, e2, d2 = sp1(sub(p3, o1), sub(y, o1), h1, free1, rel)
        bits = int(e3 and e2) + 2 * int(d3 or d2)
        if j == 0:
            q2a, fa = q2, bits
        else:
            q2b, fb = q2, bits
    return n3, q2a, v0, fa, q2b, v1, fb


@jit_helper
def spherical_frame(data: Array, T: Array) -> tuple[V, V, R]:
    """The wrist centre ``c`` (where axes 4 and 5 meet, at ``q = 0``), where it is with
    the tool at ``T`` and the rotation the six joints make (:func:`rotation_06`)."""
    c = meeting_point(vector(data, AXES + 9), vector(data, POINTS + 9),
                      vector(data, AXES + 12), vector(data, POINTS + 12))
    return c, tool(data, T, c), rotation_06(data, T)


@jit_linked(_t.int64(_F1, _F2, _t.boolean, _F1, _t.float64, _F2, _I1))
def spherical(data: Array, T: Array, parallel: bool, free: Array, rel: float, q: Array,
              flags: IntArray) -> int:
    """Six R joints with axes 4–6 meeting and 2 ∥ 3 (``parallel``) or 1 ∩ 2
    (:func:`acdm.ik.closed.spherical.spherical_ik`); each arm solution's wrist angles
    are written as soon as it is found (the same order as the numpy path's)."""
    h0, h1, h2 = vector(data, AXES), vector(data, AXES + 3), vector(data, AXES + 6)
    o0, o1, o2 = vector(data, POINTS), vector(data, POINTS + 3), vector(data, POINTS + 6)
    c, ct, R06 = spherical_frame(data, T)
    at = 0
    if parallel:
        n1, u0, u1, e1, d1 = sp4(h1, sub(ct, o0), h0, dot(h1, sub(c, o0)), -free[0], 0.0, rel)
        for i in range(n1):
            t1 = u0 if i == 0 else u1
            n3, q2a, q3a, fa, q2b, q3b, fb = _elbow(h0, t1, ct, o0, o1, o2, h1, h2, c,
                                                    free[1], free[2], rel)
            for j in range(n3):
                q2, q3, bits = (q2a, q3a, fa) if j == 0 else (q2b, q3b, fb)
                at = arm_wrist(data, T, R06, -t1, q2, q3, (bits & 1) == 1 and e1,
                               (bits & 2) == 2 or d1, free[3], rel, q, flags, at)
    else:
        r = meeting_point(h0, o0, h1, o1)
        n3, v0, v1, e3, d3 = sp3(sub(c, o2), sub(r, o2), h2, norm(sub(ct, r)), free[2], rel)
        for j in range(n3):
            q3 = v0 if j == 0 else v1
            c3 = add(o2, matvec(rotation(h2, q3), sub(c, o2)))
            n2, a0, b0, a1, b1, e2, d2 = sp2(sub(ct, r), sub(c3, r), h0, h1, -free[0], rel)
            for i in range(n2):
                t1, q2 = (a0, b0) if i == 0 else (a1, b1)
                at = arm_wrist(data, T, R06, -t1, q2, q3, e3 and e2, d3 or d2, free[3],
                               rel, q, flags, at)
    return at


@jit_linked(FAMILY)
def three_parallel(data: Array, T: Array, free: Array, rel: float, q: Array,
                   flags: IntArray) -> int:
    """Six R joints with 2 ∥ 3 ∥ 4 and 5 ∩ 6
    (:func:`acdm.ik.closed.three_parallel.three_parallel_ik`)."""
    h0, k = vector(data, AXES), vector(data, AXES + 3)
    h4, h5 = vector(data, AXES + 12), vector(data, AXES + 15)
    o0, o1, o2 = vector(data, POINTS), vector(data, POINTS + 3), vector(data, POINTS + 6)
    o3, o4, o5 = vector(data, POINTS + 9), vector(data, POINTS + 12), vector(data, POINTS + 15)
    w = meeting_point(h4, o4, h5, o5)
    wt = tool(data, T, w)
    Rt = rotation_06(data, T)
    v = perpendicular(k, h0)
    at = 0
    n1, u0, u1, e1, d1 = sp4(k, sub(wt, o0), h0, dot(k, sub(w, o0)), -free[0], 0.0, rel)
    for i in range(n1):
        t1 = u0 if i == 0 else u1
        q1 = -t1
        A = matmul(rotation(h0, t1), Rt)
        n5, f0, f1, e5, d5 = sp4(k, h5, h4, dot(k, matvec(A, h5)), free[4], 0.0, rel)
        for j in range(n5):
            q5 = f0 if j == 0 else f1
            q6, e6, d6 = sp1(matvec(transpose(A), k), matvec(rotation(h4, -q5), k), h5,
                             free[5], rel)
            B = matmul(matmul(A, rotation(h5, -q6)), rotation(h4, -q5))
            theta = sp1(v, matvec(B, v), k, 0.0, rel)[0]
            x4 = sub(wt, matvec(rotation(h0, q1), matvec(B, sub(w, o3))))
            n3, q2a, q3a, fa, q2b, q3b, fb = _elbow(h0, t1, x4, o0, o1, o2, k, k, o3,
                                                    free[1], free[2], rel)
            for m in range(n3):
                q2, q3, bits = (q2a, q3a, fa) if m == 0 else (q2b, q3b, fb)
                q[at, 0], q[at, 1], q[at, 2] = q1, q2, q3
                q[at, 3], q[at, 4], q[at, 5] = wrap(theta - q2 - q3), q5, q6
                flags[at] = (int(e1 and e5 and e6 and (bits & 1) == 1)
                             + 2 * int(d1 or d5 or d6 or (bits & 2) == 2))
                at += 1
    return at
