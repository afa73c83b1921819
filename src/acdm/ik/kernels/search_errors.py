"""The 1D searches' error functions, compiled: a transcription of
:func:`acdm.ik.closed.search_families.two_parallel_error` and
:func:`~acdm.ik.closed.search_families.two_intersecting_error` (the same equations,
branches in the same order) on the compiled subproblems 5 and 6
(:mod:`acdm.ik.kernels.quartic_kernel`) and 3-vectors carried as tuples
(:mod:`acdm.ik.kernels.subproblem_kernel`).

What a search reads is one ``(6, 6, 3)`` array ``D`` of rows (packed by
:func:`acdm.ik.closed.search_compiled.pack_1d`): ``D[0]`` the chain's axes ``h1 … h6``;
for the 2 ∥ 3 search (:data:`TWO_PARALLEL`) ``D[1]`` the vectors ``p1 … p5``, ``D[2]``
and ``D[3]`` subproblem 6's fixed axes and vectors, ``D[4]`` the rows of ``R``, then
``p16`` and ``(|p2|, length scale, 0)``; for the 5 ∩ 6 search (:data:`TWO_INTERSECTING`)
``D[1]`` the axis points ``o1 … o6`` and ``D[2]`` the meeting point ``w``, subproblem 5's
fixed vectors ``p0, p1, p2`` and ``R h6``. The family is a number, not a function
argument: numba does not cache a kernel that takes a compiled function as an argument.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numba import types as _t
from numpy.typing import NDArray

from acdm.ik.kernels.linked import jit_linked
from acdm.ik.kernels.quartic_kernel import SP5, SP6
from acdm.ik.kernels.subproblem_kernel import (
    add,
    cross,
    dot,
    matmul,
    matvec,
    norm,
    rotation,
    scale,
    sub,
    transpose,
)
from acdm.kinematics.kernels.jit import F1, F2, F3, jit_callee, jit_inline

__all__ = ["TWO_INTERSECTING", "TWO_PARALLEL", "angle", "family_error", "row"]

Array = NDArray[np.float64]
V = Any

#: The 2 ∥ 3 search (over ``q1``).
TWO_PARALLEL = 1
#: The 5 ∩ 6 search (over ``q4``).
TWO_INTERSECTING = 2


@jit_inline
def row(D: Array, block: int, i: int) -> V:
    """``D[block, i]`` as a 3-tuple."""
    return (D[block, i, 0], D[block, i, 1], D[block, i, 2])


@jit_inline
def angle(k: V, a: V, b: V) -> float:
    """Subproblem 1 as :func:`acdm.ik.closed.search_families._angle`: the angle about
    ``k`` that turns ``a`` toward ``b``."""
    a = sub(a, scale(k, dot(k, a)))
    b = sub(b, scale(k, dot(k, b)))
    return math.atan2(dot(k, cross(a, b)), dot(a, b))


@jit_inline
def _rotate(k: V, theta: float, p: V) -> V:
    return matvec(rotation(k, theta), p)


@jit_callee
def _two_parallel(q1: float, D: Array, e: Array, part: Array) -> int:
    h0, k, h3 = row(D, 0, 0), row(D, 0, 1), row(D, 0, 3)
    h4, h5 = row(D, 0, 4), row(D, 0, 5)
    V0, V1, V2 = row(D, 1, 0), row(D, 1, 1), row(D, 1, 2)
    V3, V4 = row(D, 1, 3), row(D, 1, 4)
    R = (row(D, 4, 0), row(D, 4, 1), row(D, 4, 2))
    p16 = row(D, 4, 3)
    c0, c1 = D[4, 4, 0], D[4, 4, 1]
    R1 = rotation(h0, q1)
    R1t = transpose(R1)
    w = matvec(R1t, p16)
    hv = matvec(transpose(R), matvec(R1, k))
    H = np.empty((4, 3))
    for i in range(4):
        v = hv if i % 2 == 0 else k
        H[i, 0], H[i, 1], H[i, 2] = v[0], v[1], v[2]
    ls = False
    zero = 0.0
    pairs, n, _, _ = SP6(H, D[2], D[3], dot(k, sub(sub(sub(w, V0), V1), V2)), zero, ls,
                         zero)
    for m in range(n):
        q6, q4 = -pairs[m, 0], pairs[m, 1]
        a = _rotate(h3, q4, h4)
        b = matvec(R1t, matvec(R, _rotate(h5, -q6, h4)))
        t23 = angle(k, a, b)
        inner = _rotate(k, t23, add(V2, _rotate(h3, q4, V3)))
        v = sub(sub(sub(w, V0), inner), matvec(R1t, matvec(R, _rotate(h5, -q6, V4))))
        e[m] = (norm(v) - c0) / c1
        part[m, 0], part[m, 1], part[m, 2] = q4, q6, t23
    return n  # type: ignore[no-any-return]


@jit_callee
def _two_intersecting(q4: float, D: Array, e: Array, part: Array) -> int:
    h0, h1, h2 = row(D, 0, 0), row(D, 0, 1), row(D, 0, 2)
    h3, h4, h5 = row(D, 0, 3), row(D, 0, 4), row(D, 0, 5)
    o2, o3 = row(D, 1, 2), row(D, 1, 3)
    w, Rh6 = row(D, 2, 0), row(D, 2, 4)
    h56 = dot(h4, h5)
    t = _rotate(h3, q4, sub(w, o3))
    d = sub(o3, o2)
    p3 = np.empty(3)
    p3[0], p3[1], p3[2] = d[0] + t[0], d[1] + t[1], d[2] + t[2]
    ls = False
    zero = 0.0
    angles, n, _, _ = SP5(D[2, 1], D[2, 2], D[2, 3], p3, D[0, 0], D[0, 1], D[0, 2], ls,
                          zero, zero)
    R4 = rotation(h3, q4)
    for m in range(n):
        a0, a1, a2 = -angles[m, 0], angles[m, 1], angles[m, 2]
        Q = matmul(matmul(matmul(rotation(h0, a0), rotation(h1, a1)), rotation(h2, a2)), R4)
        e[m] = dot(h4, matvec(transpose(Q), Rh6)) - h56
        part[m, 0], part[m, 1], part[m, 2] = a0, a1, a2
    return n  # type: ignore[no-any-return]


@jit_linked(_t.int64(_t.int64, _t.float64, F3, F1, F2))
def family_error(kind: int, x: float, D: Array, e: Array, part: Array) -> int:
    """The branches of the search ``kind`` at the free angle ``x``: their errors into
    ``e[:n]``, partial solutions into ``part[:n]``; returns ``n`` (at most 4). Compiled
    once and called by symbol (:mod:`acdm.ik.kernels.linked`): the search's helpers
    call it from nine places, each of which compiled its code again when it was
    linked in (issue 31)."""
    if kind == TWO_PARALLEL:
        return _two_parallel(x, D, e, part)
    return _two_intersecting(x, D, e, part)
