"""Every closed-form IK solution of one target (or a batch) in one compiled call: the
closed form, the joint ranges as geometry, the check by forward kinematics, the order
by distance to ``q0`` and the merge of repeats of :func:`acdm.ik.closed.every.ikine_all`,
step for step (the numpy path of that function is the reference; the two agree to
rounding, tested).

``data`` packs one chain (built by :mod:`acdm.ik.closed.compiled`)::

    0 family (FAMILY_* codes), 1 reversed (1.0: the chain is read from the tool back),
    2 dof (the full joint vector), 3 n (the branch's joints, 6), 4 length scale,
    5 relative tolerance of the subproblems, 6 most whole-turn variants of one set,
    7 most rows of one target; 8 axes (18), 26 points (18), 44 tool pose at q = 0 (16, row-major);
    60 the branch's columns in q (n), then R flags (n), lower (n), upper (n) limits;
    then the compiled chain's packed parameters (forward kinematics of the full q);
    last, the distance (length unit) within which a quartic family's missed candidate
    is near the target (:data:`POLISH`).

Rows (``out`` ``(cap, dof + 2)``): the full joint vector, the position error
(length unit) and the rotation error (rad); ``flags`` bit 0 exact, bit 1 singular.
:func:`closed_batch` writes the number of rows per target, ``-1`` when they would not
fit in ``cap``, or ``−count`` when one angle set has ``count`` > ``data[6]`` whole-turn
variants, or :data:`POLISH` (the numpy path must solve the target); :func:`closed_all`
returns arrays of the right size.
"""

from __future__ import annotations

import math
from typing import Any

import numba
import numpy as np
from numpy.typing import NDArray

from acdm.ik.kernels.family_kernel import spherical, three_parallel
from acdm.ik.kernels.linked import jit_entry, jit_helper, jit_linked
from acdm.ik.kernels.order_kernel import order
from acdm.ik.kernels.quartic_family_kernel import spherical_general, three_parallel_general
from acdm.kinematics.kernels.fk_kernel import pose_cs
from acdm.kinematics.kernels.jit import BOOL, F1, F2, F3, I1, I2
from acdm.kinematics.kernels.trig import cos_sin

__all__ = ["FAMILY_SPHERICAL", "FAMILY_SPHERICAL_INTERSECTING", "FAMILY_SPHERICAL_PARALLEL",
           "FAMILY_THREE_PARALLEL", "FAMILY_THREE_PARALLEL_GENERAL", "FIRST_ROWS", "HEADER",
           "POLISH", "closed_all", "closed_batch", "closed_into", "closed_nearest"]

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]

#: Family codes of ``data[0]``.
FAMILY_SPHERICAL_PARALLEL, FAMILY_SPHERICAL_INTERSECTING, FAMILY_THREE_PARALLEL = 1, 2, 3
#: The quartic families (subproblems 5 and 6).
FAMILY_SPHERICAL, FAMILY_THREE_PARALLEL_GENERAL = 4, 5
#: Status of a target the numpy path must solve: a quartic family's candidate missed
#: the equations near the target (a double root; the reference polishes it).
POLISH = -5
#: A missed candidate is near the target (and polished by the reference,
#: :data:`acdm.ik.closed.quartic_families.NEAR`) within ``data[-1]`` (length unit) and
#: within 1e-4 in every rotation entry; the kernel hands over any within this angle
#: (rad), which holds whenever the entries are (|ΔR|max ≥ √2/3 · angle, small angles).
NEAR_ANGLE = 3e-4
#: Where the branch's columns start in ``data``.
HEADER = 60
#: Rows :func:`closed_all` first makes room for (8 angle sets and a few whole-turn
#: variants; a target with more is solved again with room for ``data[7]``: allocating
#: the 8 × 64 rows of ranges of ±2π on every call cost about 1 µs).
FIRST_ROWS = 16
_TURN = 2.0 * math.pi
_I64 = np.int64
_types: Any = numba.types
_I, _F = _types.int64, _types.float64


@jit_linked(_I(F1, F2, F1, F2, I1))
def _candidates(data: Array, T: Array, q0: Array, q: Array, flags: IntArray) -> int:
    """The family's angle sets (branch joints, chain order) into ``q`` ``(8, n)``."""
    n = int(data[3])
    family = int(data[0])
    free = np.empty(n)
    for j in range(n):
        free[j] = q0[int(data[HEADER + j])]
    target = T
    if data[1] != 0.0:  # read from the tool back: T⁻¹, angles −q reversed
        target = np.empty((4, 4))
        target[3, 0], target[3, 1], target[3, 2], target[3, 3] = 0.0, 0.0, 0.0, 1.0
        for r in range(3):
            for c in range(3):
                target[r, c] = T[c, r]
        for r in range(3):
            target[r, 3] = -(T[0, r] * T[0, 3] + T[1, r] * T[1, 3] + T[2, r] * T[2, 3])
        back = free.copy()
        for j in range(n):
            free[j] = -back[n - 1 - j]
    rel = data[5]
    if family == FAMILY_THREE_PARALLEL:
        count = three_parallel(data, target, free, rel, q, flags)
    elif family == FAMILY_SPHERICAL:
        count = spherical_general(data, target, free, rel, q, flags)
    elif family == FAMILY_THREE_PARALLEL_GENERAL:
        count = three_parallel_general(data, target, free, rel, q, flags)
    else:
        count = spherical(data, target, family == FAMILY_SPHERICAL_PARALLEL, free, rel, q,
                          flags)
    if data[1] != 0.0:  # −q reversed, in place (a copy of each row cost an allocation)
        for i in range(count):
            for j in range((n + 1) // 2):
                a, b = q[i, j], q[i, n - 1 - j]
                q[i, j], q[i, n - 1 - j] = -b, -a
    return count


@jit_helper
def _error(data: Array, T: Array, full: Array, pose: Array, c: Array, s: Array
           ) -> tuple[float, float]:
    """Position and rotation error of the full joint vector ``full`` at ``T`` (``c``,
    ``s``: scratch of the chain's length). The rotation error is the angle of
    ``R_T R_poseᵀ``, the length of its rotation vector
    (:func:`acdm.ik.error.rotation_vector`): ``atan2`` of the skew part's length and
    ``trace − 1``, accurate as an angle everywhere (the vector's axis is not needed)."""
    params = data[HEADER + 4 * int(data[3]):]
    n = int(params[0])
    for j in range(n):
        c[j], s[j] = cos_sin(full[int(params[2 + n + j])])
    pose_cs(params, full, c, s, pose)
    dx, dy, dz = pose[0, 3] - T[0, 3], pose[1, 3] - T[1, 3], pose[2, 3] - T[2, 3]
    m00 = T[0, 0] * pose[0, 0] + T[0, 1] * pose[0, 1] + T[0, 2] * pose[0, 2]
    m11 = T[1, 0] * pose[1, 0] + T[1, 1] * pose[1, 1] + T[1, 2] * pose[1, 2]
    m22 = T[2, 0] * pose[2, 0] + T[2, 1] * pose[2, 1] + T[2, 2] * pose[2, 2]
    m01 = T[0, 0] * pose[1, 0] + T[0, 1] * pose[1, 1] + T[0, 2] * pose[1, 2]
    m10 = T[1, 0] * pose[0, 0] + T[1, 1] * pose[0, 1] + T[1, 2] * pose[0, 2]
    m02 = T[0, 0] * pose[2, 0] + T[0, 1] * pose[2, 1] + T[0, 2] * pose[2, 2]
    m20 = T[2, 0] * pose[0, 0] + T[2, 1] * pose[0, 1] + T[2, 2] * pose[0, 2]
    m12 = T[1, 0] * pose[2, 0] + T[1, 1] * pose[2, 1] + T[1, 2] * pose[2, 2]
    m21 = T[2, 0] * pose[1, 0] + T[2, 1] * pose[1, 1] + T[2, 2] * pose[1, 2]
    a0, a1, a2 = m21 - m12, m02 - m20, m10 - m01
    angle = math.atan2(math.sqrt(a0 * a0 + a1 * a1 + a2 * a2), m00 + m11 + m22 - 1.0)
    return math.sqrt(dx * dx + dy * dy + dz * dz), angle


@jit_linked(_I(F1, F2, F1, _F, F2, I1, _I, F2, I1))
def _expand(data: Array, T: Array, q0: Array, tol: float, cand: Array, cflags: IntArray,
            count: int, out: Array, flags: IntArray) -> int:
    """Every whole-turn variant inside the ranges of each angle set, checked by forward
    kinematics, into ``out`` in the order of the numpy path; returns the rows (or the
    error codes of :func:`closed_all`, or :data:`POLISH`)."""
    n, dof = int(data[3]), int(data[2])
    scale_pos = tol * data[4]
    lower, upper = HEADER + 2 * n, HEADER + 3 * n
    firsts = np.empty(n, dtype=_I64)
    sizes = np.empty(n, dtype=_I64)
    pose = np.empty((4, 4))
    full = np.empty(dof)
    chain = int(data[HEADER + 4 * n])
    cs, sn = np.empty(chain), np.empty(chain)
    rows = 0
    quartic = data[0] >= FAMILY_SPHERICAL
    for c in range(count):
        if quartic and (cflags[c] & 1) == 0:  # near the target: the reference polishes
            for k in range(dof):
                full[k] = q0[k]
            for j in range(n):
                full[int(data[HEADER + j])] = cand[c, j]
            err_pos, err_rot = _error(data, T, full, pose, cs, sn)
            if err_pos <= data[data.shape[0] - 1] and err_rot <= NEAR_ANGLE:
                return POLISH
        total = 1
        for j in range(n):
            v, lo, hi = cand[c, j], data[lower + j], data[upper + j]
            if data[HEADER + n + j] == 0.0:  # D
                firsts[j], sizes[j] = 0, (1 if lo <= v <= hi else 0)
            else:
                first = math.ceil((lo - v) / _TURN - 1e-12)
                last = math.floor((hi - v) / _TURN + 1e-12)
                firsts[j], sizes[j] = first, max(last - first + 1, 0)
            total *= sizes[j]
            if total == 0:
                break
        if total == 0:
            continue
        if total > data[6]:
            return -total
        if rows + total > out.shape[0]:
            return -1
        for t in range(total):
            for k in range(dof):
                full[k] = q0[k]
            rest = t
            for j in range(n - 1, -1, -1):
                index = rest % sizes[j]
                rest //= sizes[j]
                v = cand[c, j]
                if data[HEADER + n + j] != 0.0:
                    v = min(max(v + _TURN * (firsts[j] + index), data[lower + j]),
                            data[upper + j])
                full[int(data[HEADER + j])] = v
            err_pos, err_rot = _error(data, T, full, pose, cs, sn)
            for k in range(dof):
                out[rows, k] = full[k]
            out[rows, dof], out[rows, dof + 1] = err_pos, err_rot
            exact = (cflags[c] & 1) == 1 and err_pos <= scale_pos and err_rot <= tol
            flags[rows] = int(exact) + (cflags[c] & 2)
            rows += 1
    return rows


@jit_linked(_I(F1, F2, F1, _F, F2, I1))
def _all(data: Array, T: Array, q0: Array, tol: float, out: Array, flags: IntArray) -> int:
    """Every solution of ``T`` into ``out`` and ``flags``: the rows, or a status
    (the module docstring)."""
    cand = np.empty((8, int(data[3])))
    cflags = np.empty(8, dtype=_I64)
    count = _candidates(data, T, q0, cand, cflags)
    rows = _expand(data, T, q0, tol, cand, cflags, count, out, flags)
    if rows <= 0:
        return rows
    return order(int(data[2]), q0, out, flags, rows)


@jit_helper
def _status(data: Array, T: Array, q0: Array) -> int:
    """0, or ``-2`` for a ``T`` that is not a finite ``(4, 4)``, ``-3`` for a ``q0`` not
    of ``dof`` finite values."""
    if T.shape[0] != 4 or T.shape[1] != 4:
        return -2
    for r in range(4):
        for c in range(4):
            if not math.isfinite(T[r, c]):
                return -2
    if q0.shape[0] != int(data[2]):
        return -3
    for k in range(q0.shape[0]):
        if not math.isfinite(q0[k]):
            return -3
    return 0


@jit_linked(_types.Tuple((_I, F2, I1))(F1, F2, F1, _F))
def _rows(data: Array, T: Array, q0: Array, tol: float) -> tuple[int, Array, IntArray]:
    """:func:`_all` into arrays of its own (room for :data:`FIRST_ROWS` rows first, for
    ``data[7]`` when they do not fit): ``(m, out, flags)``, ``m`` the rows or a status."""
    dof = int(data[2])
    status = _status(data, T, q0)
    m = status
    cap = min(int(data[7]), FIRST_ROWS) if status == 0 else 0
    out = np.empty((cap, dof + 2))
    flags = np.empty(cap, dtype=_I64)
    if status == 0:
        m = _all(data, T, q0, tol, out, flags)
        if m == -1 and cap < int(data[7]):  # more rows than the first try holds
            out = np.empty((int(data[7]), dof + 2))
            flags = np.empty(int(data[7]), dtype=_I64)
            m = _all(data, T, q0, tol, out, flags)
    return m, out, flags


@jit_entry(_types.int64(F1, F2, F1, F2))
def closed_into(data: Array, T: Array, q0: Array, out: Array) -> int:
    """The family's angle sets of the target ``T`` ``(4, 4)`` alone — IK-Geo's answer:
    every solution in ``(−π, π]``, least-squares ones of an unreachable target
    included, no ranges, no check by forward kinematics, no order — into the caller's
    ``out`` ``(≥ 8, n + 1)``: row ``i`` the branch's ``n`` angles (chain order), then
    its flags as a float (bit 0 every subproblem exact, bit 1 an angle free, taken
    from ``q0`` ``(dof,)``). Returns the number of rows, or ``-2``/``-3`` (bad ``T``/
    ``q0``, :func:`closed_all`) or ``-4`` (``out`` too small)."""
    status = _status(data, T, q0)
    n = int(data[3])
    if status != 0:
        return status
    if out.shape[0] < 8 or out.shape[1] < n + 1:
        return -4
    cflags = np.empty(8, dtype=_I64)
    # the solvers write columns 0 … n − 1 of their rows: straight into out
    count = _candidates(data, T, q0, out, cflags)
    for i in range(count):
        out[i, n] = float(cflags[i])
    return count


@jit_entry(_types.Tuple((_types.int64, F2, F2, _types.boolean[:, ::1]))(F1, F2, F1, _types.float64))
def closed_all(data: Array, T: Array, q0: Array, tol: float
               ) -> tuple[int, Array, Array, NDArray[np.bool_]]:
    """Every solution of the target ``T`` ``(4, 4)`` from ``q0`` ``(dof,)`` (the
    off-branch joints, the free angles, the order), ``tol`` the relative tolerance of
    exact: ``(m, q (m, dof), errors (2, m), flags (2, m))`` (position then rotation
    errors; exact then singular), or a status ``m < 0`` with empty arrays: the codes
    of the module docstring, ``-2`` for a ``T`` that is not a finite ``(4, 4)`` and
    ``-3`` for a ``q0`` not of ``dof`` finite values."""
    dof = int(data[2])
    m, out, flags = _rows(data, T, q0, tol)
    rows = max(m, 0)
    q = np.empty((rows, dof))
    err = np.empty((2, rows))
    bits = np.empty((2, rows), dtype=np.bool_)
    for i in range(rows):
        for k in range(dof):
            q[i, k] = out[i, k]
        err[0, i], err[1, i] = out[i, dof], out[i, dof + 1]
        bits[0, i], bits[1, i] = (flags[i] & 1) == 1, (flags[i] & 2) == 2
    return m, q, err, bits


@jit_entry(BOOL(F1, F3, F2, _types.float64, F3, I2, I1))
def closed_batch(data: Array, T: Array, q0: Array, tol: float, out: Array, flags: IntArray,
                 counts: IntArray) -> bool:
    """:func:`closed_all` of each target ``T[i]`` from ``q0[i]`` into ``out[i]``,
    ``flags[i]``, ``counts[i]`` (threads share a batch by slices, the GIL released)."""
    for i in range(T.shape[0]):
        counts[i] = _all(data, T[i], q0[i], tol, out[i], flags[i])
    return True


@jit_entry(_types.Tuple((_types.int64, _types.float64, _types.float64))(
    F1, F2, F1, _types.float64, _types.float64, F1, F1))
def closed_nearest(data: Array, T: Array, q0: Array, tol_pos: float, tol_rot: float,
                   limits: Array, q: Array) -> tuple[int, float, float]:
    """The answer of ``ikine``'s closed form (:mod:`acdm.ik.closed.first`): of the
    solutions of :func:`closed_all` (``data`` with the rotary ranges ``[−π, π]``) within
    ``tol_pos`` (length unit) and ``tol_rot`` (rad), each rotary angle at its whole turn
    nearest to ``q0`` inside the real ranges ``limits`` (the branch's lower then upper
    limits), the one nearest to ``q0`` into ``q`` ``(dof,)``. Returns ``(1, err_pos,
    err_rot)`` when there is one, ``(0, …)`` when none, or a status of
    :func:`closed_all` below 0."""
    m, rows, _ = _rows(data, T, q0, 1e-9)
    if m <= 0:
        return m, 0.0, 0.0
    n, dof = int(data[3]), int(data[2])
    best, best_pos, best_rot = math.inf, 0.0, 0.0
    trial = np.empty(dof)
    for i in range(m):
        err_pos, err_rot = rows[i, dof], rows[i, dof + 1]
        if not (err_pos <= tol_pos and err_rot <= tol_rot):
            continue
        for k in range(dof):
            trial[k] = rows[i, k]
        inside = True
        for j in range(n):
            col = int(data[HEADER + j])
            v, lo, hi = trial[col], limits[j], limits[n + j]
            if data[HEADER + n + j] == 0.0:  # D
                inside = lo <= v <= hi
            else:
                first = math.ceil((lo - v) / _TURN - 1e-12)
                last = math.floor((hi - v) / _TURN + 1e-12)
                if first > last:
                    inside = False
                else:
                    turns = min(max(float(np.rint((q0[col] - v) / _TURN)), first), last)
                    trial[col] = min(max(v + _TURN * turns, lo), hi)
            if not inside:
                break
        if not inside:
            continue
        d = 0.0
        for k in range(dof):
            d += (trial[k] - q0[k]) * (trial[k] - q0[k])
        if d < best:
            best, best_pos, best_rot = d, err_pos, err_rot
            for k in range(dof):
                q[k] = trial[k]
    return (1 if best < math.inf else 0), best_pos, best_rot
