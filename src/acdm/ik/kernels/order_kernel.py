"""The order of every closed-form solution of a target, compiled: sorted by distance to
``q0`` and repeats merged, as :func:`acdm.ik.closed.every.ikine_all` does
(:mod:`acdm.ik.kernels.closed_kernel`'s last step)."""

from __future__ import annotations

import math
from typing import Any

import numba
import numpy as np
from numpy.typing import NDArray

from acdm.ik.kernels.linked import jit_linked
from acdm.kinematics.kernels.jit import F1, F2, I1

__all__ = ["order"]

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]
_I: Any = numba.types.int64
_I64 = np.int64


@jit_linked(_I(_I, F1, F2, I1, _I))
def order(dof: int, q0: Array, out: Array, flags: IntArray, rows: int) -> int:
    """Sort the rows by distance to ``q0`` (stable), merge rows within 1e-9 rad of one
    another (an exact one before an approximate one, else the first) and keep the
    survivors in order; returns how many."""
    dist = np.empty(rows)
    for i in range(rows):
        s = 0.0
        for k in range(dof):
            d = out[i, k] - q0[k]
            s += d * d
        dist[i] = math.sqrt(s)
    order = np.empty(rows, dtype=_I64)
    for i in range(rows):  # stable insertion sort: a handful of rows
        j = i
        while j > 0 and dist[order[j - 1]] > dist[i]:
            order[j] = order[j - 1]
            j -= 1
        order[j] = i
    block = out[:rows].copy()
    fl = flags[:rows].copy()
    width = out.shape[1]
    for i in range(rows):
        for k in range(width):
            out[i, k] = block[order[i], k]
        flags[i] = fl[order[i]]
    keep = np.zeros(rows, dtype=np.bool_)
    kept = np.empty(rows, dtype=_I64)
    count = 0
    for stage in range(2):  # exact rows first, then approximate ones
        for i in range(rows):
            if (flags[i] & 1) != (1 - stage):
                continue
            alone = True
            for m in range(count):
                far = False
                for k in range(dof):
                    if abs(out[kept[m], k] - out[i, k]) > 1e-9:
                        far = True
                        break
                if not far:
                    alone = False
                    break
            if alone:
                keep[i] = True
                kept[count] = i
                count += 1
    at = 0
    for i in range(rows):
        if keep[i]:
            if at != i:
                for k in range(width):
                    out[at, k] = out[i, k]
                flags[at] = flags[i]
            at += 1
    return at
