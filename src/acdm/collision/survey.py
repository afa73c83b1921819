"""How much of a robot's joint space is in collision: uniform samples within the joint
ranges, checked in batches (with a progress bar on a terminal).

>>> import acdm
>>> robot = acdm.load("examples/paper-6dof.yaml")  # doctest: +SKIP
>>> s = survey(robot.collision_model(), robot.qlim, samples=10_000)  # doctest: +SKIP
>>> round(s.share, 2)  # doctest: +SKIP
0.47
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike
from tqdm import tqdm

from acdm.collision.model import CollisionModel
from acdm.errors import ModelError

__all__ = ["BATCH", "CollisionSurvey", "survey"]

#: Configurations checked per batch.
BATCH = 20_000


@dataclass(frozen=True)
class CollisionSurvey:
    """The result of :func:`survey`.

    Attributes:
        samples: Configurations checked.
        colliding: How many were in collision (with itself or an obstacle).
        pairs: ``((shape, shape), count)`` of the pairs found colliding, most frequent
            first (each colliding configuration counts every pair that collides there).
        seed: The random seed.
    """

    samples: int
    colliding: int
    pairs: tuple[tuple[tuple[str, str], int], ...]
    seed: int

    @property
    def share(self) -> float:
        """The share of configurations in collision (0–1)."""
        return self.colliding / self.samples if self.samples else 0.0


def survey(model: CollisionModel, qlim: ArrayLike, *, samples: int = 100_000, seed: int = 0,
           progress: bool | None = None) -> CollisionSurvey:
    """Check ``samples`` configurations drawn uniformly within the joint ranges ``qlim``
    (``(2, dof)``).

    Args:
        model: The robot's collision model.
        qlim: Lower and upper joint limits.
        samples: How many configurations (≥ 1).
        seed: Seed of ``numpy.random.default_rng``.
        progress: Progress bar on standard error: ``None`` when it is a terminal.
    """
    if isinstance(samples, bool) or not isinstance(samples, int) or samples < 1:
        raise ModelError(f"samples must be a positive integer, got {samples!r}")
    lo, hi = np.asarray(qlim, dtype=np.float64)
    rng = np.random.default_rng(seed)
    colliding = 0
    counts = np.zeros(model.pairs.shape[0], dtype=np.int64)
    quiet = None if progress is None else not progress
    with tqdm(total=samples, unit="q", disable=quiet, desc="collisions") as bar:
        done = 0
        while done < samples:
            n = min(BATCH, samples - done)
            q = np.ascontiguousarray(rng.uniform(lo, hi, (n, lo.shape[0])))
            flags = model.candidates(q)
            hits = model.collides(q, flags)
            colliding += int(hits.sum())
            if hits.any():  # which pairs: every candidate of the colliding rows
                counts += model.pair_collisions(np.ascontiguousarray(q[hits])).sum(axis=0)
            done += n
            bar.update(n)
    names = model.pair_names
    pairs = tuple(sorted(((names[k], int(c)) for k, c in enumerate(counts) if c),
                         key=lambda item: -item[1]))
    return CollisionSurvey(samples, colliding, pairs, seed)
