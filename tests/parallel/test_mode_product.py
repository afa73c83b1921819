"""Modes as products of independent legs (acdm.parallel.mode_product): the Delta with
parallelograms splits into its three legs (each a nested sum with its wrist bar), and
every combination of their configurations seen with one platform position is a mode."""

from __future__ import annotations

import numpy as np

from acdm.parallel import modes
from acdm.parallel.constraints import loop_equations
from acdm.parallel.mode_product import components, missing_combinations
from tests.parallel.helpers import robot


def test_the_delta_with_parallelograms_splits_into_its_legs() -> None:
    m = robot("delta-parallelograms").mechanism.model
    parts = components(m)
    assert parts is not None and len(parts) == 3
    assert sorted(p for _, platforms in parts for p in platforms) == \
        sorted(p for p in range(m.n_platforms) if p != m.main)
    assert components(robot("delta").mechanism.model) is None  # simple legs: no platforms


def test_missing_combinations_are_rebuilt_exactly() -> None:
    r = robot("delta-parallelograms")
    mech = r.mechanism
    m = mech.model
    q = mech.reference.q.copy()
    found = modes._joint_search(m, mech.reference, mech.limits, q, 1e-9,
                                np.random.default_rng(0))
    assert len(found) == 16  # 2 platform positions x 2^3 wrist-bar flips
    kept, dropped = found[:9], found[9:]
    extra = missing_combinations(m, kept, tol=1e-9)
    assert extra is not None and extra.converged.all()
    assert len(extra.X) == len(dropped)
    for a in dropped:  # each dropped mode rebuilt, to 1e-9
        assert min(np.abs(a.X - X).max() for X in extra.X) <= 1e-9
    for qi, Xi in zip(extra.q, extra.X, strict=True):
        eq = loop_equations(m, qi, Xi)
        assert max(eq.err_pos, eq.err_rot) <= 1e-9
    assert missing_combinations(m, found, tol=1e-9) is None  # nothing missing


def test_factors_are_the_platform_positions_and_each_legs_wrist_bar_flips() -> None:
    from acdm.parallel.mode_product import Factors

    r = robot("delta-parallelograms")
    mech = r.mechanism
    m = mech.model
    found = modes._joint_search(m, mech.reference, mech.limits, mech.reference.q.copy(),
                                1e-9, np.random.default_rng(1))
    factors = Factors.of(m)
    assert factors is not None and Factors.of(robot("five-bar").mechanism.model) is None
    news = [factors.add(a.X) for a in found]
    assert news[0] and sum(news) <= 1 + 3 + 1 + 3  # each new mode brings a factor or none
    assert not any(factors.add(a.X) for a in found)  # all known now
    assert len(factors.seen) == 2  # two platform positions
    for _, configs in factors.seen:
        assert [len(c) for c in configs] == [2, 2, 2]  # each wrist bar: as is, or flipped
