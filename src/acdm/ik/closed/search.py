"""Sampled searches over one or two free joint angles, IK-Geo's way for the families
without a closed form (Elias & Wen, *IK-Geo*, 2022/2024).

A family's *error function* takes the free angle(s), solves the remaining joints by
subproblems (up to 4 *branches*, each with its partial solution, a row of angles), and
returns for each branch a number that is 0 exactly at a solution of the whole IK
(signed, for the 1D search; a 2-vector, for the 2D search). Written by hand: IK-Geo's
searches are not a library; the loops are over preallocated float arrays so that numba
can compile them with the error functions.

*1D* (:func:`search_1d`): ``samples`` angles evenly over ``[−π, π)``; a branch at one
sample is linked to the branch of the next sample whose partial solution is nearest
(within :data:`LINK_TOL` rad, summed over its angles); a sign change along a link is a
root, refined by the Illinois method (regula falsi) with the branch followed the same
way, until the bracket is below 1e-14 rad. Where two branches end (or start) between
two samples (a fold of the subproblem's solutions), the fold is found by bisection on
the branch count and each of the two branches whose error differs in sign between the
sample and the fold has a root there, refined on that branch (errors of opposite sign
at the sample: one root; of the same sign: none or two). Before that, every step whose
ends do not link closely (the branch count changes, or a branch has no partner within
:data:`FAST_TOL`: a fold, or partial solutions that move fast, where the links can
join the wrong branches and the error can dip through 0 and back within one step)
is split into :data:`REFINE_SPLIT` steps, twice (:data:`REFINE_LEVELS`), so that the
links, signs and folds are read on 1/256° steps there (FANUC's CRX-10iA: its
branches exist only in windows of ``q1`` a few degrees wide, each with up to 4 roots;
1 of 8 found without this; the offset-wrist 5R's pointing: 4 of its 8 roots within
0.2° where the partials swing by 2.6 rad, none found without it). Every local minimum
of a branch's ``|error|`` at a sample (its linked neighbours higher, of the same
sign) is then searched by golden sections (:func:`_dip`) until the error changes
sign (two roots, one either side, refined as above) or the bracket is below
:data:`DIP_TOL`; a minimum that stays below :data:`TOUCH_TOL` is a *touch* (a nearly
tangent root) for the caller to polish. What can still be missed: a root where the
error only touches 0 more closely than the polish reaches, and two roots within one
step of a branch whose error has more than one local minimum there.

*2D* (:func:`search_2d`): a ``samples × samples`` grid; every local minimum of a
branch's error norm (against the linked branches of its 8 neighbours) starts Newton's
method on the 2-vector error (finite-difference Jacobian, the branch followed); the
converged ones are roots. Two roots within one grid cell can merge into one minimum.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from numpy.typing import NDArray

__all__ = ["DIP_TOL", "FAST_TOL", "FOLD_TOL", "GOLD", "LINK_TOL", "REFINE_LEVELS", "REFINE_SPLIT",
           "TOUCH_TOL", "Root", "search_1d", "search_2d"]

Array = NDArray[np.float64]

LINK_TOL = 1.0
"""Branches of neighbouring samples are one branch when their partial solutions differ
by at most this (rad, summed over the angles)."""

FAST_TOL = 0.5
"""A step where a branch's partial solution moves farther than this (rad, summed over
its angles) is refined (:func:`_refined`): the partials swing fast where the error can
dip through 0 and back within one step (the offset-wrist 5R's pointing: by 2.6 rad
within 0.3° of ``q1``), and the links of neighbouring samples can then join different
branches."""

REFINE_LEVELS = 2
"""Times the 1D search subdivides the steps whose ends do not link (:func:`_refined`)."""

REFINE_SPLIT = 16
"""Each such step is split into this many (1° → 1/16° → 1/256° near folds)."""

DIP_TOL = 1e-9
"""The golden-section search of a branch's local minimum (:func:`_dip`) stops at a
bracket this wide (rad)."""

FOLD_TOL = 1e-12
"""The bisection for a fold (:func:`_fold_roots`) stops at a bracket this wide (rad):
about 26 halvings of a 1/256° step rather than 50 to the last bit."""

GOLD = 0.3819660112501051
"""``2 − φ``: the golden section of a bracket."""

TOUCH_TOL = 1e-2
"""A local minimum of a branch's ``|error|`` below this (without a sign change) is a
candidate nearly tangent root."""

#: One root: the free angle(s), the branch's partial solution, the error there.
Root = tuple[Array, Array, float]
Args = tuple[Array, ...]
#: ``err(x, args, e, p) -> n`` (1D) and ``err(x1, x2, args, e, p) -> n`` (2D): a plain
#: function of its arguments (no closure), so that numba can compile it with the search.
ErrorFunction = Callable[[float, Args, Array, Array], int]
_FAILED: Root = (np.zeros(0), np.zeros(0), math.inf)
"""A refinement that lost its branch (an error of ``inf``: no Optional, for numba)."""
ErrorFunction2 = Callable[[float, float, Args, Array, Array], int]


def _wrap(x: float) -> float:
    return math.atan2(math.sin(x), math.cos(x))


def _distance(a: Array, b: Array) -> float:
    total = 0.0
    for i in range(a.shape[0]):
        total += abs(_wrap(a[i] - b[i]))
    return total


def _nearest(partials: Array, n: int, ref: Array) -> tuple[int, float]:
    best, dist = -1, math.inf
    for c in range(n):
        g = _distance(partials[c], ref)
        if g < dist:
            best, dist = c, g
    return best, dist


def _follow(err: ErrorFunction, args: Args, x: float, ref: Array, e: Array, p: Array
            ) -> tuple[float, Array, bool]:
    """The error at ``x`` of the branch nearest ``ref``; False when there is none."""
    n = err(x, args, e, p)
    c, dist = _nearest(p, n, ref)
    if c < 0 or dist > LINK_TOL:
        return 0.0, ref, False
    return float(e[c]), p[c].copy(), True


def _refine(err: ErrorFunction, args: Args, a: float, b: float, fa: float, fb: float, pa: Array,
            pb: Array) -> Root:
    """Illinois regula falsi on ``[a, b]`` (``fa · fb < 0``), the branch followed
    (:data:`_FAILED` when the branch is lost)."""
    e = np.zeros(4)
    p = np.zeros((4, pa.shape[0]))
    side = 0
    x, px = a, pa
    for _ in range(100):
        x = (a * fb - b * fa) / (fb - fa)
        if not (min(a, b) < x < max(a, b)):
            x = 0.5 * (a + b)
        t = (x - a) / (b - a)
        ref = pa.copy()
        for m in range(ref.shape[0]):
            ref[m] += t * _wrap(pb[m] - pa[m])
        fx, px, ok = _follow(err, args, x, ref, e, p)
        if not ok:
            return _FAILED
        if fx == 0.0 or abs(b - a) < 1e-14:
            break
        if fx * fb < 0:
            a, fa, pa = b, fb, pb
            b, fb, pb = x, fx, px
            side = 0
        else:
            b, fb, pb = x, fx, px
            fa = fa * 0.5 if side == 1 else fa  # Illinois: halve the retained end
            side = 1
    return np.array([_wrap(x)]), px, abs(float(fx))


def _fold_roots(err: ErrorFunction, args: Args, inside: float, outside: float, pa: Array,
                pb: Array, fa: float, fb: float, count: int) -> list[Root]:
    """The roots between ``inside`` and a fold where two branches (errors ``fa``, ``fb``
    at ``inside``) meet, before ``outside``: the fold by bisection on the branch count,
    then on each branch whose error at ``inside`` differs in sign from its error at
    the fold, its root (Illinois). Opposite signs at ``inside`` give one root; equal
    signs none or two (both branches cross 0 between the fold and ``inside``: e.g. the
    FANUC CRX, whose branches live in windows of ``q1`` a few samples wide), which the
    signs at the samples alone do not show."""
    e = np.zeros(4)
    p = np.zeros((4, pa.shape[0]))
    a, b = inside, outside
    for _ in range(60):
        m = 0.5 * (a + b)
        if m in (a, b) or abs(b - a) <= FOLD_TOL:
            break
        if err(m, args, e, p) >= count:
            a = m
        else:
            b = m
    out: list[Root] = []
    for f_in, p_in in ((fa, pa), (fb, pb)):
        ff, pf, ok = _follow(err, args, a, p_in, e, p)
        if not ok:
            continue
        if ff == 0.0:
            out.append((np.array([_wrap(a)]), pf, 0.0))
        elif f_in * ff < 0:
            root = _refine(err, args, inside, a, f_in, ff, p_in, pf)
            if math.isfinite(root[2]):
                out.append(root)
    return out


def _dip(err: ErrorFunction, args: Args, a: float, x: float, b: float, fa: float,
         fx: float, fb: float, pa: Array, px: Array, pb: Array) -> tuple[list[Root], Root]:
    """A branch's local minimum of ``|error|`` at the sample ``x`` between the samples
    ``a < x < b`` (errors ``fa``, ``fx``, ``fb`` of one sign, ``|fx|`` the least),
    searched by golden sections on the branch (followed from the least point so far)
    until the error changes sign or the bracket is below :data:`DIP_TOL`: a narrow dip
    between samples can hold two roots that the samples' signs do not show (the
    offset-wrist 5R's pointing: two pairs of roots within 0.2° of ``q1``). Returns the
    two roots on either side of a point of the other sign (Illinois, :func:`_refine`),
    or none and the least point found (its error ``inf`` when the branch was lost)."""
    e = np.zeros(4)
    p = np.zeros((4, px.shape[0]))
    sign = 1.0 if fx > 0 else -1.0
    ga, gx, gb = sign * fa, sign * fx, sign * fb  # all > 0, gx the least
    while b - a > DIP_TOL:
        # the golden section of the larger side (2 − φ of it, from x)
        u = x - GOLD * (x - a) if x - a > b - x else x + GOLD * (b - x)
        fu, pu, ok = _follow(err, args, u, px, e, p)
        if not ok:
            return [], _FAILED
        gu = sign * fu
        if gu <= 0.0:  # a point of the other sign: a root on either side of it
            if fu == 0.0:
                return [(np.array([_wrap(u)]), pu, 0.0)], _FAILED
            out: list[Root] = []
            for lo, hi, flo, fhi, plo, phi in ((a, u, sign * ga, fu, pa, pu),
                                                (u, b, fu, sign * gb, pu, pb)):
                root = _refine(err, args, lo, hi, flo, fhi, plo, phi)
                if math.isfinite(root[2]):
                    out.append(root)
            return out, _FAILED
        if gu < gx:  # u the least: the bracket closes on u
            if u < x:
                b, gb, pb = x, gx, px
            else:
                a, ga, pa = x, gx, px
            x, gx, px = u, gu, pu
        elif u < x:
            a, ga, pa = u, gu, pu
        else:
            b, gb, pb = u, gu, pu
    return [], (np.array([_wrap(x)]), px, gx)


def _unlinked(P: Array, counts: NDArray[np.int64], i: int, j: int) -> bool:
    """Whether samples ``i`` and ``j`` differ in their branch count or a branch of
    either has no partner within :data:`LINK_TOL` in the other."""
    if counts[i] != counts[j]:
        return True
    for a, b in ((i, j), (j, i)):
        for c in range(counts[a]):
            m, dist = _nearest(P[b], int(counts[b]), P[a, c])
            if m < 0 or dist > FAST_TOL:
                return True
    return False


def _refined(err: ErrorFunction, args: Args, xs: Array, E: Array, P: Array,
             counts: NDArray[np.int64]) -> tuple[Array, Array, Array, NDArray[np.int64]]:
    """The samples with :data:`REFINE_SPLIT` − 1 more inside every step whose ends are
    :func:`_unlinked` (a fold, or partial solutions that move faster than the links
    follow), evaluated; the others kept."""
    n = xs.shape[0]
    flagged = [_unlinked(P, counts, i, (i + 1) % n) for i in range(n)]
    extra = REFINE_SPLIT - 1
    size = n + extra * sum(flagged)
    if size == n:
        return xs, E, P, counts
    xs2 = np.zeros(size)
    E2 = np.zeros((size, 4))
    P2 = np.zeros((size, 4, P.shape[2]))
    c2 = np.zeros(size, dtype=np.int64)
    k = 0
    for i in range(n):
        xs2[k], E2[k], P2[k], c2[k] = xs[i], E[i], P[i], counts[i]
        k += 1
        if flagged[i]:
            step = ((float(xs[(i + 1) % n]) - float(xs[i])) % (2.0 * math.pi)) / REFINE_SPLIT
            for s in range(1, REFINE_SPLIT):
                xs2[k] = _wrap(float(xs[i]) + s * step)
                c2[k] = err(float(xs2[k]), args, E2[k], P2[k])
                k += 1
    return xs2, E2, P2, c2


def search_1d(err: ErrorFunction, args: Args, width: int, samples: int
              ) -> tuple[list[Root], Root, list[Root]]:
    """Every sign change of the error along the linked branches, refined.

    Args:
        err: ``err(x, args, e, p) -> n``: writes the branches' errors at the angle ``x`` into
            ``e[:n]`` (``(4,)``) and their partial solutions into ``p[:n]``
            (``(4, width)``).
        args: The error function's data.
        width: Angles in a partial solution.
        samples: Samples over ``[−π, π)``.

    Returns:
        The refined roots, with those on folds (two branches that end, or start,
        between two samples with errors of opposite sign: the error passes 0 on the
        way from one to the other, which the sign test along one branch cannot see);
        the sample of smallest ``|error|`` (the least-squares answer when there is
        no root; its error is ``inf`` when no sample had a branch); and the *touches*: samples
        where a branch's ``|error|`` is a local minimum below :data:`TOUCH_TOL`
        without a sign change (a nearly tangent root, e.g. at a singular target), for
        the caller to polish.
    """
    xs = -math.pi + (2.0 * math.pi / samples) * np.arange(samples)
    E = np.zeros((samples, 4))
    P = np.zeros((samples, 4, width))
    counts = np.zeros(samples, dtype=np.int64)
    for i in range(samples):
        counts[i] = err(float(xs[i]), args, E[i], P[i])
    for _ in range(REFINE_LEVELS):
        xs, E, P, counts = _refined(err, args, xs, E, P, counts)
    samples = xs.shape[0]
    best = (np.zeros(1), np.zeros(width), math.inf)
    for i in range(samples):
        for b in range(counts[i]):
            if abs(E[i, b]) < best[2]:
                best = (np.array([xs[i]]), P[i, b].copy(), abs(float(E[i, b])))
    roots: list[Root] = []
    for i in range(samples):
        j = (i + 1) % samples
        xj = float(xs[j]) + (2 * math.pi if j == 0 else 0.0)
        ends = []
        for b in range(counts[i]):
            c, dist = _nearest(P[j], int(counts[j]), P[i, b])
            if c < 0 or dist > LINK_TOL:
                ends.append(b)
                continue
            fa, fb = float(E[i, b]), float(E[j, c])
            if fa == 0.0:
                roots.append((np.array([xs[i]]), P[i, b].copy(), 0.0))
            elif fa * fb < 0:
                root = _refine(err, args, float(xs[i]), xj, fa, fb, P[i, b], P[j, c])
                if math.isfinite(root[2]):
                    roots.append(root)
        starts = []
        for c in range(counts[j]):
            back, dist = _nearest(P[i], int(counts[i]), P[j, c])
            if back < 0 or dist > LINK_TOL:
                starts.append(c)
        for k, group, inside, outside in ((i, ends, float(xs[i]), xj),
                                          (j, starts, xj, float(xs[i]))):
            used = [False] * len(group)
            for u in range(len(group)):  # pair each ending branch with its nearest
                if used[u]:
                    continue
                partner, near = -1, math.inf
                for v in range(len(group)):
                    g = _distance(P[k, group[u]], P[k, group[v]])
                    if v != u and not used[v] and g < near:
                        partner, near = v, g
                if partner < 0:
                    continue
                used[u] = used[partner] = True
                a, b = group[u], group[partner]
                roots.extend(_fold_roots(err, args, inside, outside, P[k, a], P[k, b],
                                         float(E[k, a]), float(E[k, b]), int(counts[k])))
    touches: list[Root] = []
    for i in range(samples):
        for b in range(counts[i]):
            f = abs(float(E[i, b]))
            low, ends = True, [-1, -1]
            for side, j in enumerate(((i - 1) % samples, (i + 1) % samples)):
                c, dist = _nearest(P[j], int(counts[j]), P[i, b])
                if c >= 0 and dist <= LINK_TOL:
                    ends[side] = c
                    if abs(E[j, c]) < f or E[j, c] * E[i, b] < 0:
                        low = False
            if not low or f == 0.0:
                continue
            if ends[0] < 0 or ends[1] < 0:  # no bracket to search: the sample itself
                if f <= TOUCH_TOL:
                    touches.append((np.array([xs[i]]), P[i, b].copy(), f))
                continue
            before, after = (i - 1) % samples, (i + 1) % samples
            xa = float(xs[i]) - (float(xs[i]) - float(xs[before])) % (2.0 * math.pi)
            xb = float(xs[i]) + (float(xs[after]) - float(xs[i])) % (2.0 * math.pi)
            found, dip = _dip(err, args, xa, float(xs[i]), xb, float(E[before, ends[0]]),
                              float(E[i, b]), float(E[after, ends[1]]), P[before, ends[0]],
                              P[i, b], P[after, ends[1]])
            roots.extend(found)
            if not found and math.isfinite(dip[2]) and dip[2] <= TOUCH_TOL:
                touches.append(dip)
    return roots, best, touches


def _at(err: ErrorFunction2, args: Args, x1: float, x2: float, ref: Array, e: Array,
        p: Array) -> tuple[Array, Array, bool]:
    """The 2D error at ``(x1, x2)`` of the branch nearest ``ref``; False when none."""
    n = err(x1, x2, args, e, p)
    c, dist = _nearest(p, n, ref)
    if c < 0 or dist > LINK_TOL:
        return e[0].copy(), ref, False
    return e[c].copy(), p[c].copy(), True


def _newton_2d(err: ErrorFunction2, args: Args, x: Array, ref: Array, width: int,
               tol: float) -> Root:
    e = np.zeros((4, 2))
    p = np.zeros((4, width))
    h = 1e-7
    f, part, ok = _at(err, args, float(x[0]), float(x[1]), ref, e, p)
    if not ok:
        return _FAILED
    for _ in range(30):
        if math.hypot(f[0], f[1]) <= tol:
            return np.array([_wrap(x[0]), _wrap(x[1])]), part, math.hypot(f[0], f[1])
        f1, _, ok1 = _at(err, args, float(x[0]) + h, float(x[1]), part, e, p)
        f2, _, ok2 = _at(err, args, float(x[0]), float(x[1]) + h, part, e, p)
        if not (ok1 and ok2):
            return _FAILED
        j11, j21 = (f1[0] - f[0]) / h, (f1[1] - f[1]) / h
        j12, j22 = (f2[0] - f[0]) / h, (f2[1] - f[1]) / h
        det = j11 * j22 - j12 * j21
        if det == 0.0 or not math.isfinite(det):
            return _FAILED
        s1 = -(j22 * f[0] - j12 * f[1]) / det
        s2 = -(-j21 * f[0] + j11 * f[1]) / det
        size = math.hypot(s1, s2)
        if size > 0.2:  # stay near the grid's minimum
            s1, s2 = 0.2 * s1 / size, 0.2 * s2 / size
        f, part, ok = _at(err, args, float(x[0]) + s1, float(x[1]) + s2, part, e, p)
        if not ok:
            return _FAILED
        x = np.array([x[0] + s1, x[1] + s2])
    if math.hypot(f[0], f[1]) <= tol:
        return np.array([_wrap(x[0]), _wrap(x[1])]), part, math.hypot(f[0], f[1])
    return _FAILED


def search_2d(err: ErrorFunction2, args: Args, width: int, samples: int, tol: float
              ) -> tuple[list[Root], Root]:
    """Newton from every local minimum of the linked branches' error norms.

    Args:
        err: ``err(x1, x2, args, e, p) -> n``: the branches' 2-vector errors into ``e[:n]``
            (``(4, 2)``) and partial solutions into ``p[:n]`` (``(4, width)``).
        width: Angles in a partial solution.
        samples: Grid points per angle over ``[−π, π)``.
        tol: A root's error norm is at most this.

    Returns:
        The converged roots, and the grid point of smallest error norm (``inf`` when
        no grid point had a branch).
    """
    xs = -math.pi + (2.0 * math.pi / samples) * np.arange(samples)
    E = np.zeros((samples, samples, 4, 2))
    P = np.zeros((samples, samples, 4, width))
    counts = np.zeros((samples, samples), dtype=np.int64)
    for i in range(samples):
        for j in range(samples):
            counts[i, j] = err(float(xs[i]), float(xs[j]), args, E[i, j], P[i, j])
    S = np.hypot(E[..., 0], E[..., 1])
    best = (np.zeros(2), np.zeros(width), math.inf)
    roots: list[Root] = []
    for i in range(samples):
        for j in range(samples):
            for b in range(counts[i, j]):
                s = S[i, j, b]
                if s < best[2]:
                    best = (np.array([xs[i], xs[j]]), P[i, j, b].copy(), float(s))
                minimum = True
                for di in (-1, 0, 1):
                    for dj in (-1, 0, 1):
                        if (di or dj) and minimum:
                            ii, jj = (i + di) % samples, (j + dj) % samples
                            c, dist = _nearest(P[ii, jj], int(counts[ii, jj]), P[i, j, b])
                            if c >= 0 and dist <= LINK_TOL and S[ii, jj, c] < s:
                                minimum = False
                if minimum:
                    root = _newton_2d(err, args, np.array([xs[i], xs[j]]), P[i, j, b], width,
                                      tol)
                    if math.isfinite(root[2]):
                        roots.append(root)
    return roots, best
