""":mod:`acdm.ik.ranges` compiled: wrapping a value into its range, the blocking test and
the start points of the attempts, one joint or one point at a time, with the same
arithmetic in the same order (the compiled solver takes the reference's steps).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from acdm.kinematics.kernels.jit import jit

__all__ = ["TURN", "lattice_point", "turned", "wrap"]

Array = NDArray[np.float64]

TURN = 2 * math.pi


@jit(None)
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


@jit(None)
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
