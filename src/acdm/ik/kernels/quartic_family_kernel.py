"""The two quartic closed-form families, compiled: a transcription of
:func:`acdm.ik.closed.quartic_families.spherical_general_ik` and
:func:`~acdm.ik.closed.quartic_families.three_parallel_general_ik` on the compiled
subproblems 5 and 6 (:mod:`acdm.ik.kernels.quartic_kernel`, compiled from the
reference code) and 1–4 (:mod:`acdm.ik.kernels.subproblem_kernel`), writing the angle
sets in the same order, with the same flags, as :mod:`acdm.ik.kernels.family_kernel`'s
solvers.

One step is not here: the reference polishes a candidate that missed the equations
but lies near the target (a double root of the quartic at a singular target) on the
whole chain. :mod:`acdm.ik.kernels.closed_kernel` hands such a target to the numpy
path (status :data:`acdm.ik.kernels.closed_kernel.POLISH`).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from acdm.ik.kernels.family_kernel import (
    AXES,
    FAMILY,
    POINTS,
    arm_wrist,
    rotation_06,
    spherical_frame,
    tool,
    vector,
)
from acdm.ik.kernels.linked import jit_helper, jit_linked
from acdm.ik.kernels.quartic_kernel import SP5, SP6
from acdm.ik.kernels.subproblem_kernel import (
    add,
    dot,
    matmul,
    matvec,
    norm,
    perpendicular,
    rotation,
    scale,
    sp1,
    sp3,
    sub,
    transpose,
    wrap,
)

__all__ = ["ALIGNED", "spherical_general", "three_parallel_general"]

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]
V = Any

#: :data:`acdm.ik.closed.quartic_families.ALIGNED` (tested equal).
ALIGNED = 1e-6


@jit_helper
def _put(row: Array, v: V) -> None:
    """The 3-tuple ``v`` into the row ``row`` ``(3,)`` (a row of a C-order array: one
    signature, whatever row and whichever tuple)."""
    row[0], row[1], row[2] = v[0], v[1], v[2]


@jit_linked(FAMILY)
def spherical_general(data: Array, T: Array, free: Array, rel: float, q: Array,
                      flags: IntArray) -> int:
    """Six R joints with axes 4–6 meeting, nothing else assumed: subproblem 5 for the
    arm, then the wrist."""
    o0, o1, o2 = vector(data, POINTS), vector(data, POINTS + 3), vector(data, POINTS + 6)
    c, ct, R06 = spherical_frame(data, T)
    v = np.empty((7, 3))  # p0 … p3, k1 … k3 of subproblem 5
    _put(v[0], sub(o0, o1))
    _put(v[1], sub(ct, o0))
    _put(v[2], sub(o2, o1))
    _put(v[3], sub(c, o2))
    for i in range(3):
        _put(v[4 + i], vector(data, AXES + 3 * i))
    arms, n, exact, degenerate = SP5(v[0], v[1], v[2], v[3], v[4], v[5], v[6], True,
                                     -free[0], free[1])
    at = 0
    for m in range(n):
        at = arm_wrist(data, T, R06, wrap(-arms[m, 0]), arms[m, 1], arms[m, 2], exact,
                       degenerate, free[3], rel, q, flags, at)
    return at


@jit_linked(FAMILY)
def three_parallel_general(data: Array, T: Array, free: Array, rel: float, q: Array,
                           flags: IntArray) -> int:
    """Six R joints with 2 ∥ 3 ∥ 4, nothing else assumed: subproblem 6 in ``(−q1, q5)``,
    then ``q6``, the sum ``q2 + q3 + q4`` and the planar two-link arm."""
    h0, k, h2 = vector(data, AXES), vector(data, AXES + 3), vector(data, AXES + 6)
    h3, h4, h5 = vector(data, AXES + 9), vector(data, AXES + 12), vector(data, AXES + 15)
    o0, o1, o2 = vector(data, POINTS), vector(data, POINTS + 3), vector(data, POINTS + 6)
    o3, o4, o5 = vector(data, POINTS + 9), vector(data, POINTS + 12), vector(data, POINTS + 15)
    R = rotation_06(data, T)
    p = sub(tool(data, T, o5), o0)
    H, K, P = np.empty((4, 3)), np.empty((4, 3)), np.empty((4, 3))
    for i in range(4):
        _put(H[i], k)
        _put(K[i], h0 if i % 2 == 0 else h4)
    _put(P[0], p)
    _put(P[1], sub(o4, o5))
    _put(P[2], matvec(R, h5))
    _put(P[3], scale(h5, -1.0))
    pairs, n, exact, degenerate = SP6(H, K, P, dot(k, sub(o4, o0)), 0.0, True, -free[0])
    v = perpendicular(k, h0)
    sigma3, sigma4 = dot(h2, k), dot(h3, k)
    at = 0
    for m in range(n):
        q1, q5 = -pairs[m, 0], pairs[m, 1]
        R1, R5 = rotation(h0, q1), rotation(h4, q5)
        a = matvec(transpose(R5), k)
        if norm(sub(a, scale(h5, dot(a, h5)))) <= ALIGNED:  # axis 6 ∥ k: q6 free
            q6, six_ok, six_free = free[5], True, True
        else:
            t6, six_ok, six_free = sp1(a, matvec(transpose(R), matvec(R1, k)), h5, -free[5],
                                       rel)
            q6 = -t6
        R6 = rotation(h5, q6)
        B = matmul(matmul(matmul(transpose(R1), R), transpose(R6)), transpose(R5))
        theta = sp1(v, matvec(B, v), k, 0.0, rel)[0]
        y0 = add(o4, matvec(transpose(R5), sub(o3, o4)))
        x4 = tool(data, T, add(o5, matvec(transpose(R6), sub(y0, o5))))
        y = add(o0, matvec(transpose(R1), sub(x4, o0)))
        f = add(o1, scale(k, dot(k, sub(y, o1))))
        n3, v0, v1, e3, d3 = sp3(sub(o3, o2), sub(f, o2), h2, norm(sub(y, f)), free[2], rel)
        for j in range(n3):
            q3 = v0 if j == 0 else v1
            p3 = add(o2, matvec(rotation(h2, q3), sub(o3, o2)))
            q2, e2, d2 = sp1(sub(p3, o1), sub(y, o1), k, free[1], rel)
            q4 = (theta - q2 - sigma3 * q3) * sigma4
            q[at, 0], q[at, 1], q[at, 2] = wrap(q1), q2, q3
            q[at, 3], q[at, 4], q[at, 5] = wrap(q4), q5, wrap(q6)
            flags[at] = (int(exact and six_ok and e3 and e2)
                         + 2 * int(degenerate or six_free or d3 or d2))
            at += 1
    return at
