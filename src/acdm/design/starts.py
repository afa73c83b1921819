"""Where the design search's IK starts: one point per target and attempt.

The search solves each target on thousands of chains, with a few attempts (seeds) each;
both of its paths (the robot path, :mod:`acdm.design.evaluate`, and the numeric batch,
:mod:`acdm.design.fast`) start an attempt's solve of target ``i`` from the same point of
the chain's ranges, drawn from the seed and ``i`` only, so they give the same answers.
(The library's own first start, the nearest entry of a table of poses,
:mod:`acdm.ik.seeds`, is for one robot solved many times; a candidate chain is solved a
few times, and every attempt must start somewhere new.)

>>> q = start(7, 2, np.array([-1.0, 0.0]), np.array([1.0, np.inf]))
>>> bool(-1.0 <= q[0] <= 1.0 and 0.0 <= q[1] <= np.pi)
True
>>> np.array_equal(q, start(7, 2, np.array([-1.0, 0.0]), np.array([1.0, np.inf])))
True
>>> start(7, 2, np.array([-1.0, 0.5]), np.array([1.0, 2.0]), first=True).tolist()
[0.0, 0.5]
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
from numpy.typing import NDArray

__all__ = ["start"]

Array = NDArray[np.float64]


@lru_cache(maxsize=4096)
def _unit(seed: int, index: int, n: int) -> Array:
    u = np.random.default_rng([seed, index]).random(n)
    u.flags.writeable = False
    return u


def start(seed: int, index: int, lower: Array, upper: Array, first: bool = False) -> Array:
    """``(n,)`` the start of target ``index``'s solve in the attempt of ``seed``: the
    zero position brought into the ranges for the ``first`` attempt (the arm as
    assembled), else uniform in ``[lower, upper]`` (an infinite end taken as ``±π``)."""
    if first:
        zero: Array = np.clip(np.zeros(lower.shape[0]), lower, upper)
        return zero
    lo = np.where(np.isfinite(lower), lower, -np.pi)
    hi = np.where(np.isfinite(upper), upper, np.pi)
    out: Array = lo + (hi - lo) * _unit(int(seed), int(index), int(lo.shape[0]))
    return out
