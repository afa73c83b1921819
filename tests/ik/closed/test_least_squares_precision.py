"""The least-squares answers of subproblems 5 and 6 (no exact solution) compiled
(acdm.ik.kernels.quartic_kernel) and in numpy agree to 1e-12 rad, and each is a
stationary point of its cost to rounding: the minimum's polish ends with Newton on the
cost's gradient (acdm.ik.closed.subproblem6_degenerate.least_squares_pair), where it
used to stop at the first step that did not lower the cost (anywhere within ~1e-8 rad
of the minimum, where the cost is flat to rounding: the two agreed only to ~1e-8)."""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

import numpy as np
import pytest

from acdm.ik.closed import subproblem5, subproblem6
from acdm.ik.closed.screws import rotation
from tests.ik.closed.test_compiled import kernels

PI = np.pi


@pytest.fixture(scope="module")
def Q() -> Iterator[Any]:
    with kernels("numba"):
        from acdm.ik.kernels import quartic_kernel

        yield quartic_kernel


def _unit(rng: np.random.Generator) -> np.ndarray:
    v = rng.normal(size=3)
    return v / np.linalg.norm(v)


def gap(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.max(np.abs(np.angle(np.exp(1j * (np.asarray(a) - b))))))


def gradient(A: np.ndarray, d: np.ndarray, t1: float, t2: float) -> np.ndarray:
    """The gradient of ``|A x(θ) − d|² / 2``."""
    x = np.array([np.cos(t1), np.sin(t1), np.cos(t2), np.sin(t2)])
    J = np.zeros((4, 2))
    J[:, 0] = [-np.sin(t1), np.cos(t1), 0, 0]
    J[:, 1] = [0, 0, -np.sin(t2), np.cos(t2)]
    g: np.ndarray = (A @ J).T @ (A @ x - d)
    return g


def test_subproblem_6_least_squares_pairs_agree_to_1e_12(Q: Any) -> None:
    rng = np.random.default_rng(4)
    compared = 0
    for _ in range(110):
        H = np.array([_unit(rng) for _ in range(4)])
        K = np.array([_unit(rng) for _ in range(4)])
        P = rng.normal(size=(4, 3))
        t1, t2 = rng.uniform(-3, 3, 2)
        d1 = H[0] @ rotation(K[0], t1) @ P[0] + H[1] @ rotation(K[1], t2) @ P[1] + 4.0
        d2 = H[2] @ rotation(K[2], t1) @ P[2] + H[3] @ rotation(K[3], t2) @ P[3]
        a, b = subproblem6.sp6(H, K, P, d1, d2), Q.sp6(H, K, P, d1, d2, True, 0.0)
        assert (a[1], a[2], a[3]) == (b[1], b[2], b[3])
        if a[2]:
            continue
        assert gap(a[0][0], b[0][0]) <= 1e-12
        A = np.zeros((2, 4))
        d = np.array([d1, d2])
        for r in range(2):  # the equations as two_circles takes them
            for side in range(2):
                h, k, p = H[2 * r + side], K[2 * r + side], P[2 * r + side]
                A[r, 2 * side] = h @ p - (h @ k) * (k @ p)
                A[r, 2 * side + 1] = h @ np.cross(k, p)
                d[r] -= (h @ k) * (k @ p)
        scale = np.abs(A).sum() * (np.abs(A).sum() + np.abs(d).sum())
        assert np.abs(gradient(A, d, *a[0][0])).max() <= 1e-12 * scale
        compared += 1
    assert compared >= 100


def test_subproblem_5_least_squares_triples_agree_to_1e_12(Q: Any) -> None:
    rng = np.random.default_rng(5)
    compared = 0
    for _ in range(200):
        p = rng.normal(size=(4, 3))
        k = [_unit(rng) for _ in range(3)]
        a, b = subproblem5.sp5(*p, *k), Q.sp5(*p, *k, True, 0.0, 0.0)
        assert (a[1], a[2], a[3]) == (b[1], b[2], b[3])
        if a[2]:
            continue
        assert gap(a[0][:a[1]], b[0][:b[1]]) <= 1e-12
        compared += 1
    assert compared >= 100
