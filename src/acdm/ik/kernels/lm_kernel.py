"""The IK solver of :mod:`acdm.ik` (Levenberg–Marquardt or damped least squares, with
restarts), compiled: one target after the other (threads share a large batch, see
:mod:`acdm.ik.compiled`).

It is a transcription of :meth:`acdm.ik.solver.IKSolver.solve` with
:func:`acdm.ik.lm.dls_step` and the two methods' ``step``: the same cost, steps, damping
schedule, ranges (wrapping and blocking, :mod:`acdm.ik.ranges`), stall and
stationarity tests, start points (the same offsets, bit for bit, see
:mod:`acdm.ik.kernels.rng_kernel`) and bookkeeping; the constants come from those
modules at each call (:mod:`acdm.ik.compiled`). Only rounding differs (a small LU solve
instead of LAPACK's).

``cfg`` holds ``tol_pos, tol_rot, margin, stationary, stall_decrease, damping (LM:
λ per unit cost; DLS: λ), λ_min, λ_max``; ``icfg`` ``method (0 LM, 1 DLS),
max_iterations, restarts, stall_window, has_q0``. ``scale`` are the task-space row
factors, ``jscale`` the joint-space column factors
(:attr:`acdm.ik.solver.IKProblem.joint_scale`), ``alpha`` the increments of the start
points' sequence (:func:`acdm.ik.ranges.lattice`), ``table_q``, ``features`` and
``factors`` the table of first starts (:mod:`acdm.ik.seeds`); a joint is rotary where the packed
``params`` say so (:mod:`acdm.kinematics.kernels.layout`). The small hot helpers are
inlined into the solver's loop (by LLVM, :func:`~acdm.kinematics.kernels.jit.jit_inline`),
which copies arrays rather than swapping them: on the small arrays of one target,
passing arrays between compiled functions and counting their references costs as much as
the arithmetic. :func:`solve_in` is the solver; :func:`solve_batch` and
:func:`acdm.ik.kernels.pose_kernel.solve_pose` call it compiled once and by symbol
(:data:`solve_in_linked`, :mod:`acdm.ik.kernels.linked`: a compiled caller would
otherwise compile its callees' code again; issue 31), the design kernels through
:func:`solve_target`.
"""

from __future__ import annotations

import math

import numba
import numpy as np
from numpy.typing import NDArray

from acdm.ik.kernels.linalg_kernel import damped, lu_solve6, normal
from acdm.ik.kernels.linked import jit_entry, jit_helper, jit_linked
from acdm.ik.kernels.ranges_kernel import FULL, TURN, lattice_point, nearest, turned, wrap
from acdm.ik.kernels.rng_kernel import random_into
from acdm.ik.kernels.rotation_kernel import rotation_vector_into as _rotation_vector
from acdm.ik.kernels.scratch import mat, vec
from acdm.kinematics.kernels.jacobian_kernel import fk_jacobian
from acdm.kinematics.kernels.jit import F1, F2, F3, I1, I2, U1, jit_callee

__all__ = ["CFG_SIZE", "scratch_size", "solve_batch", "solve_in", "solve_in_linked",
           "solve_target"]

#: Entries of ``cfg`` (see the module docstring).
CFG_SIZE = 8

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]
UArray = NDArray[np.uint64]
_none, _int64 = numba.types.none, numba.types.int64


@jit_callee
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


@jit_helper
def _converged(e: Array, weights: Array, cfg: Array) -> bool:
    ep = 0.0
    er = 0.0
    for k in range(3):
        if weights[k] > 0:
            ep += e[k] * e[k]
        if weights[k + 3] > 0:
            er += e[k + 3] * e[k + 3]
    return bool(math.sqrt(ep) <= cfg[2] * cfg[0] and math.sqrt(er) <= cfg[2] * cfg[1])


@jit_helper
def _stationary(g: Array, w: Array, cfg: Array) -> bool:
    """``|J̃ᵀẽ| ≤ STATIONARY·|ẽ|`` (``g = J̃ᵀẽ`` and ``w = ẽ`` from
    :func:`~acdm.ik.kernels.linalg_kernel.normal`)."""
    g2 = 0.0
    for j in range(g.shape[0]):
        g2 += g[j] * g[j]
    w2 = 0.0
    for k in range(6):
        w2 += w[k] * w[k]
    return bool(math.sqrt(g2) <= cfg[3] * math.sqrt(w2))


@jit_helper
def _dls_step(J: Array, e: Array, scale: Array, js: Array, lam: float, q: Array,
              lower: Array, upper: Array, rev: Array, free: Array, dq: Array, out: Array,
              W: Array, w: Array, N: Array, g: Array, H: Array, Wb: Array, wb: Array,
              Hb: Array) -> None:
    """:func:`acdm.ik.lm.dls_step` for one target: the next ``q`` into ``out``, from the
    normal equations of :func:`~acdm.ik.kernels.linalg_kernel.normal` (``H``, ``Wb``,
    ``wb``, ``Hb``: scratch; ``rev[j]`` 1 for a rotary joint)."""
    n = q.shape[0]
    for a in range(6):
        for b in range(6):
            H[a, b] = N[a, b]
        H[a, a] += lam
    for k in range(6):
        wb[k] = g[k] if n <= 6 else w[k]
    lu_solve6(H, wb)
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
            x = q[j] + dq[j]
            full = rev[j] > 0 and upper[j] - lower[j] >= FULL * TURN
            if (not full and (x < lower[j] or x > upper[j])
                    and not turned(x, lower[j], upper[j], rev[j] > 0)[1]):
                free[j] = 0.0
                blocked = True
    if blocked:
        damped(J, e, scale, js, lam, free, dq, Wb, wb, Hb)
    for j in range(n):
        out[j] = wrap(q[j] + dq[j], lower[j], upper[j], rev[j] > 0)


@jit_helper
def _copy(dst: Array, src: Array) -> None:
    for j in range(src.shape[0]):
        dst[j] = src[j]


@jit_helper
def _damping(method: int, f: float, cfg: Array) -> float:
    """λ at cost ``f``: :func:`acdm.ik.lm.error_damping` for LM, the fixed λ for DLS."""
    if method != 0:
        return float(cfg[5])
    lam = cfg[5] * f
    if not math.isfinite(lam):
        return float(cfg[7])
    return float(min(max(lam, cfg[6]), cfg[7]))


@jit_helper
def scratch_size(n: int, entries: int) -> int:
    """Entries of the scratch block of :func:`solve_in` for ``n`` joints and a table of
    ``entries`` starts."""
    mx, m = max(n, 6), min(n, 6)
    return 25 * n + 7 * mx + m * m + 137 + entries


@jit_callee
def solve_target(params: Array, lower: Array, upper: Array, scale: Array, jscale: Array,
                 weights: Array, alpha: Array, table_q: Array, features: Array,
                 factors: Array, cfg: Array, icfg: IntArray, ent: UArray, target: Array,
                 q0: Array, index: int, q_out: Array, stats: IntArray) -> None:
    """Solve one target; ``q_out`` gets the answer (or the best point), ``stats``
    ``[converged, iterations, restarts used]``.

    ``ent`` holds the seed's 32-bit words and one slot for the target index.
    """
    work = np.empty(scratch_size(q0.shape[0], features.shape[1]))
    solve_in(work, params, lower, upper, scale, jscale, weights, alpha, table_q, features,
             factors, cfg, icfg, ent, target, q0, index, q_out, stats)


def _solve_in(work: Array, params: Array, lower: Array, upper: Array, scale: Array,
             jscale: Array, weights: Array, alpha: Array, table_q: Array, features: Array,
             factors: Array, cfg: Array, icfg: IntArray, ent: UArray, target: Array,
             q0: Array, index: int, q_out: Array, stats: IntArray) -> None:
    """:func:`solve_target` with its scratch arrays in ``work`` (at least
    :func:`scratch_size` entries; views without reference counts,
    :mod:`acdm.ik.kernels.scratch`)."""
    n = q0.shape[0]
    method, max_it, restarts, window = icfg[0], icfg[1], icfg[2], icfg[3]
    mx, m = max(n, 6), min(n, 6)
    q, qn, best, free = vec(work, 0, n), vec(work, n, n), vec(work, 2 * n, n), vec(work, 3 * n, n)
    dq, phi, rev = vec(work, 4 * n, n), vec(work, 5 * n, n), vec(work, 6 * n, n)
    o = 7 * n
    J, Jn, Wb = mat(work, o, 6, n), mat(work, o + 6 * n, 6, n), mat(work, o + 12 * n, 6, n)
    o += 18 * n
    T, Tn, M = mat(work, o, 4, 4), mat(work, o + 16, 4, 4), mat(work, o + 32, 3, 3)
    e, en, w, wb = vec(work, o + 41, 6), vec(work, o + 47, 6), vec(work, o + 53, 6), vec(
        work, o + 59, 6)
    N, H = mat(work, o + 65, 6, 6), mat(work, o + 101, 6, 6)
    o += 137
    g, W, Hb = vec(work, o, mx), mat(work, o + mx, 6, mx), mat(work, o + 7 * mx, m, m)
    dist = vec(work, o + 7 * mx + m * m, features.shape[1])
    W[:, :] = 0.0
    ent[ent.shape[0] - 1] = np.uint64(index)
    iterations, attempt, in_attempt = 0, 0, 0
    for j in range(n):
        rev[j] = 1.0 if params[2 + j] == 0.0 else 0.0
    seeded = False
    if icfg[4] == 0:  # the nearest entry of the table of starts
        _copy(q, table_q[nearest(features, factors, target, dist)])
    else:
        for j in range(n):
            q[j] = wrap(q0[j], lower[j], upper[j], rev[j] > 0)
    f = _evaluate(params, target, scale, q, T, J, e, M)
    _copy(best, q)
    best_f = f
    done = _converged(e, weights, cfg)
    lam = 0.0
    if not done:  # the step's normal equations, not needed when the start is a solution
        normal(J, e, scale, jscale, W, w, N, g)
        lam = _damping(method, f, cfg)
    window_f = f
    while not done:
        _dls_step(J, e, scale, jscale, lam, q, lower, upper, rev, free, dq, qn, W, w, N, g,
                  H, Wb, wb, Hb)
        fn = _evaluate(params, target, scale, qn, Tn, Jn, en, M)
        # LM takes every finite step (a step that is not finite ends the attempt);
        # DLS every step
        accept = method != 0 or math.isfinite(fn)
        stalled = not accept
        if accept:  # copied, not swapped: swapping arrays costs reference counting
            _copy(q, qn)
            _copy(e, en)
            for r in range(4):
                for c in range(4):
                    T[r, c] = Tn[r, c]
            for r in range(6):
                for c in range(n):
                    J[r, c] = Jn[r, c]
            f = fn
            normal(J, e, scale, jscale, W, w, N, g)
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
        if not seeded:
            random_into(ent, phi)
            seeded = True
        lattice_point(phi, attempt, alpha, lower, upper, q)
        f = _evaluate(params, target, scale, q, T, J, e, M)
        normal(J, e, scale, jscale, W, w, N, g)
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


#: The solver for other kernels (any array layouts: the design kernels pass slices).
solve_in = jit_callee(_solve_in)
#: The solver compiled once for C-ordered arrays and called by symbol
#: (:mod:`acdm.ik.kernels.linked`) from :func:`solve_batch` and
#: :func:`acdm.ik.kernels.pose_kernel.solve_pose`.
solve_in_linked = jit_linked(
    _none(F1, F1, F1, F1, F1, F1, F1, F1, F2, F2, F1, F1, I1, U1, F2, F1, _int64, F1, I1),
    name="solve_in_linked")(_solve_in)


@jit_entry((F1, F1, F1, F1, F1, F1, F1, F2, F2, F1, F1, I1, U1, F3, F2, I1, F2, I2))
def solve_batch(params: Array, lower: Array, upper: Array, scale: Array, jscale: Array,
                weights: Array, alpha: Array, table_q: Array, features: Array,
                factors: Array, cfg: Array, icfg: IntArray, words: UArray, targets: Array,
                q0: Array, indices: IntArray, q_out: Array, stats: IntArray) -> None:
    """Every target in turn (``q0`` ``(N, n)``, read only when ``icfg[4]``)."""
    ent = np.empty(words.shape[0] + 1, dtype=np.uint64)
    for k in range(words.shape[0]):  # a loop: a slice assignment compiles numpy's checks
        ent[k] = words[k]
    work = np.empty(scratch_size(q0.shape[1], features.shape[1]))
    for i in range(targets.shape[0]):
        solve_in_linked(work, params, lower, upper, scale, jscale, weights, alpha, table_q,
                        features, factors, cfg, icfg, ent, targets[i], q0[i], indices[i],
                        q_out[i], stats[i])
