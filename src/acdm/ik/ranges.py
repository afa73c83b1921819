"""Joint ranges as geometry, not walls: what the IK solvers do at a range end.

A rotary joint's angle is *coterminal*: ``q`` and ``q ± 2πk`` are the same pose, so a
step that leaves the range is first moved by whole turns (:func:`wrap`) and kept when
that lands inside; only a step that cannot be wrapped into the range (it ends in the
gap a range shorter than 2π leaves) is clipped, and only such a step freezes a joint
that sits on a range end (:func:`blocked`). A rotary joint whose range spans at least
2π therefore never blocks. Prismatic joints are never wrapped.

Restart points (:func:`draw`) are uniform in the ranges for most joints but put a share
of the joints near a range end (:data:`END_SHARE` of them, within :data:`END_BAND` of
the span from it), where a solution is hardest to reach from the inside: an attempt
that must arrive at a range end through the clipped steps of a solver walking along
the range wall stalls more often than one started next to it.

The compiled kernels (:mod:`acdm.ik.kernels.lm_kernel`) do the same arithmetic in the
same order, so that both solvers take the same steps.

>>> import numpy as np
>>> lo, hi, rev = np.array([-np.pi, 0.0]), np.array([np.pi, 1.0]), np.array([True, False])
>>> np.round(wrap(np.array([[3.5, 1.5]]), lo, hi, rev), 6).tolist()
[[-2.783185, 1.0]]
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

__all__ = ["END_BAND", "END_SHARE", "TURN", "blocked", "draw", "wrap"]

Array = NDArray[np.float64]
BoolArray = NDArray[np.bool_]

TURN = 2 * math.pi
#: Share of the joints of a restart point drawn near a range end (half at each end).
END_SHARE = 0.2
#: Width of the band at a range end, as a fraction of the span.
END_BAND = 0.05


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
    """Joints on a range end whose step ``dq`` points out of the range and cannot be
    wrapped back into it (``(M, n)``, for the current values ``q``)."""
    out_low, out_high = (q <= lower) & (dq < 0), (q >= upper) & (dq > 0)
    _, ok = _turned(q + dq, lower, upper, revolute)
    result: BoolArray = (out_low | out_high) & ~ok
    return result


def draw(rng: np.random.Generator, lower: Array, upper: Array) -> Array:
    """One restart point ``(n,)`` from ``rng``: ``2n`` doubles ``u, v``; joint ``j`` is
    ``lower + band·u`` when ``v < END_SHARE/2``, ``upper − band·u`` when
    ``v < END_SHARE``, else ``lower + span·u`` (``span = upper − lower``,
    ``band = END_BAND · span``)."""
    n = lower.shape[0]
    d = rng.random(2 * n)
    u, v = d[:n], d[n:]
    span = upper - lower
    band = END_BAND * span
    out: Array = np.where(v < 0.5 * END_SHARE, lower + band * u,
                          np.where(v < END_SHARE, upper - band * u, lower + span * u))
    return out
