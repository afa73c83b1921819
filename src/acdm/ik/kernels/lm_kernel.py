"""The IK solver of :mod:`acdm.ik` (Levenberg–Marquardt or damped least squares, with
random restarts), compiled: one target after the other (threads share a large batch,
see :mod:`acdm.ik.compiled`).

It is a transcription of :meth:`acdm.ik.solver.IKSolver.solve` with
:func:`acdm.ik.lm.dls_step` and the two methods' ``step``: the same cost, steps, damping
schedule, ranges (wrapping and blocking, :mod:`acdm.ik.ranges`), stall and
stationarity tests, restart draws (bit for bit, see :mod:`acdm.ik.kernels.rng_kernel`)
and bookkeeping; the constants come from those modules at each call
(:mod:`acdm.ik.compiled`). Only rounding differs (a small LU solve instead of
LAPACK's).

``cfg`` holds ``tol_pos, tol_rot, margin, stationary, stall_decrease, damping (LM:
λ per unit cost; DLS: λ), λ_min, λ_max, end_share, end_band``; ``icfg`` ``method (0 LM,
1 DLS), max_iterations, restarts, stall_window, has_q0``. ``scale`` are the task-space
row factors, ``jscale`` the joint-space column factors
(:attr:`acdm.ik.solver.IKProblem.joint_scale`); a joint is rotary where the packed
``params`` say so (:mod:`acdm.kinematics.kernels.layout`).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from acdm.ik.kernels.rng_kernel import doubles_into, pcg64_seed, uniform_into
from acdm.kinematics.kernels.jacobian_kernel import fk_jacobian
from acdm.kinematics.kernels.jit import F1, F2, F3, I1, I2, U1, jit

__all__ = ["CFG_SIZE", "solve_batch", "solve_target"]

#: Entries of ``cfg`` (see the module docstring).
CFG_SIZE = 10
TURN = 2 * math.pi

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]
UArray = NDArray[np.uint64]


@jit(None)
def _rotation_vector(M: Array, out: Array) -> None:
    """``out[3:6]`` = rotation vector of the 3×3 ``M``
    (:func:`acdm.ik.error.rotation_vector`)."""
    a0, a1, a2 = M[2, 1] - M[1, 2], M[0, 2] - M[2, 0], M[1, 0] - M[0, 1]
    s2 = math.sqrt(a0 * a0 + a1 * a1 + a2 * a2)
    c2 = M[0, 0] + M[1, 1] + M[2, 2] - 1.0
    theta = math.atan2(s2, c2)
    factor = theta / s2 if s2 > 1e-300 else 0.5
    out[3], out[4], out[5] = a0 * factor, a1 * factor, a2 * factor
    if c2 < -1.0:  # θ > 2π/3: the axis from the symmetric part
        cf = min(max(c2 / 2.0, -1.0), 1.0)
        i = 0
        best = M[0, 0] - cf
        for k in range(1, 3):
            if M[k, k] - cf > best:
                best, i = M[k, k] - cf, k
        col0 = 0.5 * (M[0, i] + M[i, 0]) - (cf if i == 0 else 0.0)
        col1 = 0.5 * (M[1, i] + M[i, 1]) - (cf if i == 1 else 0.0)
        col2 = 0.5 * (M[2, i] + M[i, 2]) - (cf if i == 2 else 0.0)
        norm = math.sqrt(col0 * col0 + col1 * col1 + col2 * col2)
        k0, k1, k2 = col0 / norm, col1 / norm, col2 / norm
        sign = -1.0 if k0 * a0 + k1 * a1 + k2 * a2 < 0 else 1.0
        out[3], out[4], out[5] = k0 * sign * theta, k1 * sign * theta, k2 * sign * theta


@jit(None)
def _evaluate(params: Array, target: Array, scale: Array, q: Array, T: Array, J: Array,
              e: Array, M: Array) -> float:
    """Pose, Jacobian, error ``e`` and cost ``½|e·scale|²`` at ``q``."""
    fk_jacobian(params, q, T, J)
    for r in range(3):
        e[r] = target[r, 3] - T[r, 3]
        for c in range(3):
            M[r, c] = (target[r, 0] * T[c, 0] + target[r, 1] * T[c, 1]
                       + target[r, 2] * T[c, 2])
    _rotation_vector(M, e)
    E = 0.0
    for k in range(6):
        E += (e[k] * scale[k]) ** 2
    return 0.5 * E


@jit(None)
def _converged(e: Array, weights: Array, cfg: Array) -> bool:
    ep = 0.0
    er = 0.0
    for k in range(3):
        if weights[k] > 0:
            ep += e[k] * e[k]
        if weights[k + 3] > 0:
            er += e[k + 3] * e[k + 3]
    return bool(math.sqrt(ep) <= cfg[2] * cfg[0] and math.sqrt(er) <= cfg[2] * cfg[1])


@jit(None)
def _stationary(g: Array, w: Array, cfg: Array) -> bool:
    """``|J̃ᵀẽ| ≤ STATIONARY·|ẽ|`` (``g = J̃ᵀẽ`` and ``w = ẽ`` from :func:`_normal`)."""
    g2 = 0.0
    for j in range(g.shape[0]):
        g2 += g[j] * g[j]
    w2 = 0.0
    for k in range(6):
        w2 += w[k] * w[k]
    return bool(math.sqrt(g2) <= cfg[3] * math.sqrt(w2))


@jit(None)
def _lu_solve(A: Array, b: Array) -> None:
    """Solve ``A x = b`` in place (``b`` becomes ``x``) by LU with partial pivoting."""
    m = A.shape[0]
    for c in range(m):
        p = c
        for r in range(c + 1, m):
            if abs(A[r, c]) > abs(A[p, c]):
                p = r
        if p != c:
            for k in range(m):
                A[c, k], A[p, k] = A[p, k], A[c, k]
            b[c], b[p] = b[p], b[c]
        inv = 1.0 / A[c, c]  # as LAPACK's dgetf2: scale by the reciprocal pivot
        for r in range(c + 1, m):
            f = A[r, c] * inv
            for k in range(c + 1, m):
                A[r, k] -= f * A[c, k]
            b[r] -= f * b[c]
    for c in range(m - 1, -1, -1):
        s = b[c]
        for k in range(c + 1, m):
            s -= A[c, k] * b[k]
        b[c] = s / A[c, c]


@jit(None)
def _lu_solve6(A: Array, b: Array) -> None:
    """:func:`_lu_solve` for 6×6 (fixed bounds: the compiler unrolls the loops). A smaller
    system padded with zero rows and columns, λ on the diagonal and 0 on the right gives
    the same pivots and the same solution, with zeros in the padding."""
    for c in range(6):
        p = c
        for r in range(c + 1, 6):
            if abs(A[r, c]) > abs(A[p, c]):
                p = r
        if p != c:
            for k in range(6):
                A[c, k], A[p, k] = A[p, k], A[c, k]
            b[c], b[p] = b[p], b[c]
        inv = 1.0 / A[c, c]
        for r in range(c + 1, 6):
            f = A[r, c] * inv
            for k in range(c + 1, 6):
                A[r, k] -= f * A[c, k]
            b[r] -= f * b[c]
    for c in range(5, -1, -1):
        s = b[c]
        for k in range(c + 1, 6):
            s -= A[c, k] * b[k]
        b[c] = s / A[c, c]


@jit(None)
def _damped(J: Array, e: Array, scale: Array, js: Array, lam: float, free: Array,
            dq: Array, W: Array, w: Array, H: Array) -> None:
    """``dq = S(J̃ᵀJ̃ + λI)⁻¹J̃ᵀẽ`` (task space ``SJ̃ᵀ(J̃J̃ᵀ + λI)⁻¹ẽ`` for n > 6) on the
    scaled Jacobian with the columns of ``free == 0`` removed (``W``, ``w``, ``H``:
    scratch of shapes ``(6, n)``, ``(6,)``, ``(min(n, 6),) * 2``)."""
    n = J.shape[1]
    for k in range(6):
        w[k] = e[k] * scale[k]
        for a in range(n):
            W[k, a] = J[k, a] * scale[k] * js[a] * free[a]
    if n <= 6:
        for a in range(n):
            g = 0.0
            for k in range(6):
                g += W[k, a] * w[k]
            dq[a] = g
            for b in range(a, n):
                h = 0.0
                for k in range(6):
                    h += W[k, a] * W[k, b]
                H[a, b] = h
                H[b, a] = h
            H[a, a] += lam
        _lu_solve(H, dq)
        for a in range(n):
            dq[a] *= js[a]
        return
    for r in range(6):
        for c in range(r, 6):
            h = 0.0
            for k in range(n):
                h += W[r, k] * W[c, k]
            H[r, c] = h
            H[c, r] = h
        H[r, r] += lam
    _lu_solve(H, w)
    for a in range(n):
        g = 0.0
        for k in range(6):
            g += W[k, a] * w[k]
        dq[a] = g * js[a]


@jit(None)
def _normal(J: Array, e: Array, scale: Array, js: Array, W: Array, w: Array, N: Array,
            g: Array) -> None:
    """The current point's normal equations, 6×6 whatever n: ``W = J̃`` (zero columns
    past n for n < 6), ``w = ẽ``, ``g = J̃ᵀẽ`` and ``N = J̃ᵀJ̃`` (``J̃J̃ᵀ`` for n > 6);
    computed again whenever the point moves (a step that is not finite leaves it)."""
    n = J.shape[1]
    for k in range(6):
        w[k] = e[k] * scale[k]
        for a in range(n):
            W[k, a] = J[k, a] * scale[k] * js[a]
    if n <= 6:
        for a in range(6):
            t = 0.0
            for k in range(6):
                t += W[k, a] * w[k]
            g[a] = t
            for b in range(a, 6):
                h = 0.0
                for k in range(6):
                    h += W[k, a] * W[k, b]
                N[a, b] = h
                N[b, a] = h
        return
    for a in range(n):
        t = 0.0
        for k in range(6):
            t += W[k, a] * w[k]
        g[a] = t
    for r in range(6):
        for c in range(r, 6):
            h = 0.0
            for k in range(n):
                h += W[r, k] * W[c, k]
            N[r, c] = h
            N[c, r] = h


@jit(None)
def _turned(x: float, lo: float, hi: float, rev: bool) -> tuple[float, bool]:
    """``x`` moved by the fewest whole turns towards ``[lo, hi]``, and whether that
    brings a value that was outside inside (:func:`acdm.ik.ranges._turned`)."""
    if x < lo:
        moved = x + math.ceil((lo - x) / TURN) * TURN
    elif x > hi:
        moved = x - math.ceil((x - hi) / TURN) * TURN
    else:
        return x, False
    return moved, bool(rev and lo <= moved <= hi)


@jit(None)
def _wrap(x: float, lo: float, hi: float, rev: bool) -> float:
    """:func:`acdm.ik.ranges.wrap` of one value."""
    moved, ok = _turned(x, lo, hi, rev)
    return moved if ok else min(max(x, lo), hi)


@jit(None)
def _dls_step(J: Array, e: Array, scale: Array, js: Array, lam: float, q: Array,
              lower: Array, upper: Array, rev: Array, free: Array, dq: Array, out: Array,
              W: Array, w: Array, N: Array, g: Array, H: Array, Wb: Array, wb: Array,
              Hb: Array) -> None:
    """:func:`acdm.ik.lm.dls_step` for one target: the next ``q`` into ``out``, from the
    normal equations of :func:`_normal` (``H``, ``Wb``, ``wb``, ``Hb``: scratch;
    ``rev[j]`` 1 for a rotary joint)."""
    n = q.shape[0]
    for a in range(6):
        for b in range(6):
            H[a, b] = N[a, b]
        H[a, a] += lam
    for k in range(6):
        wb[k] = g[k] if n <= 6 else w[k]
    _lu_solve6(H, wb)
    if n <= 6:
        for a in range(n):
            dq[a] = wb[a] * js[a]
    else:
        for a in range(n):
            t = 0.0
            for k in range(6):
                t += W[k, a] * wb[k]
            dq[a] = t * js[a]
    blocked = False
    for j in range(n):
        free[j] = 1.0
        if (q[j] <= lower[j] and dq[j] < 0) or (q[j] >= upper[j] and dq[j] > 0):
            if not _turned(q[j] + dq[j], lower[j], upper[j], rev[j] > 0)[1]:
                free[j] = 0.0
                blocked = True
    if blocked:
        _damped(J, e, scale, js, lam, free, dq, Wb, wb, Hb)
    for j in range(n):
        out[j] = _wrap(q[j] + dq[j], lower[j], upper[j], rev[j] > 0)


@jit(None)
def _copy(dst: Array, src: Array) -> None:
    for j in range(src.shape[0]):
        dst[j] = src[j]


@jit(None)
def _draw(st: UArray, lower: Array, upper: Array, cfg: Array, d: Array, out: Array) -> None:
    """The next restart point of the stream ``st`` (:func:`acdm.ik.ranges.draw`; ``d``:
    scratch of ``2n``)."""
    n = out.shape[0]
    doubles_into(st, d)
    for j in range(n):
        u, v = d[j], d[n + j]
        span = upper[j] - lower[j]
        band = cfg[9] * span
        if v < 0.5 * cfg[8]:
            out[j] = lower[j] + band * u
        elif v < cfg[8]:
            out[j] = upper[j] - band * u
        else:
            out[j] = lower[j] + span * u


@jit(None)
def _damping(method: int, f: float, cfg: Array) -> float:
    """λ at cost ``f``: :func:`acdm.ik.lm.error_damping` for LM, the fixed λ for DLS."""
    if method != 0:
        return float(cfg[5])
    lam = cfg[5] * f
    if not math.isfinite(lam):
        return float(cfg[7])
    return float(min(max(lam, cfg[6]), cfg[7]))


@jit(None)
def solve_target(params: Array, lower: Array, upper: Array, scale: Array, jscale: Array,
                 weights: Array, cfg: Array, icfg: IntArray, words: UArray, target: Array,
                 q0: Array, index: int, q_out: Array, stats: IntArray) -> None:
    """Solve one target; ``q_out`` gets the answer (or the best point), ``stats``
    ``[converged, iterations, restarts used]``."""
    n = q0.shape[0]
    method, max_it, restarts, window = icfg[0], icfg[1], icfg[2], icfg[3]
    ent = np.empty(words.shape[0] + 2, dtype=np.uint64)
    ent[:words.shape[0]] = words
    ent[-2] = np.uint64(index)
    st, d = np.empty(4, dtype=np.uint64), np.empty(2 * n)
    rev = np.empty(n)
    for j in range(n):
        rev[j] = 1.0 if params[2 + j] == 0.0 else 0.0
    q, qn, best = np.empty(n), np.empty(n), np.empty(n)
    free, dq = np.empty(n), np.empty(n)
    T, Tn, M = np.empty((4, 4)), np.empty((4, 4)), np.empty((3, 3))
    J, Jn = np.empty((6, n)), np.empty((6, n))
    e, en = np.empty(6), np.empty(6)
    m = min(n, 6)
    W, w, g = np.zeros((6, max(n, 6))), np.empty(6), np.empty(max(n, 6))
    N, H, Wb, wb, Hb = (np.empty((6, 6)), np.empty((6, 6)), np.empty((6, n)), np.empty(6),
                        np.empty((m, m)))
    if icfg[4]:
        for j in range(n):
            q[j] = _wrap(q0[j], lower[j], upper[j], rev[j] > 0)
    else:
        ent[-1] = np.uint64(0)
        uniform_into(ent, lower, upper, q)
    f = _evaluate(params, target, scale, q, T, J, e, M)
    _normal(J, e, scale, jscale, W, w, N, g)
    lam = _damping(method, f, cfg)
    _copy(best, q)
    best_f = f
    done = _converged(e, weights, cfg)
    iterations, attempt, in_attempt = 0, 0, 0
    window_f = f
    while not done:
        _dls_step(J, e, scale, jscale, lam, q, lower, upper, rev, free, dq, qn, W, w, N, g,
                  H, Wb, wb, Hb)
        fn = _evaluate(params, target, scale, qn, Tn, Jn, en, M)
        # LM takes every finite step (a step that is not finite ends the attempt);
        # DLS every step
        accept = method != 0 or math.isfinite(fn)
        stalled = not accept
        if accept:
            q, qn = qn, q
            T, Tn = Tn, T
            J, Jn = Jn, J
            e, en = en, e
            f = fn
            _normal(J, e, scale, jscale, W, w, N, g)
            lam = _damping(method, f, cfg)
        iterations += 1
        in_attempt += 1
        if f < best_f:
            best_f = f
            _copy(best, q)
        if _converged(e, weights, cfg):
            _copy(best, q)
            done = True
            break
        if _stationary(g, w, cfg):
            stalled = True
        if in_attempt % window == 0:
            if f > (1.0 - cfg[4]) * window_f:
                stalled = True
            window_f = f
        if not (stalled or in_attempt >= max_it):
            continue
        if attempt >= restarts:
            break
        attempt += 1
        if attempt == 1:  # the target's stream default_rng([seed, index])
            pcg64_seed(ent[:-1], st)
        _draw(st, lower, upper, cfg, d, q)
        f = _evaluate(params, target, scale, q, T, J, e, M)
        _normal(J, e, scale, jscale, W, w, N, g)
        lam = _damping(method, f, cfg)
        in_attempt = 0
        window_f = f
        if f < best_f:
            best_f = f
            _copy(best, q)
        if _converged(e, weights, cfg):
            _copy(best, q)
            done = True
    _copy(q_out, best)
    stats[0], stats[1], stats[2] = (1 if done else 0), iterations, attempt


@jit((F1, F1, F1, F1, F1, F1, F1, I1, U1, F3, F2, I1, F2, I2))
def solve_batch(params: Array, lower: Array, upper: Array, scale: Array, jscale: Array,
                weights: Array, cfg: Array, icfg: IntArray, words: UArray, targets: Array,
                q0: Array, indices: IntArray, q_out: Array, stats: IntArray) -> None:
    """Every target in turn (``q0`` ``(N, n)``, read only when ``icfg[4]``)."""
    for i in range(targets.shape[0]):
        solve_target(params, lower, upper, scale, jscale, weights, cfg, icfg, words,
                     targets[i], q0[i], indices[i], q_out[i], stats[i])
