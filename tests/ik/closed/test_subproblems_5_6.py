"""Subproblems 5 and 6 and their quartic (acdm.ik.closed.subproblem5/6): on random
instances with a known solution that solution is returned, every returned solution
solves the equations, unsolvable instances give the flagged least-squares answer,
and degenerate inputs stay finite and flagged."""

from __future__ import annotations

import numpy as np
from hypothesis import assume, example, given, settings
from hypothesis import strategies as st

from acdm.ik.closed.screws import rotation
from acdm.ik.closed.subproblem5 import sp5
from acdm.ik.closed.subproblem6 import quartic_real_roots, sp6, two_circles

coordinate = st.floats(-2.0, 2.0, allow_nan=False).map(lambda x: 0.0 if abs(x) < 1e-6 else x)
vector = st.tuples(coordinate, coordinate, coordinate).map(np.array)
vectors4 = st.tuples(vector, vector, vector, vector).map(np.array)
angle = st.floats(-np.pi, np.pi, allow_nan=False)


def unit(v: np.ndarray) -> np.ndarray:
    assume(np.linalg.norm(v) > 0.1)
    out: np.ndarray = v / np.linalg.norm(v)
    return out


def gap(a: float, b: float) -> float:
    return float(abs(np.angle(np.exp(1j * (a - b)))))


def sp6_residual(H: np.ndarray, K: np.ndarray, P: np.ndarray, d: np.ndarray, t1: float,
                 t2: float) -> np.ndarray:
    return np.array([H[0] @ rotation(K[0], t1) @ P[0] + H[1] @ rotation(K[1], t2) @ P[1],
                     H[2] @ rotation(K[2], t1) @ P[2] + H[3] @ rotation(K[3], t2) @ P[3]]) - d


def jacobian_det(f: object, t1: float, t2: float) -> float:
    """``det ∂f/∂(θ1, θ2)`` by central differences."""
    e = 1e-6
    assert callable(f)
    j1 = (f(t1 + e, t2) - f(t1 - e, t2)) / (2 * e)
    j2 = (f(t1, t2 + e) - f(t1, t2 - e)) / (2 * e)
    return float(abs(j1[0] * j2[1] - j1[1] * j2[0]))


@settings(max_examples=200, deadline=None)
@given(H=vectors4, K=vectors4, P=vectors4, t1=angle, t2=angle)
def test_sp6_finds_the_generating_pair(H: np.ndarray, K: np.ndarray, P: np.ndarray,
                                       t1: float, t2: float) -> None:
    K = np.array([unit(k) for k in K])
    d = sp6_residual(H, K, P, np.zeros(2), t1, t2)
    pairs, n, exact, _ = sp6(H, K, P, float(d[0]), float(d[1]))
    scale = float(np.sum(np.abs(H)) * np.sum(np.abs(P)) + np.abs(d).sum())
    assert 1 <= n <= 4 and np.all(np.isfinite(pairs))
    conditioned = jacobian_det(lambda a, b: sp6_residual(H, K, P, d, a, b), t1, t2)
    if conditioned > 1e-4 * scale ** 2:  # a simple root: exact and found
        assert exact
        assert any(gap(pairs[i, 0], t1) + gap(pairs[i, 1], t2) <= 1e-7 for i in range(n))
    if exact:  # every returned pair solves both equations
        for i in range(n):
            r = sp6_residual(H, K, P, d, pairs[i, 0], pairs[i, 1])
            assert np.abs(r).max() <= 1e-8 * scale


def rotated(k: np.ndarray, theta: np.ndarray, p: np.ndarray) -> np.ndarray:
    """``(N, 3)`` Rodrigues' formula over many angles at once."""
    t = np.atleast_1d(theta)[:, None]
    out: np.ndarray = (p * np.cos(t) + np.cross(k, p) * np.sin(t)
                       + k * (k @ p) * (1 - np.cos(t)))
    return out


@settings(max_examples=40, deadline=None)
@given(H=vectors4, K=vectors4, P=vectors4, extra=st.floats(0.01, 5.0))
@example(  # hypothesis found it: both angles at the crest, the residual 1 (Gauss–Newton crawled)
    H=np.array([[0.0, 0, 2], [0, 0, 0.5], [0, 0, 0], [0, 0, 0]]),
    K=np.array([[0.0, 1, 0], [0, 1, 0], [0, 0, 1], [0, 0, 1]]),
    P=np.array([[0.0, 0, 2], [0, 0, 0.25], [0, 0, 0], [0, 0, 0]]), extra=1.0)
def test_sp6_unsolvable_gives_the_least_squares_pair(H: np.ndarray, K: np.ndarray,
                                                     P: np.ndarray, extra: float) -> None:
    K = np.array([unit(k) for k in K])
    grid = np.linspace(-np.pi, np.pi, 181)
    terms = [rotated(K[i], grid, P[i]) @ H[i] for i in range(4)]  # each term over the grid
    bound = np.linalg.norm(H[0]) * np.linalg.norm(P[0]) + np.linalg.norm(H[1]) * np.linalg.norm(
        P[1])
    d = np.array([bound + extra, float(terms[2][0] + terms[3][0])])  # beyond the first sum
    pairs, n, exact, _ = sp6(H, K, P, float(d[0]), float(d[1]))
    assert not exact and n == 1 and np.all(np.isfinite(pairs[0]))
    r1 = terms[0][:, None] + terms[1][None, :] - d[0]
    r2 = terms[2][:, None] + terms[3][None, :] - d[1]
    best = float(np.sqrt(r1 ** 2 + r2 ** 2).min())  # over a 181 × 181 grid
    assert np.linalg.norm(sp6_residual(H, K, P, d, pairs[0, 0], pairs[0, 1])) <= best + 1e-9
    none = sp6(H, K, P, float(d[0]), float(d[1]), least_squares=False)
    assert none[1] == 0 and not none[2]


def sp5_residual(p: np.ndarray, k: np.ndarray, t: np.ndarray) -> np.ndarray:
    out: np.ndarray = (p[0] + rotation(k[0], t[0]) @ p[1]
                       - rotation(k[1], t[1]) @ (p[2] + rotation(k[2], t[2]) @ p[3]))
    return out


@settings(max_examples=200, deadline=None)
@given(p=vectors4, k=st.tuples(vector, vector, vector), t=st.tuples(angle, angle, angle))
def test_sp5_finds_the_generating_angles(p: np.ndarray, k: tuple[np.ndarray, ...],
                                         t: tuple[float, float, float]) -> None:
    ks = np.array([unit(v) for v in k])
    p0, p1, p2, p3 = p
    # p0 is made to fit: p0 = rot(k2, θ2)(p2 + rot(k3, θ3) p3) − rot(k1, θ1) p1
    p0 = rotation(ks[1], t[1]) @ (p2 + rotation(ks[2], t[2]) @ p3) - rotation(ks[0], t[0]) @ p1
    ps = np.array([p0, p1, p2, p3])
    angles, n, exact, degenerate = sp5(p0, p1, p2, p3, ks[0], ks[1], ks[2])
    size = float(np.abs(ps).sum())
    assert 1 <= n <= 4 and np.all(np.isfinite(angles))

    def reduced(a: float, b: float) -> np.ndarray:  # the two equations in θ1, θ3
        v = p0 + rotation(ks[0], a) @ p1
        w = p2 + rotation(ks[2], b) @ p3
        return np.array([ks[1] @ (v - w), v @ v - w @ w])

    w = p2 + rotation(ks[2], t[2]) @ p3
    off_axis = np.linalg.norm(np.cross(ks[1], w)) > 1e-3 * size
    if jacobian_det(reduced, t[0], t[2]) > 1e-4 * size ** 3 and off_axis:
        assert exact and not degenerate
        assert any(gap(angles[i, 0], t[0]) + gap(angles[i, 1], t[1])
                   + gap(angles[i, 2], t[2]) <= 1e-6 for i in range(n))
    if exact:
        for i in range(n):
            assert np.abs(sp5_residual(ps, ks, angles[i])).max() <= 1e-7 * (1 + size)


def test_sp5_out_of_reach_is_flagged_least_squares() -> None:
    k1, k2, k3 = np.eye(3)
    # |p0 + rot p1| ≥ 9 but |p2 + rot p3| ≤ 2: no solution
    angles, n, exact, _ = sp5(np.array([10.0, 0, 0]), k2, k1, k1 + k2, k1, k2, k3)
    assert n == 1 and not exact and np.all(np.isfinite(angles))


@settings(max_examples=100, deadline=None)
@given(roots=st.lists(st.floats(-50, 50), min_size=4, max_size=4), lead=st.floats(0.1, 10))
def test_quartic_real_roots_are_found(roots: list[float], lead: float) -> None:
    r = np.sort(roots)
    assume(np.min(np.diff(r)) > 1e-3)  # simple roots
    c = lead * np.poly(r)
    out = np.zeros(4)
    n = quartic_real_roots(c, out)
    assert n == 4
    for x in r:
        assert np.min(np.abs(out[:n] - x)) <= 1e-7 * (1 + abs(x))


def test_degenerate_systems_are_flagged_and_finite() -> None:
    # both blocks of rank 1 and independent: one equation per angle, 2 × 2 pairs
    A = np.array([[1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 1.0]])
    pairs, n, exact, degenerate = two_circles(A, np.array([0.5, -0.5]))
    assert n == 4 and exact and not degenerate
    for t1, t2 in pairs[:n]:
        assert np.cos(t1) == np.float64(np.cos(t1)) and abs(np.cos(t1) - 0.5) < 1e-12
        assert abs(np.sin(t2) + 0.5) < 1e-12
    # one equation for two angles: a family, θ1 is the free angle
    A = np.array([[1.0, 0.0, 1.0, 0.0], [2.0, 0.0, 2.0, 0.0]])
    pairs, n, exact, degenerate = two_circles(A, np.array([1.0, 2.0]), free=0.4)
    assert degenerate and exact and pairs[0, 0] == 0.4
    assert abs(np.cos(0.4) + np.cos(pairs[0, 1]) - 1.0) < 1e-12
    # nothing at all
    pairs, n, exact, degenerate = two_circles(np.zeros((2, 4)), np.zeros(2))
    assert degenerate and exact and np.all(np.isfinite(pairs))
