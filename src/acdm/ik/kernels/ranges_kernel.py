""":mod:`acdm.ik.ranges` compiled: wrapping a value into its range, the blocking test and
the start points of the attempts (and the table search of :mod:`acdm.ik.seeds`), one
joint or one point at a time, with the same arithmetic in the same order (the compiled
solver takes the reference's steps). The per-joint tests are inlined into the
solver's step.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from acdm.ik.kernels.linked import jit_helper
from acdm.ik.ranges import FULL, TURN
from acdm.kinematics.kernels.jit import jit, jit_callee

__all__ = ["FULL", "TURN", "lattice_point", "nearest", "turned", "wrap"]

Array = NDArray[np.float64]



@jit_helper
def turned(x: float, lo: float, hi: float, rev: bool) -> tuple[float, bool]:
    """``x`` moved by the fewest whole turns towards ``[lo, hi]``, and whether that
    brings a rotary value that was outside inside (``acdm.ik.ranges._turned``)."""
    if x < lo:
        moved = x + math.ceil((lo - x) / TURN) * TURN
    elif x > hi:
        moved = x - math.ceil((x - hi) / TURN) * TURN
    else:
        return x, False
    return moved, bool(rev and lo <= moved <= hi)


@jit_helper
def wrap(x: float, lo: float, hi: float, rev: bool) -> float:
    """:func:`acdm.ik.ranges.wrap` of one value."""
    moved, ok = turned(x, lo, hi, rev)
    return moved if ok else min(max(x, lo), hi)


@jit(None)
def lattice_point(phi: Array, k: int, alpha: Array, lower: Array, upper: Array,
                  out: Array) -> None:
    """:func:`acdm.ik.ranges.draw`: ``out = lower + (upper − lower)·frac(phi + k·alpha)``."""
    for j in range(out.shape[0]):
        u = phi[j] + k * alpha[j]
        u -= math.floor(u)
        out[j] = lower[j] + (upper[j] - lower[j]) * u


@jit_callee
def nearest(features: Array, factors: Array, target: Array, d: Array) -> int:
    """:func:`acdm.ik.seeds.nearest` for one target ``(4, 4)``: the index of the entry
    (a column of ``features`` ``(12, M)``) nearest it (``d``: scratch of ``M``)."""
    m = features.shape[1]
    for i in range(m):
        d[i] = 0.0
    for k in range(12):
        t = target[k, 3] if k < 3 else target[(k - 3) // 3, (k - 3) % 3]
        f = factors[k]
        row = features[k]
        for i in range(m):
            diff = t - row[i]
            d[i] += f * (diff * diff)
    best = 0
    for i in range(1, m):
        if d[i] < d[best]:
            best = i
    return best
