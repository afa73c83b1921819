"""Pareto layers and ranking, against a direct definition."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from acdm.design.evaluate import Evaluation
from acdm.design.pareto import costs, dominates, pareto_layers, rank


def _brute_layers(C: np.ndarray) -> list[int]:
    n = C.shape[0]
    layer = [-1] * n
    level = 0
    left = set(range(n))
    while left:
        front = {i for i in left if not any(dominates(C[j], C[i]) for j in left if j != i)}
        for i in front:
            layer[i] = level
        left -= front
        level += 1
    return layer


@settings(max_examples=60, deadline=None)
@given(arrays(np.float64, st.tuples(st.integers(1, 40), st.integers(1, 4)),
              elements=st.integers(0, 5).map(float)))
def test_layers_match_the_definition(C: np.ndarray) -> None:
    assert pareto_layers(C).tolist() == _brute_layers(C)


def _e(key: str, modules: int, mass: float, manip: float | None, feasible: bool = True
       ) -> Evaluation:
    return Evaluation(key=key, index=0, expression=key, types=(), modules=modules, dof=modules,
                      mass=mass, feasible=feasible, stage="ok" if feasible else "ik",
                      reason="", manipulability=manip, torque_margin=0.5 if feasible else None)


def test_rank_orders_by_layer_then_priority() -> None:
    es = [_e("a", 6, 40.0, 0.1), _e("b", 7, 30.0, 0.1), _e("c", 7, 45.0, 0.05),
          _e("d", 6, 40.0, 0.2), _e("x", 5, 1.0, None, feasible=False)]
    ranked = rank(es, ["modules", "mass", "manipulability"])
    assert [(layer, e.key) for layer, e in ranked] == [(0, "d"), (0, "b"), (1, "a"), (2, "c")]
    C = costs([e for _, e in ranked], ["modules", "manipulability"])
    assert C[0].tolist() == [6.0, -0.2]  # maximised objectives become negative costs
    assert rank([], ["mass"]) == []
