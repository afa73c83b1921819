"""Joint ranges as geometry (acdm.ik.ranges): wrapping, blocking, start points."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from acdm.ik.ranges import TURN, blocked, draw, lattice, wrap

finite = st.floats(-50.0, 50.0, allow_nan=False)


@settings(max_examples=300, deadline=None)
@given(x=finite, lo=st.floats(-7.0, 3.0), span=st.floats(0.05, 14.0))
def test_wrap_lands_in_the_range_on_the_same_angle_when_it_can(x: float, lo: float,
                                                               span: float) -> None:
    hi = lo + span
    lower, upper = np.array([lo, lo]), np.array([hi, hi])
    rotary, prismatic = wrap(np.array([[x, x]]), lower, upper, np.array([True, False]))[0]
    assert lo <= rotary <= hi and lo <= prismatic <= hi
    assert prismatic == min(max(x, lo), hi)  # never wrapped
    k = np.arange(-20, 21)
    inside = (x + k * TURN >= lo) & (x + k * TURN <= hi)
    if lo <= x <= hi:
        assert rotary == x
    elif inside.any():  # the same angle, by the fewest turns
        assert np.isclose(np.cos(rotary), np.cos(x)) and np.isclose(np.sin(rotary), np.sin(x))
        assert abs(rotary - x) <= np.abs(k[inside] * TURN).min() + 1e-9
    else:  # the angle lies in the range's gap: clipped
        assert rotary == min(max(x, lo), hi)


@settings(max_examples=200, deadline=None)
@given(lo=st.floats(-7.0, 0.0), extra=st.floats(0.0, 6.0), dq=finite)
def test_a_range_of_a_turn_or_more_never_blocks(lo: float, extra: float, dq: float) -> None:
    hi = lo + TURN + extra
    for q in (lo, hi):
        assert not blocked(np.array([[q]]), np.array([[dq]]), np.array([lo]), np.array([hi]),
                           np.array([True])).any()


def test_a_step_into_the_gap_blocks_and_a_step_across_it_does_not() -> None:
    lo, hi = np.array([-np.radians(170)]), np.array([np.radians(170)])
    rev = np.array([True])
    at_low = np.array([[lo[0]]])
    assert blocked(at_low, np.array([[-0.1]]), lo, hi, rev).all()  # into the 20° gap
    assert not blocked(at_low, np.array([[-0.5]]), lo, hi, rev).any()  # across it
    assert not blocked(at_low, np.array([[0.1]]), lo, hi, rev).any()  # inwards
    assert blocked(at_low, np.array([[-0.5]]), lo, hi, np.array([False])).all()  # prismatic
    np.testing.assert_allclose(wrap(at_low - 0.5, lo, hi, rev), at_low - 0.5 + TURN)


def test_lattice_is_roberts_sequence() -> None:
    for n in (1, 2, 6, 7):
        alpha = lattice(n)
        g = 1.0 / alpha[0]
        assert abs(g ** (n + 1) - g - 1.0) < 1e-12
        np.testing.assert_allclose(alpha, g ** -np.arange(1.0, n + 1))
    assert abs(lattice(1)[0] - (np.sqrt(5) - 1) / 2) < 1e-15


def _dispersion(u: np.ndarray, probes: np.ndarray) -> float:
    """The largest distance from a probe to its nearest point (unit torus)."""
    d = np.abs(probes[:, None, :] - u[None, :, :])
    d = np.minimum(d, 1.0 - d)
    return float(np.sqrt((d * d).sum(-1)).min(axis=1).max())


def test_start_points_fill_the_ranges_better_than_random_draws() -> None:
    """The first k start points of a target, whatever its offset, leave smaller holes
    in the joint space (ends included) than k uniform draws: a smaller largest empty
    ball, measured at 3,000 probe points."""
    rng = np.random.default_rng(0)
    for n in (2, 4, 6, 7):
        lower, upper = rng.uniform(-3, 0, n), rng.uniform(0.5, 3, n)
        probes = rng.random((3000, n))
        for k in (21, 101):
            phi = rng.random(n)
            pts = np.array([draw(phi, a, lattice(n), lower, upper) for a in range(k)])
            assert np.all((pts >= lower) & (pts <= upper))
            ours = _dispersion((pts - lower) / (upper - lower), probes)
            theirs = np.median([_dispersion(rng.random((k, n)), probes) for _ in range(9)])
            assert ours < 0.95 * theirs, (n, k, ours, theirs)
