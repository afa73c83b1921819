"""Inverse kinematics of many candidates at many targets in one compiled call.

The design search solves the same few targets on thousands of different chains. One
call of :func:`solve_many` runs the IK group's compiled solver
(:data:`acdm.ik.kernels.lm_kernel.solve_in_linked`, called by symbol, not compiled
again here; the IK of :mod:`acdm.ik`: Levenberg–Marquardt with random restarts, the
same steps, stall tests and draws) for every (candidate, target) pair that is asked
for; with ``stop`` set, a candidate's remaining targets are skipped once one fails (a
design must reach them all). Chains of any length share the call: their packed
parameters and limits are concatenated, with offsets.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np
from numba import types
from numpy.typing import NDArray

from acdm.design.starts import start
from acdm.ik import lm
from acdm.ik.compiled import seed_words, settings
from acdm.ik.kernels.linked import jit_entry
from acdm.ik.kernels.lm_kernel import _evaluate, scratch_size, solve_in_linked
from acdm.ik.ranges import lattice
from acdm.ik.seeds import start_table
from acdm.kinematics.compiled import CompiledChain
from acdm.kinematics.kernels.jit import BOOL, F1, F2, F3, I1, I2, U1
from acdm.kinematics.kernels.layout import unpack

#: int64 arrays of 3 dimensions, C order (the per-pair statistics).
I3: Any = types.int64[:, :, ::1]

__all__ = ["IKBatch", "solve_chains", "solve_many"]

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]


@jit_entry((F1, I1, F1, F1, F1, F1, I1, F1, F2, I1, F2, F2, F2, I1, U1, F3, F3, I2, I2, BOOL,
            F3, I3, F3))
def solve_many(params: Array, poff: IntArray, lower: Array, upper: Array, jscale: Array,
               alpha: Array, loff: IntArray, length: Array, tables: Array, toff: IntArray,
               features: Array, weights: Array, cfg: Array, icfg: IntArray,
               words: NDArray[np.uint64], targets: Array, q0: Array, index: IntArray,
               todo: IntArray, stop: bool, q_out: Array, stats: IntArray, errors: Array
               ) -> None:
    """Solve every ``todo[c, t] != 0`` pair.

    Args:
        params: Concatenated packed chains; chain ``c`` is ``params[poff[c]:poff[c+1]]``.
        poff: ``(C + 1,)`` offsets into ``params``.
        lower: Concatenated joint limits (chain ``c``: ``[loff[c]:loff[c+1]]``);
            ``upper``, ``jscale`` (joint column factors) and ``alpha`` (the increments
            of the restarts' sequence, :func:`acdm.ik.ranges.lattice`) likewise.
        loff: ``(C + 1,)`` offsets into those.
        length: ``(C,)`` each chain's length scale.
        tables: ``(R, n_max)`` the chains' tables of starts (:mod:`acdm.ik.seeds`): chain
            ``c``'s rows ``toff[c]:toff[c+1]`` (its first ``n_c`` columns); read when
            ``icfg[4]`` is 0.
        toff: ``(C + 1,)`` offsets into ``tables`` and the columns of ``features``.
        features: ``(12, R)`` the tool poses of the tables' rows.
        weights: ``(T, 6)`` the targets' error weights.
        cfg: ``(T, 8)`` the kernel's float settings per target (tolerances).
        icfg: The integer settings.
        words: The seed.
        targets: ``(T, 4, 4)``.
        q0: ``(C, T, n_max)`` each pair's start (:func:`acdm.design.starts.start`), read
            when ``icfg[4]`` is 1.
        index: ``(C, T)`` each pair's index for the restarts' draws (as
            :func:`acdm.ik.api.ikine_batch` numbers the targets of one call).
        todo: ``(C, T)``.
        stop: Skip a candidate's later targets once one fails.
        q_out: ``(C, T, n_max)`` solutions (the first ``n_c`` entries).
        stats: ``(C, T, 3)``: converged (``1``; ``2``: the best point is within the
            tolerance though the solver's tighter stopping test was not met; ``0`` not
            reached; ``-1`` not tried), iterations, restarts.
    """
    C = poff.shape[0] - 1
    T = targets.shape[0]
    scale = np.empty(6)
    T4, e6, M3 = np.empty((4, 4)), np.empty(6), np.empty((3, 3))
    ent = np.empty(words.shape[0] + 1, dtype=np.uint64)  # the seed and the draw index
    for k in range(words.shape[0]):  # a loop: a slice assignment compiles numpy's checks
        ent[k] = words[k]
    factors = np.empty(12)
    for c in range(C):
        a, b = loff[c], loff[c + 1]
        n = b - a
        # C-contiguous copies (slices of 2-D arrays are not), and the solver called
        # itself rather than through solve_target: the IK group's compiled solver is
        # then used as it is, not typed and compiled again for other array types
        # (issue 31: this kernel's compile after the IK group's, 20 → 9 s of CPU at
        # load 8), and called by symbol, its code not compiled again here
        rows = toff[c + 1] - toff[c]
        table_q, feats = np.empty((rows, n)), np.empty((features.shape[0], rows))
        for r in range(rows):
            for k in range(n):
                table_q[r, k] = tables[toff[c] + r, k]
        for k in range(features.shape[0]):
            for r in range(rows):
                feats[k, r] = features[k, toff[c] + r]
        work = np.empty(scratch_size(n, rows))
        J6 = np.empty((6, n))
        failed = False
        for t in range(T):
            stats[c, t, 0], stats[c, t, 1], stats[c, t, 2] = -1, 0, 0
            if todo[c, t] == 0 or (stop and failed):
                continue
            rot = 0.0
            for k in range(6):
                unit = 1.0 / length[c] if k < 3 else 1.0
                scale[k] = unit * math.sqrt(weights[t, k])
                if k >= 3:
                    rot += weights[t, k] / 3.0
            for k in range(12):  # acdm.ik.seeds.distance_weights
                factors[k] = weights[t, k] / (length[c] * length[c]) if k < 3 else rot
            solve_in_linked(work, params[poff[c]:poff[c + 1]], lower[a:b], upper[a:b], scale,
                     jscale[a:b], weights[t], alpha[a:b], table_q, feats, factors, cfg[t],
                     icfg, ent, targets[t], q0[c, t, :n], index[c, t], q_out[c, t, :n],
                     stats[c, t])
            if stats[c, t, 0] == 0:
                # as acdm.ik decides success on the returned point: within tolerance
                # (not the solver's tighter stopping test) is reached
                _evaluate(params[poff[c]:poff[c + 1]], targets[t], scale, q_out[c, t, :n],
                          T4, J6, e6, M3)
                ep, er = 0.0, 0.0
                for k in range(3):
                    if weights[t, k] > 0:
                        ep += e6[k] * e6[k]
                    if weights[t, k + 3] > 0:
                        er += e6[k + 3] * e6[k + 3]
                errors[c, t, 0], errors[c, t, 1] = math.sqrt(ep), math.sqrt(er)
                if math.sqrt(ep) <= cfg[t, 0] and math.sqrt(er) <= cfg[t, 1]:
                    stats[c, t, 0] = 2
                else:
                    failed = True


class IKBatch:
    """The settings of :func:`solve_chains` for one task's targets.

    Args:
        targets: ``(T, 4, 4)`` target poses.
        weights: ``(T, 6)`` error weights (masks).
        tolerances: ``(T, 2)`` position (length unit) and rotation (rad) tolerances.
        restarts: Random restarts per target.
        max_iterations: Iterations per attempt.
    """

    def __init__(self, targets: Array, weights: Array, tolerances: Array, restarts: int,
                 max_iterations: int) -> None:
        self.targets = np.ascontiguousarray(targets, dtype=np.float64)
        self.weights = np.ascontiguousarray(weights, dtype=np.float64)
        rows = []
        icfg = np.zeros(5, dtype=np.int64)
        for tp, tr in tolerances:
            cfg, icfg = settings(lm.LevenbergMarquardt, float(tp), float(tr),
                                 max_iterations, restarts, True)
            rows.append(cfg)
        self.cfg = np.ascontiguousarray(np.array(rows), dtype=np.float64)
        self.icfg = np.ascontiguousarray(icfg, dtype=np.int64)


def solve_chains(batch: IKBatch, chains: Sequence[tuple[Array, Array, Array, Array, float]],
                 todo: IntArray, seed: int, stop: bool = True,
                 index: IntArray | None = None, table: bool = False
                 ) -> tuple[Array, IntArray, Array]:
    """IK of every asked-for (chain, target) pair (:func:`solve_many`).

    Args:
        batch: The targets and settings.
        chains: Per chain ``(params, lower, upper, revolute mask, length scale)``.
        todo: ``(C, T)`` which pairs to solve.
        seed: The seed of the restarts' draws.
        stop: Skip a chain's later targets after a failure.
        index: ``(C, T)`` the draw index of each pair (default: the target's position).
        table: Start from the nearest pose of each chain's table of starts, as
            :mod:`acdm.ik` does without a ``q0`` (the first attempt), instead of
            :func:`acdm.design.starts.start` of ``seed`` and the target's position.

    Returns:
        ``q`` ``(C, T, n_max)``, ``stats`` ``(C, T, 3)`` and ``errors`` ``(C, T, 2)``
        (see :func:`solve_many`).
    """
    C, T = len(chains), batch.targets.shape[0]
    sizes = [int(lo.shape[0]) for _, lo, _, _, _ in chains]
    n_max = max(sizes, default=0)
    width = max(n_max, 1)
    poff = np.zeros(C + 1, dtype=np.int64)
    loff = np.zeros(C + 1, dtype=np.int64)
    poff[1:] = np.cumsum([p.shape[0] for p, *_ in chains])
    loff[1:] = np.cumsum(sizes)
    cat = np.concatenate
    params = cat([p for p, *_ in chains]) if C else np.zeros(0)
    lower = cat([lo for _, lo, _, _, _ in chains]) if C else np.zeros(0)
    upper = cat([hi for _, _, hi, _, _ in chains]) if C else np.zeros(0)
    rev = cat([r for _, _, _, r, _ in chains]).astype(bool) if C else np.zeros(0, dtype=bool)
    length = np.array([L for *_, L in chains], dtype=np.float64)
    jscale = np.where(rev, 1.0, np.repeat(length, sizes))
    draws = np.tile(np.arange(T), (C, 1)) if index is None else index
    alpha = cat([lattice(n) for n in sizes]) if C else np.zeros(0)
    # the chains' values padded to (C, width): a padding entry is never rotary
    col = np.arange(width)
    inside = col[None, :] < np.array(sizes, dtype=np.int64)[:, None]
    LO, HI, REV = np.zeros((C, width)), np.zeros((C, width)), np.zeros((C, width), bool)
    LO[inside], HI[inside], REV[inside] = lower, upper, rev
    q0 = np.zeros((C, T, width))  # not read when starting from the tables
    for c, (_, lo, hi, _, _) in enumerate([] if table else chains):
        for t in range(T):
            if todo[c, t]:
                q0[c, t, :lo.shape[0]] = start(seed, t, lo, hi)
    toff = np.zeros(C + 1, dtype=np.int64)
    tables, features = np.zeros((0, width)), np.zeros((12, 0))
    if table and C:
        made = [start_table(CompiledChain("", *unpack(p), p), lo, hi)
                for p, lo, hi, _, _ in chains]
        toff[1:] = np.cumsum([m.q.shape[0] for m in made])
        tables = np.zeros((int(toff[-1]), width))
        for c, m in enumerate(made):
            tables[toff[c]:toff[c + 1], :m.q.shape[1]] = m.q
        features = np.ascontiguousarray(np.concatenate([m.features for m in made], axis=1))
    icfg = batch.icfg.copy()
    icfg[4] = 0 if table else 1
    q = np.zeros((C, T, width))
    stats = np.zeros((C, T, 3), dtype=np.int64)
    errors = np.zeros((C, T, 2))
    solve_many(np.ascontiguousarray(params, dtype=np.float64), poff,
               np.ascontiguousarray(lower, dtype=np.float64),
               np.ascontiguousarray(upper, dtype=np.float64),
               np.ascontiguousarray(jscale, dtype=np.float64),
               np.ascontiguousarray(alpha, dtype=np.float64), loff, length, tables, toff,
               features, batch.weights, batch.cfg, icfg, seed_words(int(seed)), batch.targets,
               np.ascontiguousarray(q0, dtype=np.float64),
               np.ascontiguousarray(draws, dtype=np.int64),
               np.ascontiguousarray(todo, dtype=np.int64), bool(stop), q, stats, errors)
    # rotary values by whole turns nearest the start (without one, the middle of the
    # range), as acdm.ik returns them; every chain at once (padding entries stay)
    ref = np.broadcast_to((0.5 * (LO + HI))[:, None, :], q.shape) if table else q0
    moved = q + np.round((ref - q) / (2 * np.pi)) * 2 * np.pi
    ok = REV[:, None, :] & (moved >= LO[:, None, :]) & (moved <= HI[:, None, :])
    q = np.where(ok, moved, q)
    return q, stats, errors
