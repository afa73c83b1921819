"""IK-Geo's 2D search (the general 6R chain), compiled: a transcription of
:func:`acdm.ik.closed.search.search_2d` and its error function
:func:`acdm.ik.closed.search_families.general_error` (the same grid, minima, Newton
steps and branches, in the same order) on the compiled subproblem 5
(:mod:`acdm.ik.kernels.quartic_kernel`); one entry point, :func:`search_2d`.

The packed ``(6, 6, 3)`` array ``D`` (:func:`acdm.ik.closed.search_compiled.pack_2d`):
``D[0]`` the axes ``h1 … h6``, ``D[1]`` the vectors ``p1 … p5``, ``D[2]`` the rows
``p16``, ``R h6``, ``a``, ``b`` (two directions ⊥ ``h6``) and ``−p3``. Written by hand
as the reference is; the reference's constants are frozen into the compiled code
(after editing :mod:`acdm.ik.closed.search`, delete this folder's
``__pycache__/*.nb[ic]``).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numba import types
from numpy.typing import NDArray

from acdm.ik.closed.search import LINK_TOL
from acdm.ik.kernels.linked import jit_entry, jit_linked
from acdm.ik.kernels.quartic_kernel import SP5
from acdm.ik.kernels.search_1d_kernel import nearest
from acdm.ik.kernels.subproblem_kernel import dot, matmul, matvec, rotation, sub, transpose
from acdm.kinematics.kernels.jit import F2, F3, jit_callee, jit_inline

__all__ = ["BEST", "ROOT", "ROWS", "WIDTH", "general_error", "search_2d", "vec"]

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]
V = Any

_types: Any = types  # untyped

#: Angles in a partial solution (``q3, q4, q5``).
WIDTH = 3
#: Rows of the output: ``[tag, x1, x2, |error|, partial …]`` (more: the call fails).
ROWS = 256
#: The tags of the output's rows: a converged root, the least-error grid point.
ROOT, BEST = 0.0, 1.0


@jit_inline
def vec(a: Array) -> V:
    """A ``(3,)`` row as a 3-tuple."""
    return (a[0], a[1], a[2])


@jit_linked(types.int64(types.float64, types.float64, F3, F2, F2))
def general_error(q1: float, q2: float, D: Array, e: Array, part: Array) -> int:
    """:func:`acdm.ik.closed.search_families.general_error` on the packed ``D``
    (compiled once and called by symbol, :mod:`acdm.ik.kernels.linked`)."""
    h0, h1 = vec(D[0, 0]), vec(D[0, 1])
    h2, h3, h4, h5 = vec(D[0, 2]), vec(D[0, 3]), vec(D[0, 4]), vec(D[0, 5])
    V0, V1 = vec(D[1, 0]), vec(D[1, 1])
    p16, Rh6, a, b = vec(D[2, 0]), vec(D[2, 1]), vec(D[2, 2]), vec(D[2, 3])
    t = sub(matvec(rotation(h0, -q1), p16), V0)
    yv = sub(matvec(rotation(h1, -q2), t), V1)
    y = np.empty(3)
    y[0], y[1], y[2] = yv[0], yv[1], yv[2]
    ls = False
    zero = 0.0
    angles, n, _, _ = SP5(D[2, 4], y, D[1, 3], D[1, 4], D[0, 2], D[0, 3], D[0, 4], ls, zero,
                          zero)
    R12 = matmul(rotation(h0, q1), rotation(h1, q2))
    count = 0
    for m in range(n):
        q3, q4, q5 = -angles[m, 0], angles[m, 1], angles[m, 2]
        Q = matmul(matmul(matmul(R12, rotation(h2, q3)), rotation(h3, q4)), rotation(h4, q5))
        u = matvec(transpose(Q), Rh6)
        if dot(u, h5) <= 0.0:  # the wrong side: R05 h6 = −R h6
            continue
        e[count, 0], e[count, 1] = dot(a, u), dot(b, u)
        part[count, 0], part[count, 1], part[count, 2] = q3, q4, q5
        count += 1
    return count


@jit_callee
def _at(D: Array, x1: float, x2: float, ref: Array, e: Array, p: Array
        ) -> tuple[float, float, Array, bool]:
    n = general_error(x1, x2, D, e, p)
    c, dist = nearest(p, n, ref)
    if c < 0 or dist > LINK_TOL:
        return e[0, 0], e[0, 1], ref, False
    return e[c, 0], e[c, 1], p[c].copy(), True


@jit_callee
def _wrap(x: float) -> float:
    return math.atan2(math.sin(x), math.cos(x))


@jit_linked(_types.Tuple((_types.float64, _types.float64, _types.float64[::1], _types.float64))(
    F3, _types.float64, _types.float64, _types.float64[::1], _types.float64))
def _newton(D: Array, x1: float, x2: float, ref: Array, tol: float
            ) -> tuple[float, float, Array, float]:
    """:func:`acdm.ik.closed.search._newton_2d`: ``(x1, x2, partial, |error|)``, the
    error ``inf`` when it fails."""
    e = np.zeros((4, 2))
    p = np.zeros((4, WIDTH))
    h = 1e-7
    f0, f1, part, ok = _at(D, x1, x2, ref, e, p)
    if not ok:
        return x1, x2, part, math.inf
    for _ in range(30):
        if math.hypot(f0, f1) <= tol:
            return _wrap(x1), _wrap(x2), part, math.hypot(f0, f1)
        a0, a1, _, ok1 = _at(D, x1 + h, x2, part, e, p)
        b0, b1, _, ok2 = _at(D, x1, x2 + h, part, e, p)
        if not (ok1 and ok2):
            return x1, x2, part, math.inf
        j11, j21 = (a0 - f0) / h, (a1 - f1) / h
        j12, j22 = (b0 - f0) / h, (b1 - f1) / h
        det = j11 * j22 - j12 * j21
        if det == 0.0 or not math.isfinite(det):
            return x1, x2, part, math.inf
        s1 = -(j22 * f0 - j12 * f1) / det
        s2 = -(-j21 * f0 + j11 * f1) / det
        size = math.hypot(s1, s2)
        if size > 0.2:
            s1, s2 = 0.2 * s1 / size, 0.2 * s2 / size
        f0, f1, part, ok = _at(D, x1 + s1, x2 + s2, part, e, p)
        if not ok:
            return x1, x2, part, math.inf
        x1, x2 = x1 + s1, x2 + s2
    if math.hypot(f0, f1) <= tol:
        return _wrap(x1), _wrap(x2), part, math.hypot(f0, f1)
    return x1, x2, part, math.inf


@jit_callee
def _put(out: Array, at: int, tag: float, x1: float, x2: float, part: Array, err: float
         ) -> int:
    if at < out.shape[0]:
        out[at, 0], out[at, 1], out[at, 2], out[at, 3] = tag, x1, x2, err
        for m in range(WIDTH):
            out[at, 4 + m] = part[m]
    return at + 1


@jit_entry(types.int64(F3, types.int64, types.float64, F2))
def search_2d(D: Array, samples: int, tol: float, out: Array) -> int:
    """Newton from every local minimum of the linked branches' error norms, as
    :func:`acdm.ik.closed.search.search_2d`: rows ``[tag, x1, x2, |error|, partial …]``
    into ``out`` ``(ROWS, 4 + WIDTH)``, the roots (:data:`ROOT`) in the reference's
    order, then the grid point of least error (:data:`BEST`, ``inf`` when no grid point
    had a branch). Returns the number of rows, ``-1`` when they do not fit."""
    xs = -math.pi + (2.0 * math.pi / samples) * np.arange(samples)
    E = np.zeros((samples, samples, 4, 2))
    P = np.zeros((samples, samples, 4, WIDTH))
    counts = np.zeros((samples, samples), dtype=np.int64)
    S = np.zeros((samples, samples, 4))
    for i in range(samples):
        for j in range(samples):
            counts[i, j] = general_error(xs[i], xs[j], D, E[i, j], P[i, j])
            for b in range(counts[i, j]):
                S[i, j, b] = math.hypot(E[i, j, b, 0], E[i, j, b, 1])
    best1, best2, best_f, best_p = 0.0, 0.0, math.inf, np.zeros(WIDTH)
    at = 0
    for i in range(samples):
        for j in range(samples):
            for b in range(counts[i, j]):
                s = S[i, j, b]
                if s < best_f:
                    best1, best2, best_f, best_p = xs[i], xs[j], s, P[i, j, b].copy()
                minimum = True
                for di in range(-1, 2):
                    for dj in range(-1, 2):
                        if (di != 0 or dj != 0) and minimum:
                            ii, jj = (i + di) % samples, (j + dj) % samples
                            c, dist = nearest(P[ii, jj], counts[ii, jj], P[i, j, b])
                            if c >= 0 and dist <= LINK_TOL and S[ii, jj, c] < s:
                                minimum = False
                if minimum:
                    r1, r2, pr, err = _newton(D, xs[i], xs[j], P[i, j, b], tol)
                    if math.isfinite(err):
                        at = _put(out, at, ROOT, r1, r2, pr, err)
    at = _put(out, at, BEST, best1, best2, best_p, best_f)
    return -1 if at > out.shape[0] else at
