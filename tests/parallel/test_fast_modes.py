"""``modes="all"`` by its fast paths against the old general search
(:mod:`tests.parallel.mode_oracle`) on random actuated values: the same mode set
(valid and rejected, same count, each platform pose matched to 1e-9)."""

from __future__ import annotations

from typing import Any

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from tests.parallel.helpers import robot
from tests.parallel.mode_oracle import oracle_modes


def _poses(modes: Any, m: Any) -> list[np.ndarray]:
    return [np.array([mode.platforms[n] for n in m.platforms]) for mode in modes]


def _same_set(name: str, offsets: list[float]) -> int:
    r = robot(name)
    m = r.mechanism.model
    q_act = r.mechanism.reference.q[list(m.actuated_joints)] + np.array(offsets)
    fast = r.fkine(q_act, modes="all")
    mine = _poses([*fast.modes, *fast.rejected], m)
    reference = oracle_modes(r, q_act)
    old = [a.X for a in reference]
    assert len(mine) == len(old), (name, offsets, len(mine), len(old))
    for X in old:
        assert min(np.abs(X - Y).max() for Y in mine) <= 1e-9, (name, offsets)
    # the valid ones are the old valid ones
    assert len(fast.modes) == sum(1 for a in reference if not a.violations)
    return len(mine)


small = st.floats(-0.15, 0.15)


@settings(max_examples=2, deadline=None, derandomize=True)
@given(st.lists(small, min_size=2, max_size=2))
def test_five_bar_modes_match_the_general_search(offsets: list[float]) -> None:
    assert _same_set("five-bar", offsets) == 2


@settings(max_examples=2, deadline=None, derandomize=True)
@given(st.lists(small, min_size=3, max_size=3))
def test_delta_modes_match_the_general_search(offsets: list[float]) -> None:
    assert _same_set("delta", offsets) >= 2


@settings(max_examples=1, deadline=None, derandomize=True)
@given(st.lists(st.floats(-10.0, 10.0), min_size=6, max_size=6))
def test_stacked_3rpr_stage_product_matches_the_general_search(offsets: list[float]) -> None:
    r = robot("stacked-3rpr")
    assert r.fkine(r.mechanism.reference.q[list(r.mechanism.model.actuated_joints)],
                   modes="all").search == "sextic"
    assert _same_set("stacked-3rpr", offsets) >= 2


@settings(max_examples=2, deadline=None, derandomize=True)
@given(st.lists(small, min_size=2, max_size=2), st.lists(st.floats(-5.0, 5.0), min_size=2,
                                                          max_size=2))
def test_arm_parallel_wrist_valid_and_rejected_modes_match(arm: list[float],
                                                           legs: list[float]) -> None:
    # the arm's two joints and the wrist's two legs; modes outside the U joint's cone
    # are rejected, those within kept
    assert _same_set("arm-parallel-wrist", [*arm, *legs]) >= 2


@settings(max_examples=1, deadline=None, derandomize=True)
@given(st.lists(small, min_size=3, max_size=3))
def test_delta_with_parallelograms_leg_product_matches_the_general_search(
        offsets: list[float]) -> None:
    # 2 platform positions x 2^3 wrist-bar flips, 14 of them outside the joint ranges
    assert _same_set("delta-parallelograms", offsets) == 16
