"""IK-Geo's 1D search, compiled: a transcription of :func:`acdm.ik.closed.search.search_1d`
(the same samples, refinements, links, folds, dips and touches, in the same order) on
the compiled error functions of :mod:`acdm.ik.kernels.search_errors`, which it calls by
the family's number (one entry point, :func:`search_1d`, for both families).

Written by hand as the reference is (no library has IK-Geo's searches); where the
reference builds lists, this writes rows into preallocated arrays. The reference's
tolerances (:data:`~acdm.ik.closed.search.FAST_TOL` and the others) are frozen into the
compiled code, and numba's cache does not notice an edit of the reference alone: after
changing one, delete this folder's ``__pycache__/*.nb[ic]``.

The search's larger steps (:func:`_refined`, :func:`_sample_roots`, :func:`_dips` and
the refinements they share) are compiled once each and called by symbol
(:mod:`acdm.ik.kernels.linked`), as is the error function: linked into each caller
instead, the regula falsi was compiled again in six of them (issue 31).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numba import types
from numpy.typing import NDArray

from acdm.ik.closed.search import (
    DIP_TOL,
    FAST_TOL,
    FOLD_TOL,
    GOLD,
    LINK_TOL,
    REFINE_LEVELS,
    REFINE_SPLIT,
    TOUCH_TOL,
)
from acdm.ik.kernels.linked import jit_entry, jit_linked
from acdm.ik.kernels.search_errors import family_error
from acdm.kinematics.kernels.jit import F2, F3, jit_callee, jit_inline

__all__ = ["BEST", "ROOT", "ROWS", "TOUCH", "WIDTH", "nearest", "search_1d"]

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]

#: Angles in a partial solution (both 1D searches: three).
WIDTH = 3
#: Rows of the output: ``[tag, x, |error|, partial …]`` (more: the call fails, ``-1``).
ROWS = 96
#: The tags of the output's rows: a refined root, the least-error sample, a touch.
ROOT, BEST, TOUCH = 0.0, 1.0, 2.0
_types: Any = types  # untyped
_T, _I, _F = _types.Tuple, _types.int64, _types.float64
_A1, _I1 = _types.float64[::1], _types.int64[::1]


@jit_inline
def _wrap(x: float) -> float:
    return math.atan2(math.sin(x), math.cos(x))


@jit_inline
def _distance(a: Array, b: Array) -> float:
    total = 0.0
    for i in range(a.shape[0]):
        total += abs(_wrap(a[i] - b[i]))
    return total


@jit_callee
def nearest(partials: Array, n: int, ref: Array) -> tuple[int, float]:
    """The row of ``partials[:n]`` nearest ``ref`` (summed wrapped differences) and its
    distance; ``(-1, inf)`` for none."""
    best, dist = -1, math.inf
    for c in range(n):
        g = _distance(partials[c], ref)
        if g < dist:
            best, dist = c, g
    return best, dist


@jit_callee
def _follow(kind: int, D: Array, x: float, ref: Array, e: Array, p: Array
            ) -> tuple[float, Array, bool]:
    n = family_error(kind, x, D, e, p)
    c, dist = nearest(p, n, ref)
    if c < 0 or dist > LINK_TOL:
        return 0.0, ref, False
    return e[c], p[c].copy(), True


@jit_linked(_T((_F, _A1, _F))(_I, F3, _F, _F, _F, _F, _A1, _A1))
def _refine(kind: int, D: Array, a: float, b: float, fa: float, fb: float, pa: Array,
            pb: Array) -> tuple[float, Array, float]:
    """Illinois regula falsi (:func:`acdm.ik.closed.search._refine`); ``(x, partial,
    |error|)``, the error ``inf`` when the branch is lost."""
    e = np.zeros(4)
    p = np.zeros((4, WIDTH))
    side = 0
    x, px, fx = a, pa, 0.0
    for _ in range(100):
        x = (a * fb - b * fa) / (fb - fa)
        if not (min(a, b) < x < max(a, b)):
            x = 0.5 * (a + b)
        t = (x - a) / (b - a)
        ref = pa.copy()
        for m in range(ref.shape[0]):
            ref[m] += t * _wrap(pb[m] - pa[m])
        fx, px, ok = _follow(kind, D, x, ref, e, p)
        if not ok:
            return x, px, math.inf
        if fx == 0.0 or abs(b - a) < 1e-14:
            break
        if fx * fb < 0:
            a, fa, pa = b, fb, pb
            b, fb, pb = x, fx, px
            side = 0
        else:
            b, fb, pb = x, fx, px
            fa = fa * 0.5 if side == 1 else fa
            side = 1
    return _wrap(x), px, abs(fx)


@jit_callee
def _put(out: Array, at: int, tag: float, x: float, part: Array, err: float) -> int:
    """One row ``[tag, x, err, part]`` at ``out[at]`` (none past the end); ``at + 1``."""
    if at < out.shape[0]:
        out[at, 0], out[at, 1], out[at, 2] = tag, x, err
        for m in range(WIDTH):
            out[at, 3 + m] = part[m]
    return at + 1


@jit_linked(_I(_I, F3, _F, _F, _A1, _A1, _F, _F, _I, F2, _I))
def _fold_roots(kind: int, D: Array, inside: float, outside: float, pa: Array, pb: Array,
                fa: float, fb: float, count: int, out: Array, at: int) -> int:
    """:func:`acdm.ik.closed.search._fold_roots`, the roots written into ``out``."""
    e = np.zeros(4)
    p = np.zeros((4, WIDTH))
    a, b = inside, outside
    for _ in range(60):
        m = 0.5 * (a + b)
        if m == a or m == b or abs(b - a) <= FOLD_TOL:  # noqa: SIM109 (scalar compares)
            break
        if family_error(kind, m, D, e, p) >= count:
            a = m
        else:
            b = m
    for side in range(2):
        f_in, p_in = (fa, pa) if side == 0 else (fb, pb)
        ff, pf, ok = _follow(kind, D, a, p_in, e, p)
        if not ok:
            continue
        if ff == 0.0:
            at = _put(out, at, ROOT, _wrap(a), pf, 0.0)
        elif f_in * ff < 0:
            x, px, err = _refine(kind, D, inside, a, f_in, ff, p_in, pf)
            if math.isfinite(err):
                at = _put(out, at, ROOT, x, px, err)
    return at


@jit_linked(_T((_I, _F, _A1, _F))(_I, F3, _F, _F, _F, _F, _F, _F, _A1, _A1, _A1, F2, _I))
def _dip(kind: int, D: Array, a: float, x: float, b: float, fa: float, fx: float,
         fb: float, pa: Array, px: Array, pb: Array, out: Array, at: int
         ) -> tuple[int, float, Array, float]:
    """:func:`acdm.ik.closed.search._dip`: the roots written into ``out``; ``(at, x,
    partial, |error|)`` of the least point when there are none (``inf``: lost)."""
    e = np.zeros(4)
    p = np.zeros((4, WIDTH))
    sign = 1.0 if fx > 0 else -1.0
    ga, gx, gb = sign * fa, sign * fx, sign * fb
    while b - a > DIP_TOL:
        u = x - GOLD * (x - a) if x - a > b - x else x + GOLD * (b - x)
        fu, pu, ok = _follow(kind, D, u, px, e, p)
        if not ok:
            return at, x, px, math.inf
        gu = sign * fu
        if gu <= 0.0:
            if fu == 0.0:
                return _put(out, at, ROOT, _wrap(u), pu, 0.0), x, px, math.inf
            for side in range(2):
                if side == 0:
                    lo, hi, flo, fhi, plo, phi = a, u, sign * ga, fu, pa, pu
                else:
                    lo, hi, flo, fhi, plo, phi = u, b, fu, sign * gb, pu, pb
                r, pr, err = _refine(kind, D, lo, hi, flo, fhi, plo, phi)
                if math.isfinite(err):
                    at = _put(out, at, ROOT, r, pr, err)
            return at, x, px, math.inf
        if gu < gx:
            if u < x:
                b, gb, pb = x, gx, px
            else:
                a, ga, pa = x, gx, px
            x, gx, px = u, gu, pu
        elif u < x:
            a, ga, pa = u, gu, pu
        else:
            b, gb, pb = u, gu, pu
    return at, _wrap(x), px, gx


@jit_inline
def _copy_row(e: Array, p: Array, e2: Array, p2: Array) -> None:
    """``e2[:] = e``, ``p2[:] = p`` element by element (an array assigned to a slice
    compiles numba's shape check and its message, string formatting included: about
    5 s of CPU, issue 31)."""
    for b in range(e.shape[0]):
        e2[b] = e[b]
        for m in range(p.shape[1]):
            p2[b, m] = p[b, m]


@jit_inline
def _touch(touches: Array, n: int, x: float, err: float, part: Array) -> int:
    """The row ``[x, err, part]`` at ``touches[n]``; ``n + 1``."""
    touches[n, 0], touches[n, 1] = x, err
    for m in range(WIDTH):
        touches[n, 2 + m] = part[m]
    return n + 1


@jit_callee
def _unlinked(P: Array, counts: IntArray, i: int, j: int) -> bool:
    if counts[i] != counts[j]:
        return True
    for side in range(2):
        a, b = (i, j) if side == 0 else (j, i)
        for c in range(counts[a]):
            m, dist = nearest(P[b], counts[b], P[a, c])
            if m < 0 or dist > FAST_TOL:
                return True
    return False


@jit_linked(_T((_A1, F2, F3, _I1))(_I, F3, _A1, F2, F3, _I1))
def _refined(kind: int, D: Array, xs: Array, E: Array, P: Array, counts: IntArray
             ) -> tuple[Array, Array, Array, IntArray]:
    """:func:`acdm.ik.closed.search._refined`."""
    n = xs.shape[0]
    flagged = np.zeros(n, dtype=np.bool_)
    for i in range(n):
        flagged[i] = _unlinked(P, counts, i, (i + 1) % n)
    extra = REFINE_SPLIT - 1
    size = n + extra * int(flagged.sum())
    if size == n:
        return xs, E, P, counts
    xs2 = np.zeros(size)
    E2 = np.zeros((size, 4))
    P2 = np.zeros((size, 4, WIDTH))
    c2 = np.zeros(size, dtype=np.int64)
    k = 0
    for i in range(n):
        xs2[k], c2[k] = xs[i], counts[i]
        _copy_row(E[i], P[i], E2[k], P2[k])
        k += 1
        if flagged[i]:
            step = ((xs[(i + 1) % n] - xs[i]) % (2.0 * math.pi)) / REFINE_SPLIT
            for s in range(1, REFINE_SPLIT):
                xs2[k] = _wrap(xs[i] + s * step)
                c2[k] = family_error(kind, xs2[k], D, E2[k], P2[k])
                k += 1
    return xs2, E2, P2, c2


@jit_linked(_I(_I, F3, _A1, F2, F3, _I1, F2, _I))
def _sample_roots(kind: int, D: Array, xs: Array, E: Array, P: Array, counts: IntArray,
                  out: Array, at: int) -> int:
    """The sign changes along the links and the roots at folds (the main loop of
    :func:`acdm.ik.closed.search.search_1d`)."""
    samples = xs.shape[0]
    ends = np.zeros(4, dtype=np.int64)
    starts = np.zeros(4, dtype=np.int64)
    for i in range(samples):
        j = (i + 1) % samples
        xj = xs[j] + (2 * math.pi if j == 0 else 0.0)
        n_ends = 0
        for b in range(counts[i]):
            c, dist = nearest(P[j], counts[j], P[i, b])
            if c < 0 or dist > LINK_TOL:
                ends[n_ends] = b
                n_ends += 1
                continue
            fa, fb = E[i, b], E[j, c]
            if fa == 0.0:
                at = _put(out, at, ROOT, xs[i], P[i, b], 0.0)
            elif fa * fb < 0:
                x, px, err = _refine(kind, D, xs[i], xj, fa, fb, P[i, b], P[j, c])
                if math.isfinite(err):
                    at = _put(out, at, ROOT, x, px, err)
        n_starts = 0
        for c in range(counts[j]):
            back, dist = nearest(P[i], counts[i], P[j, c])
            if back < 0 or dist > LINK_TOL:
                starts[n_starts] = c
                n_starts += 1
        for side in range(2):
            k, group, size = (i, ends, n_ends) if side == 0 else (j, starts, n_starts)
            inside, outside = (xs[i], xj) if side == 0 else (xj, xs[i])
            used = np.zeros(4, dtype=np.bool_)
            for u in range(size):
                if used[u]:
                    continue
                partner, near = -1, math.inf
                for v in range(size):
                    g = _distance(P[k, group[u]], P[k, group[v]])
                    if v != u and not used[v] and g < near:
                        partner, near = v, g
                if partner < 0:
                    continue
                used[u] = used[partner] = True
                a, b = group[u], group[partner]
                at = _fold_roots(kind, D, inside, outside, P[k, a], P[k, b], E[k, a],
                                 E[k, b], counts[k], out, at)
    return at


@jit_linked(_I(_I, F3, _A1, F2, F3, _I1, F2, _I))
def _dips(kind: int, D: Array, xs: Array, E: Array, P: Array, counts: IntArray, out: Array,
          at: int) -> int:
    """The local minima: their roots, and the touches (the last loop of
    :func:`acdm.ik.closed.search.search_1d`)."""
    samples = xs.shape[0]
    touches = np.zeros((4 * samples, WIDTH + 2))
    n_touch = 0
    for i in range(samples):
        for b in range(counts[i]):
            f = abs(E[i, b])
            low = True
            end0, end1 = -1, -1
            for side in range(2):
                j = (i - 1) % samples if side == 0 else (i + 1) % samples
                c, dist = nearest(P[j], counts[j], P[i, b])
                if c >= 0 and dist <= LINK_TOL:
                    if side == 0:
                        end0 = c
                    else:
                        end1 = c
                    if abs(E[j, c]) < f or E[j, c] * E[i, b] < 0:
                        low = False
            if not low or f == 0.0:
                continue
            if end0 < 0 or end1 < 0:
                if f <= TOUCH_TOL:
                    n_touch = _touch(touches, n_touch, xs[i], f, P[i, b])
                continue
            before, after = (i - 1) % samples, (i + 1) % samples
            xa = xs[i] - (xs[i] - xs[before]) % (2.0 * math.pi)
            xb = xs[i] + (xs[after] - xs[i]) % (2.0 * math.pi)
            was = at
            at, x, px, g = _dip(kind, D, xa, xs[i], xb, E[before, end0], E[i, b],
                                E[after, end1], P[before, end0], P[i, b], P[after, end1],
                                out, at)
            if at == was and math.isfinite(g) and g <= TOUCH_TOL:
                n_touch = _touch(touches, n_touch, x, g, px)
    for t in range(n_touch):
        at = _put(out, at, TOUCH, touches[t, 0], touches[t, 2:], touches[t, 1])
    return at


@jit_entry(types.int64(types.int64, F3, types.int64, F2))
def search_1d(kind: int, D: Array, samples: int, out: Array) -> int:
    """Every root of the search ``kind`` (:mod:`acdm.ik.kernels.search_errors`) on the
    packed data ``D``, as :func:`acdm.ik.closed.search.search_1d`: rows ``[tag, x,
    |error|, partial …]`` into ``out`` ``(ROWS, 3 + WIDTH)``, the roots (tag
    :data:`ROOT`) in the reference's order, then the least-error sample (:data:`BEST`,
    its error ``inf`` when no sample had a branch), then the touches (:data:`TOUCH`).
    Returns the number of rows, ``-1`` when they do not fit. (The reference's order
    within a tag: the dips' roots come after the best row here.)"""
    xs = -math.pi + (2.0 * math.pi / samples) * np.arange(samples)
    E = np.zeros((samples, 4))
    P = np.zeros((samples, 4, WIDTH))
    counts = np.zeros(samples, dtype=np.int64)
    for i in range(samples):
        counts[i] = family_error(kind, xs[i], D, E[i], P[i])
    for _ in range(REFINE_LEVELS):
        xs, E, P, counts = _refined(kind, D, xs, E, P, counts)
    best_x, best_f, best_p = 0.0, math.inf, np.zeros(WIDTH)
    for i in range(xs.shape[0]):
        for b in range(counts[i]):
            if abs(E[i, b]) < best_f:
                best_x, best_f, best_p = xs[i], abs(E[i, b]), P[i, b].copy()
    at = _sample_roots(kind, D, xs, E, P, counts, out, 0)
    at = _put(out, at, BEST, best_x, best_p, best_f)
    at = _dips(kind, D, xs, E, P, counts, out, at)
    return -1 if at > out.shape[0] else at
