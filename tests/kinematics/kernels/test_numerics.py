"""The compiled trigonometry and random draws agree with libm and numpy."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

pytest.importorskip("numba")

import numba

from acdm.ik.compiled import seed_words
from acdm.ik.kernels.ranges_kernel import lattice_point
from acdm.ik.kernels.rng_kernel import random_into
from acdm.ik.ranges import draw, lattice, offsets
from acdm.kinematics.kernels.trig import REDUCED_MAX, cos_sin_into


def ulps(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.abs(a - b) / np.spacing(np.maximum(np.abs(b), 1e-300))


def test_cos_sin_within_one_ulp_of_libm() -> None:
    rng = np.random.default_rng(0)
    x = np.concatenate([rng.uniform(-10, 10, 200_000), rng.uniform(-1e4, 1e4, 50_000),
                        rng.uniform(-1e-6, 1e-6, 1000), [0.0, -0.0, math.pi / 4, math.pi / 2,
                                                         math.pi, 2 * math.pi, REDUCED_MAX],
                        rng.uniform(-1e12, 1e12, 1000)])  # the last ones go to libm
    c, s = np.empty_like(x), np.empty_like(x)
    cos_sin_into(x, c, s)
    ref_c = np.array([math.cos(v) for v in x])
    ref_s = np.array([math.sin(v) for v in x])
    # absolute error at most one ulp of 1 (values near zero), else one ulp of the value
    assert np.all((np.abs(c - ref_c) <= 2.3e-16) | (ulps(c, ref_c) <= 1.0))
    assert np.all((np.abs(s - ref_s) <= 2.3e-16) | (ulps(s, ref_s) <= 1.0))


@numba.njit
def _start_point(words: np.ndarray, k: int, alpha: np.ndarray, low: np.ndarray,
                 high: np.ndarray, phi: np.ndarray, out: np.ndarray) -> None:
    random_into(words, phi)
    lattice_point(phi, k, alpha, low, high, out)


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 2**70), index=st.integers(0, 2**32 - 1),
       attempt=st.integers(0, 200), n=st.integers(1, 9))
def test_start_points_equal_the_reference_bit_for_bit(seed: int, index: int, attempt: int,
                                                      n: int) -> None:
    """The compiled offsets are numpy's ``default_rng([seed, index]).random(n)`` and the
    compiled start point is :func:`acdm.ik.ranges.draw`'s, to the last bit."""
    rng = np.random.default_rng(n)
    low = rng.uniform(-7, 0, n)
    high = low + rng.uniform(0, 10, n)
    phi_ref = offsets(seed, index, n)
    np.testing.assert_array_equal(phi_ref, np.random.default_rng([seed, index]).random(n))
    want = draw(phi_ref, attempt, lattice(n), low, high)
    words = np.concatenate([seed_words(seed), seed_words(index)])
    phi, got = np.empty(n), np.empty(n)
    _start_point(words, attempt, lattice(n), low, high, phi, got)
    np.testing.assert_array_equal(phi, phi_ref)
    np.testing.assert_array_equal(got, want)
    assert np.all((got >= low) & (got <= high))
