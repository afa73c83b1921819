"""The closed forms by family, and what every solver of :mod:`acdm.ik.closed` does with
their angle sets: whole-turn shifts into the joint ranges and the merging of repeats.

:func:`closed_form` is the one dispatch from an IK-Geo family to its solver, shared by
:func:`acdm.ik.closed.every.ikine_all` and the task forms of
:mod:`acdm.ik.closed.partial`.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from acdm.errors import ModelError
from acdm.ik.closed.quartic_families import spherical_general_ik, three_parallel_general_ik
from acdm.ik.closed.screws import ScrewChain
from acdm.ik.closed.spherical import spherical_ik
from acdm.ik.closed.structure import Family
from acdm.ik.closed.three_parallel import three_parallel_ik
from acdm.ik.closed.wrist import Candidate

__all__ = ["CLOSED", "CLOSED_FAMILIES", "MAX_TURN_COMBINATIONS", "ClosedForm", "closed_form",
           "unique_rows", "whole_turns"]

Array = NDArray[np.float64]

MAX_TURN_COMBINATIONS = 4096
"""At most this many whole-turn variants of one angle set (ranges wider than 2π)."""

Solver = Callable[[ScrewChain, Array, Array], list[Candidate]]


@dataclass(frozen=True)
class ClosedForm:
    """How one family is solved in closed form.

    Attributes:
        solve: ``solve(chain, T, free)``: every angle set ``(q, exact, degenerate)`` of
            the target ``T`` (numpy; the reference).
        kernel: The family's code in :mod:`acdm.ik.kernels.closed_kernel` (the compiled
            path, :mod:`acdm.ik.closed.compiled`), 0 for none (numpy only).
    """

    solve: Solver
    kernel: int = 0


def _spherical_parallel(s: ScrewChain, T: Array, free: Array) -> list[Candidate]:
    return spherical_ik(s, T, True, free)


def _spherical_intersecting(s: ScrewChain, T: Array, free: Array) -> list[Candidate]:
    return spherical_ik(s, T, False, free)


#: The families solved in closed form here, and how (the dispatch table).
CLOSED: dict[Family, ClosedForm] = {
    "spherical + two parallel": ClosedForm(_spherical_parallel, 1),
    "spherical + two intersecting": ClosedForm(_spherical_intersecting, 2),
    "spherical": ClosedForm(spherical_general_ik, 4),
    "three parallel + two intersecting": ClosedForm(three_parallel_ik, 3),
    "three parallel": ClosedForm(three_parallel_general_ik, 5),
}

CLOSED_FAMILIES: tuple[Family, ...] = tuple(CLOSED)
"""The families solved in closed form here (the others: IK-Geo's searches, or the
numeric union)."""


def closed_form(s: ScrewChain, family: Family, T: Array, free: Array) -> list[Candidate]:
    """The closed-form angle sets of ``family`` for the target ``T`` (``[]`` for a
    family without one here)."""
    form = CLOSED.get(family)
    return [] if form is None else form.solve(s, T, free)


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


