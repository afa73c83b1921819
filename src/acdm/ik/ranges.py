"""Joint ranges as geometry, not walls: what the IK solvers do at a range end.

A rotary joint's angle is *coterminal*: ``q`` and ``q ± 2πk`` are the same pose, so a
step that leaves the range is first moved by whole turns (:func:`wrap`) and kept when
that lands inside; only a step that cannot be wrapped into the range (it ends in the
gap a range shorter than 2π leaves) is clipped, and only such a step freezes a joint
that sits on a range end (:func:`blocked`). A rotary joint whose range spans at least
2π therefore never blocks. Prismatic joints are never wrapped.

Start points are spread over the ranges, ends included, by a randomised quasi-random
(Kronecker) sequence (:func:`draw`): attempt ``k`` of a target starts at
``lower + span · frac(φ + k·α)``, with ``φ`` uniform random per target (its stream
``default_rng([seed, index])``) and ``α`` the increments of Roberts' ``R_n`` sequence
(:func:`lattice`). The points of one target fill the joint space, ends included, more
evenly than independent uniform draws (the largest hole they leave is 0.55–0.9 times
as wide for 2–7 joints and 21–101 points): on arms with ranges shorter than a turn,
where most failed attempts end against a range end, this halves the targets that 20
restarts miss.

The compiled kernels (:mod:`acdm.ik.kernels.lm_kernel`) do the same arithmetic in the
same order, so that both solvers take the same steps.

>>> import numpy as np
>>> lo, hi, rev = np.array([-np.pi, 0.0]), np.array([np.pi, 1.0]), np.array([True, False])
>>> np.round(wrap(np.array([[3.5, 1.5]]), lo, hi, rev), 6).tolist()
[[-2.783185, 1.0]]
"""

from __future__ import annotations

import functools
import math

import numpy as np
from numpy.typing import NDArray

__all__ = ["FULL", "TURN", "blocked", "draw", "lattice", "offsets", "wrap"]

Array = NDArray[np.float64]
BoolArray = NDArray[np.bool_]

TURN = 2 * math.pi
#: A range at least this share of a turn counts as a whole turn (±180° converted from
#: degrees may fall an ulp short of 2π).
FULL = 1.0 - 1e-12


def _turned(x: Array, lower: Array, upper: Array,
            revolute: BoolArray) -> tuple[Array, BoolArray]:
    """``x`` moved by the fewest whole turns towards the range, and where that lands a
    value that was outside inside (rotary joints only)."""
    below, above = x < lower, x > upper
    moved = np.where(below, x + np.ceil((lower - x) / TURN) * TURN,
                     np.where(above, x - np.ceil((x - upper) / TURN) * TURN, x))
    ok: BoolArray = revolute & (below | above) & (moved >= lower) & (moved <= upper)
    return moved, ok


def wrap(x: Array, lower: Array, upper: Array, revolute: BoolArray) -> Array:
    """``x`` (``(M, n)``) into the ranges: a rotary value outside its range moved by the
    fewest whole turns that bring it inside, when some do; every other value outside
    clipped to the nearest end."""
    moved, ok = _turned(x, lower, upper, revolute)
    out: Array = np.where(ok, moved, np.clip(x, lower, upper))
    return out


def blocked(q: Array, dq: Array, lower: Array, upper: Array, revolute: BoolArray) -> BoolArray:
    """Joints on a range end whose step ``dq`` points out of the range and ends outside
    it, where whole turns cannot bring it back (``(M, n)``, for the current values
    ``q``); a rotary joint whose range spans a turn (:data:`FULL` of it) never blocks."""
    out_low, out_high = (q <= lower) & (dq < 0), (q >= upper) & (dq > 0)
    x = q + dq
    _, ok = _turned(x, lower, upper, revolute)
    full = revolute & (upper - lower >= FULL * TURN)
    result: BoolArray = (out_low | out_high) & ~ok & ~full & ((x < lower) | (x > upper))
    return result


@functools.cache
def _lattice(n: int) -> tuple[float, ...]:
    g = 2.0  # the root of x^(n+1) = x + 1 in (1, 2), by Newton's method
    for _ in range(64):
        g -= (g ** (n + 1) - g - 1.0) / ((n + 1) * g ** n - 1.0)
    return tuple((1.0 / g) ** (j + 1) % 1.0 for j in range(n))


def lattice(n: int) -> Array:
    """The increments ``α`` ``(n,)`` of the ``R_n`` sequence (Roberts 2018, "The
    unreasonable effectiveness of quasirandom sequences"): ``α_j = g^-(j+1)`` with
    ``g`` the positive root of ``x^(n+1) = x + 1`` (the golden ratio for n = 1).

    >>> round(float(lattice(1)[0]), 12)
    0.61803398875
    """
    return np.array(_lattice(n), dtype=np.float64)


def offsets(seed: int, index: int, n: int) -> Array:
    """The random offset ``φ`` ``(n,)`` of target ``index``: the first ``n`` doubles of
    ``default_rng([seed, index])``."""
    out: Array = np.random.default_rng([seed, index]).random(n)
    return out


def draw(phi: Array, k: int, alpha: Array, lower: Array, upper: Array) -> Array:
    """Start point ``k`` ``(n,)`` of a target with offset ``phi``:
    ``lower + (upper − lower) · frac(phi + k·alpha)``.

    >>> draw(np.array([0.25]), 2, np.array([0.5]), np.array([-1.0]), np.array([1.0]))
    array([-0.5])
    """
    u = phi + k * alpha
    u -= np.floor(u)
    out: Array = lower + (upper - lower) * u
    return out
