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


#: Above this many rows :func:`unique_rows` finds the near pairs first.
_FEW_ROWS = 64
#: A fixed direction of no special value: the rows' projections on it are spread out
#: (whole-turn variants, 2π apart in some joints, do not project onto one value).
_SPREAD = np.sqrt(np.array([2.0, 3.0, 5.0, 7.0, 11.0, 13.0, 17.0, 19.0]))


def unique_rows(q: Array, exact: NDArray[np.bool_], tol: float) -> list[int]:
    """Indices (ascending) of the rows of ``q`` kept when rows within ``tol`` (max over
    joints) are one solution: an exact row before an approximate one, else the first.

    A row is kept when no row kept before it is within ``tol``. For many rows (the
    whole-turn variants of a singular pose's solutions: 112,552 rows for the paper
    robot at ``q = 0``, ranges ±2π) the pairs within ``tol`` are found first, by a sweep
    over the rows' projections on a fixed direction (two rows within ``tol`` in every
    joint project within ``tol`` times the direction's 1-norm), so the work grows
    with the rows, not their square; the rows kept are the same.

    >>> q = np.array([[0.0, 1.0], [1e-12, 1.0], [0.5, 1.0]])
    >>> unique_rows(q, np.array([False, True, True]), 1e-9)
    [1, 2]
    """
    order = np.argsort(~exact, kind="stable").tolist()  # exact ones first
    if len(q) <= _FEW_ROWS:
        keep: list[int] = []
        for i in order:
            if not keep or bool(np.all(np.max(np.abs(q[keep] - q[i]), axis=1) > tol)):
                keep.append(i)
        keep.sort()
        return keep
    n, dof = q.shape
    v = _SPREAD[:dof] / _SPREAD[:dof].sum() if dof <= len(_SPREAD) else np.full(dof, 1 / dof)
    proj = q @ v
    s = np.argsort(proj, kind="stable")
    ps = proj[s]
    ends = np.searchsorted(ps, ps + tol * (1 + 1e-9), side="right")
    near: dict[int, list[int]] = {}
    for p in np.nonzero(ends - np.arange(n) > 1)[0].tolist():
        i = int(s[p])
        js = s[p + 1:ends[p]]
        for j in js[np.max(np.abs(q[js] - q[i]), axis=1) <= tol].tolist():
            near.setdefault(i, []).append(j)
            near.setdefault(j, []).append(i)
    position = np.empty(n, dtype=np.int64)
    position[order] = np.arange(n)
    kept = np.ones(n, dtype=bool)
    for i in sorted(near, key=lambda k: position[k]):  # the others are all kept
        if any(kept[j] and position[j] < position[i] for j in near[i]):
            kept[i] = False
    return np.nonzero(kept)[0].tolist()


