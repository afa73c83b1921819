"""The compiled trigonometry and random draws agree with libm and numpy."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

pytest.importorskip("numba")

from acdm.ik.compiled import seed_words
from acdm.ik.kernels.rng_kernel import uniform_into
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


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 2**70), index=st.integers(0, 2**32 - 1),
       attempt=st.integers(0, 200), n=st.integers(1, 9))
def test_draws_equal_numpy_default_rng_bit_for_bit(seed: int, index: int, attempt: int,
                                                    n: int) -> None:
    rng = np.random.default_rng(n)
    low = rng.uniform(-7, 0, n)
    high = low + rng.uniform(0, 10, n)
    want = np.random.default_rng([seed, index, attempt]).uniform(low, high)
    words = np.concatenate([seed_words(seed), seed_words(index), seed_words(attempt)])
    got = np.empty(n)
    uniform_into(words, low, high, got)
    np.testing.assert_array_equal(got, want)
