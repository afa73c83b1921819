"""Pareto fronts and the ranking of feasible designs.

Every objective is turned into a cost (its value for ``min`` objectives, minus it for
``max``). A design *dominates* another when it is no worse in every objective and
better in one. Layer 0 is the Pareto front (no feasible design dominates them),
layer 1 the front of the rest, and so on. The ranking orders designs by layer, then by
the objectives in the task's priority order, then by key (so it is deterministic).

>>> costs = np.array([[1.0, 5.0], [2.0, 2.0], [3.0, 3.0], [1.0, 5.0]])
>>> pareto_layers(costs).tolist()
[0, 0, 1, 0]
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from acdm.design.evaluate import Evaluation
from acdm.design.task import OBJECTIVES

__all__ = ["costs", "dominates", "pareto_layers", "rank"]


def costs(evaluations: Sequence[Evaluation], objectives: Sequence[str]) -> NDArray[np.float64]:
    """``(N, k)`` costs of feasible evaluations (``inf`` where a value is missing)."""
    out = np.full((len(evaluations), len(objectives)), np.inf)
    for i, e in enumerate(evaluations):
        for j, name in enumerate(objectives):
            v = e.objective(name)
            if v is not None:
                out[i, j] = v if OBJECTIVES[name] == "min" else -v
    return out


def dominates(a: NDArray[np.float64], b: NDArray[np.float64]) -> bool:
    """Whether cost vector ``a`` dominates ``b``.

    >>> dominates(np.array([1.0, 2.0]), np.array([1.0, 3.0])), dominates(np.ones(2), np.ones(2))
    (True, False)
    """
    return bool(np.all(a <= b) and np.any(a < b))


def _front(C: NDArray[np.float64]) -> NDArray[np.bool_]:
    """Which rows of ``C`` no other row dominates (chunked, O(N²) comparisons)."""
    n = C.shape[0]
    keep = np.ones(n, dtype=bool)
    step = max(1, 2_000_000 // max(1, n * C.shape[1]))
    for start in range(0, n, step):
        block = C[start:start + step]                       # (b, k)
        le = np.all(C[None, :, :] <= block[:, None, :], axis=2)   # others ≤ block
        lt = np.any(C[None, :, :] < block[:, None, :], axis=2)
        keep[start:start + step] = ~np.any(le & lt, axis=1)
    return keep


def pareto_layers(C: NDArray[np.float64]) -> NDArray[np.int64]:
    """The layer of each row of costs ``C`` ``(N, k)`` (0: the Pareto front)."""
    n = C.shape[0]
    layer = np.full(n, -1, dtype=np.int64)
    remaining = np.arange(n)
    level = 0
    while remaining.size:
        front = _front(C[remaining])
        layer[remaining[front]] = level
        remaining = remaining[~front]
        level += 1
    return layer


def rank(evaluations: Sequence[Evaluation], objectives: Sequence[str]
         ) -> list[tuple[int, Evaluation]]:
    """Feasible evaluations ranked (module docstring): ``[(layer, evaluation)]``, best
    first."""
    feasible = [e for e in evaluations if e.feasible]
    if not feasible:
        return []
    C = costs(feasible, objectives)
    layers = pareto_layers(C)
    order = sorted(range(len(feasible)),
                   key=lambda i: (int(layers[i]), *C[i].tolist(), feasible[i].key))
    return [(int(layers[i]), feasible[i]) for i in order]
