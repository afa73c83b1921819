"""Where the design search's IK starts: one point per target and attempt.

The search solves each target on thousands of chains, with a few attempts (seeds) each.
The first attempt starts as :mod:`acdm.ik` does (the nearest entry of the chain's table
of poses, :mod:`acdm.ik.seeds`); that start would be the same in every attempt, so both
paths of the search (the robot path, :mod:`acdm.design.evaluate`, and the numeric
batch, :mod:`acdm.design.fast`) start a later attempt's solve of target ``i`` from the
same point of the chain's ranges, drawn from the seed and ``i`` only, so they give the
same answers.

>>> q = start(7, 2, np.array([-1.0, 0.0]), np.array([1.0, np.inf]))
>>> bool(-1.0 <= q[0] <= 1.0 and 0.0 <= q[1] <= np.pi)
True
>>> np.array_equal(q, start(7, 2, np.array([-1.0, 0.0]), np.array([1.0, np.inf])))
True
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


def start(seed: int, index: int, lower: Array, upper: Array) -> Array:
    """``(n,)`` the start of target ``index``'s solve in the (later) attempt of ``seed``:
    uniform in ``[lower, upper]`` (an infinite end taken as ``±π``)."""
    lo = np.where(np.isfinite(lower), lower, -np.pi)
    hi = np.where(np.isfinite(upper), upper, np.pi)
    out: Array = lo + (hi - lo) * _unit(int(seed), int(index), int(lo.shape[0]))
    return out
