"""The closed forms by family, and what every solver of :mod:`acdm.ik.closed` does with
their angle sets: whole-turn shifts into the joint ranges and the merging of repeats.

:func:`closed_form` is the one dispatch from an IK-Geo family to its solver, shared by
:func:`acdm.ik.closed.every.ikine_all` and the task forms of
:mod:`acdm.ik.closed.partial`.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
from numpy.typing import NDArray

from acdm.errors import ModelError
from acdm.ik.closed.quartic_families import spherical_general_ik, three_parallel_general_ik
from acdm.ik.closed.screws import ScrewChain
from acdm.ik.closed.spherical import spherical_ik
from acdm.ik.closed.structure import Family
from acdm.ik.closed.three_parallel import three_parallel_ik
from acdm.ik.closed.wrist import Candidate

__all__ = ["CLOSED_FAMILIES", "MAX_TURN_COMBINATIONS", "closed_form", "unique_rows",
           "whole_turns"]

Array = NDArray[np.float64]

CLOSED_FAMILIES: tuple[Family, ...] = (
    "spherical + two parallel", "spherical + two intersecting", "spherical",
    "three parallel + two intersecting", "three parallel")
"""The families solved in closed form here (the others: IK-Geo's searches, or the
numeric union)."""

MAX_TURN_COMBINATIONS = 4096
"""At most this many whole-turn variants of one angle set (ranges wider than 2π)."""


def closed_form(s: ScrewChain, family: Family, T: Array, free: Array) -> list[Candidate]:
    """The closed-form angle sets of ``family`` for the target ``T`` (``[]`` for a
    family without one here)."""
    if family == "spherical + two parallel":
        return spherical_ik(s, T, True, free)
    if family == "spherical + two intersecting":
        return spherical_ik(s, T, False, free)
    if family == "three parallel + two intersecting":
        return three_parallel_ik(s, T, free)
    if family == "spherical":
        return spherical_general_ik(s, T, free)
    if family == "three parallel":
        return three_parallel_general_ik(s, T, free)
    return []


def whole_turns(q: Array, lower: Array, upper: Array, revolute: NDArray[np.bool_]
           ) -> list[Array]:
    """Every whole-turn shift of ``q``'s rotary angles inside the ranges (plain floats:
    this runs for every solution)."""
    options: list[list[float]] = []
    count = 1
    turn = 2 * math.pi
    for v, lo, hi, r in zip(q.tolist(), lower.tolist(), upper.tolist(), revolute.tolist(),
                            strict=True):
        if not r:
            values = [v] if lo <= v <= hi else []
        else:
            first = math.ceil((lo - v) / turn - 1e-12)
            last = math.floor((hi - v) / turn + 1e-12)
            values = [min(max(v + turn * n, lo), hi) for n in range(first, last + 1)]
        if not values:
            return []
        count *= len(values)
        options.append(values)
    if count > MAX_TURN_COMBINATIONS:
        raise ModelError(f"joint ranges allow {count} whole-turn variants of one solution "
                         f"(more than {MAX_TURN_COMBINATIONS}); narrow the ranges")
    if count == 1:
        return [np.array([o[0] for o in options])]
    return [np.array(c) for c in itertools.product(*options)]


def unique_rows(q: Array, exact: NDArray[np.bool_], tol: float) -> list[int]:
    """Indices (ascending) of the rows of ``q`` kept when rows within ``tol`` (max over
    joints) are one solution: an exact row before an approximate one, else the first."""
    keep: list[int] = []
    for i in np.argsort(~exact, kind="stable").tolist():  # exact ones first
        if not keep or bool(np.all(np.max(np.abs(q[keep] - q[i]), axis=1) > tol)):
            keep.append(i)
    keep.sort()
    return keep


