"""One IK call end to end in compiled code: the checks, the solve and the final check by
forward kinematics that :func:`acdm.ik.batch.solve` does around the solver, for a single
target (:mod:`acdm.ik.single`).

Stages, as in :mod:`acdm.ik.batch`: the target must be a rigid transform
(:func:`acdm.ik.options.check_targets`), within the reach bound (``_beyond_reach``);
the start is ``q0`` brought into the ranges (:func:`acdm.ik.ranges.wrap`) or point 0 of
the target's sequence; the solver runs (:data:`acdm.ik.kernels.lm_kernel.solve_in_linked`);
rotary answers move by whole turns next to the start (``_near``); success is decided on
the returned ``q`` by the model's forward kinematics (the kernel behind
:meth:`acdm.robot.Robot.fkine`) and the joint limits.

The status (see :func:`solve_pose`) is 0 (success), 1 (a verified failure), 2 (not a
``4×4`` rigid transform), 3 (beyond the reach bound) or 4 (a ``q0`` of the wrong
length or with entries that are not finite); for 2–4 nothing else is written and the
caller takes the general path, which words the reason or raises the error.

The scratch arrays are views of one block without reference counts
(:mod:`acdm.ik.kernels.scratch`): on one target, allocating them one by one and
counting their references cost more than the solve.
"""

from __future__ import annotations

import math
from typing import Any

import numba
import numpy as np
from numpy.typing import NDArray

from acdm.ik.kernels.linked import jit_entry, jit_helper
from acdm.ik.kernels.lm_kernel import CFG_SIZE, scratch_size, solve_in_linked
from acdm.ik.kernels.ranges_kernel import wrap
from acdm.ik.kernels.rotation_kernel import rotation_vector_into as _rotation_vector
from acdm.ik.kernels.scratch import ivec, mat, uvec, vec
from acdm.kinematics.kernels.fk_kernel import pose_cs
from acdm.kinematics.kernels.jit import F1, F2
from acdm.kinematics.kernels.trig import cos_sin

__all__ = ["HEADER", "solve_pose"]

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]
UArray = NDArray[np.uint64]

#: Entries before the data of :func:`solve_pose`: ``n, dof, words, len(ikp),
#: len(fparams), table size``.
HEADER = 6
_types: Any = numba.types
_I, _F = _types.int64, _types.float64
#: What :func:`solve_pose` returns.
_RESULT = _types.Tuple((_F, _F, _I, _I, _I, _I))
#: Scratch of :func:`_solve` before the solver's block, besides six n-vectors: ``scale,
#: e`` (6 each), a 4×4 and a 3×3.
_SCRATCH = 37


@jit_helper
def _is_rigid(T: Array, tol: float) -> bool:
    for r in range(4):
        for c in range(4):
            if not math.isfinite(T[r, c]):
                return False
    for c in range(4):
        if abs(T[3, c] - (1.0 if c == 3 else 0.0)) > tol:
            return False
    for a in range(3):
        for b in range(3):
            d = T[0, a] * T[0, b] + T[1, a] * T[1, b] + T[2, a] * T[2, b]
            if abs(d - (1.0 if a == b else 0.0)) > tol:
                return False
    det = (T[0, 0] * (T[1, 1] * T[2, 2] - T[1, 2] * T[2, 1])
           - T[0, 1] * (T[1, 0] * T[2, 2] - T[1, 2] * T[2, 0])
           + T[0, 2] * (T[1, 0] * T[2, 1] - T[1, 1] * T[2, 0]))
    return bool(det > 0)


@jit_helper
def _status(target: Array, q0: Array, has_q0: bool, dof: int, extra: Array, cfg: Array,
            w: Array) -> int:
    """0 when the call may go on, else the status 2, 3 or 4 of the module docstring
    (``target`` is ``4×4``)."""
    if not _is_rigid(target, extra[5]):
        return 2
    if w[0] > 0 and w[1] > 0 and w[2] > 0:
        d0, d1, d2 = target[0, 3] - extra[2], target[1, 3] - extra[3], target[2, 3] - extra[4]
        if math.sqrt(d0 * d0 + d1 * d1 + d2 * d2) > extra[1] * (1 + 1e-9) + cfg[0]:
            return 3
    if has_q0:
        for j in range(dof):
            if not math.isfinite(q0[j]):
                return 4
    return 0


@jit_entry(_RESULT(F1, F2, F1, F1))
def solve_pose(data: Array, target: Array, q0: Array, q: Array
               ) -> tuple[float, float, int, int, int, int]:
    """Solve one target (see the module docstring); four arguments, as each costs time
    to pass.

    Args:
        data: :data:`HEADER`, then the branch's limits ``lower, upper`` (n each), the
            robot's limits ``qlo, qhi`` and joint kinds (1 rotary, 0 prismatic; dof
            each), the branch's columns in the full q and the increments of the start
            sequence (n each), ``length_scale, reach, origin (3), rotation tolerance``,
            the settings ``cfg`` of :func:`acdm.ik.kernels.lm_kernel.solve_target`, the 6
            mask weights, ``icfg`` (5), the seed's words, the packed parameters of
            the branch alone (``ikp``) and of the branch in the full model
            (``fparams``), and the table of first starts (:mod:`acdm.ik.seeds`): the
            12 distance factors, the joint vectors (``(m, n)``, row-major) and the
            features (``(12, m)``).
        target: ``(4, 4)``.
        q0: ``(dof,)`` the full start (read when ``icfg[4]``).
        q: ``(dof,)`` gets the answer (or the best point found).

    Returns:
        ``err_pos, err_rot``, the status, converged (0/1), iterations, restarts (a
        tuple costs less to return than the entries of an array to read).
    """
    n, dof, nw, m = int(data[0]), int(data[1]), int(data[2]), int(data[5])
    inf = math.inf
    if target.shape[0] != 4 or target.shape[1] != 4:
        return inf, inf, 2, 0, 0, 0
    if q.shape[0] != dof or (int(data[HEADER + 4 * n + 3 * dof + 16 + CFG_SIZE])
                             and q0.shape[0] != dof):
        return inf, inf, 4, 0, 0, 0  # has_q0 (icfg[4]) and a q0 of the wrong length
    # one block: icfg and the solver's stats (8 int64), the seed's words (nw + 1
    # uint64), then the float scratch; every array below is a view of it (or of an
    # argument) without reference counts (acdm.ik.kernels.scratch). One function, not
    # a checking one calling a solving one: each compiled caller compiles its callees'
    # code again.
    block = np.empty(9 + nw + 6 * n + _SCRATCH + scratch_size(n, m))
    icfg, stats, ent = ivec(block, 0, 5), ivec(block, 5, 3), uvec(block, 8, nw + 1)
    work = vec(block, 9 + nw, block.shape[0] - 9 - nw)
    target = mat(target, 0, 4, 4)
    o = HEADER
    lower, upper = vec(data, o, n), vec(data, o + n, n)
    o += 2 * n
    qlo, qhi, qrev = vec(data, o, dof), vec(data, o + dof, dof), vec(data, o + 2 * dof, dof)
    o += 3 * dof
    joints, alpha = vec(data, o, n), vec(data, o + n, n)
    o += 2 * n
    extra = vec(data, o, 6)
    cfg = vec(data, o + 6, CFG_SIZE)
    weights = vec(data, o + 6 + CFG_SIZE, 6)
    o += 12 + CFG_SIZE
    for k in range(5):
        icfg[k] = int(data[o + k])
    for k in range(nw):
        ent[k] = np.uint64(data[o + 5 + k])
    o += 5 + nw
    ikp = vec(data, o, int(data[3]))
    fparams = vec(data, o + int(data[3]), int(data[4]))
    o += int(data[3]) + int(data[4])
    factors = vec(data, o, 12)
    table_q = mat(data, o + 12, m, n)
    features = mat(data, o + 12 + m * n, 12, m)
    has_q0 = icfg[4] != 0
    if has_q0:
        q0 = vec(q0, 0, dof)
    status = _status(target, q0, has_q0, dof, extra, cfg, weights)
    if status != 0:
        return math.inf, math.inf, status, 0, 0, 0
    q_out = vec(q, 0, dof)
    for j in range(dof):
        q_out[j] = wrap(q0[j] if has_q0 else 0.0, qlo[j], qhi[j], qrev[j] > 0)
    start, centre, jscale = vec(work, 0, n), vec(work, n, n), vec(work, 2 * n, n)
    qb, cs, sn = vec(work, 3 * n, n), vec(work, 4 * n, n), vec(work, 5 * n, n)
    scale, e = vec(work, 6 * n, 6), vec(work, 6 * n + 6, 6)
    Tm, M = mat(work, 6 * n + 12, 4, 4), mat(work, 6 * n + 28, 3, 3)
    o = 6 * n + _SCRATCH
    for j in range(n):
        start[j] = q_out[int(joints[j])]
        centre[j] = start[j] if has_q0 else 0.5 * (lower[j] + upper[j])
        jscale[j] = 1.0 if ikp[2 + j] == 0.0 else extra[0]
    for k in range(6):
        scale[k] = (1.0 / extra[0] if k < 3 else 1.0) * math.sqrt(weights[k])
    index = icfg[4] * 0  # target 0, as an int64 variable (a literal would compile anew)
    solve_in_linked(vec(work, o, work.shape[0] - o), ikp, lower, upper, scale, jscale,
                    weights, alpha, table_q, features, factors, cfg, icfg, ent, target, start,
                    index, qb, stats)
    turn = 2 * np.pi
    for j in range(n):
        moved = qb[j] + np.rint((centre[j] - qb[j]) / turn) * turn
        if ikp[2 + j] == 0.0 and lower[j] <= moved <= upper[j]:
            qb[j] = moved
        q_out[int(joints[j])] = qb[j]
    for j in range(n):
        cs[j], sn[j] = cos_sin(q_out[int(fparams[2 + n + j])])
    pose_cs(fparams, q_out, cs, sn, Tm)  # fk_pose without its scratch
    for r in range(3):
        e[r] = target[r, 3] - Tm[r, 3]
        for c in range(3):
            M[r, c] = target[r, 0] * Tm[c, 0] + target[r, 1] * Tm[c, 1] + target[r, 2] * Tm[c, 2]
    _rotation_vector(M, e)
    ep, er = 0.0, 0.0
    for k in range(3):
        ep += e[k] * e[k] if weights[k] > 0 else 0.0
        er += e[k + 3] * e[k + 3] if weights[k + 3] > 0 else 0.0
    err_pos, err_rot = math.sqrt(ep), math.sqrt(er)
    inside = True
    for j in range(dof):
        if not qlo[j] <= q_out[j] <= qhi[j]:
            inside = False
    ok = inside and err_pos <= cfg[0] and err_rot <= cfg[1]
    return err_pos, err_rot, 0 if ok else 1, stats[0], stats[1], stats[2]
