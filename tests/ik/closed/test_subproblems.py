"""Paden–Kahan subproblems 1–4 (acdm.ik.closed.subproblems): the returned angles
satisfy each subproblem's equation, every solution is found, the least-squares angle
is the best one, and degenerate inputs are flagged with finite answers."""

from __future__ import annotations

import numpy as np
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from acdm.ik.closed.screws import rotation
from acdm.ik.closed.subproblems import REL_TOL, sp1, sp2, sp3, sp4

# tiny coordinates become 0: their squares underflow, and so would the test's scales
coordinate = st.floats(-2.0, 2.0, allow_nan=False).map(lambda x: 0.0 if abs(x) < 1e-6 else x)
vector = st.tuples(coordinate, coordinate, coordinate).map(np.array)
angle = st.floats(-np.pi, np.pi, allow_nan=False)
GRID = np.linspace(-np.pi, np.pi, 20001)


def unit(v: np.ndarray) -> np.ndarray:
    assume(np.linalg.norm(v) > 0.1)
    out: np.ndarray = v / np.linalg.norm(v)
    return out


def same_angle(a: float, b: float, tol: float) -> bool:
    return bool(abs(np.angle(np.exp(1j * (a - b)))) <= tol)


def rotated(k: np.ndarray, theta: np.ndarray, p: np.ndarray) -> np.ndarray:
    """``(N, 3)`` Rodrigues' formula over many angles at once."""
    t = np.atleast_1d(theta)[:, None]
    out: np.ndarray = (p * np.cos(t) + np.cross(k, p) * np.sin(t)
                       + k * (k @ p) * (1 - np.cos(t)))
    return out


def sp4_residual(h: np.ndarray, p: np.ndarray, k: np.ndarray, d: float,
                 theta: np.ndarray) -> np.ndarray:
    out: np.ndarray = rotated(k, theta, p) @ h - d
    return out


@settings(max_examples=300, deadline=None)
@given(p1=vector, k=vector, theta=angle)
def test_sp1_returns_the_rotation_that_maps_p1_onto_p2(p1: np.ndarray, k: np.ndarray,
                                                       theta: float) -> None:
    k = unit(k)
    assume(np.linalg.norm(np.cross(k, p1)) > 1e-3)
    p2 = rotation(k, theta) @ p1
    r = sp1(p1, p2, k)
    assert r.exact and not r.degenerate and len(r.values) == 1
    assert np.allclose(rotation(k, r.values[0]) @ p1, p2, atol=1e-12)
    assert same_angle(r.values[0], theta, 1e-9)


@settings(max_examples=200, deadline=None)
@given(p1=vector, p2=vector, k=vector)
def test_sp1_least_squares_is_the_closest_rotation(p1: np.ndarray, p2: np.ndarray,
                                                   k: np.ndarray) -> None:
    k = unit(k)
    r = sp1(p1, p2, k)
    best = np.linalg.norm(rotated(k, GRID, p1) - p2, axis=1).min()
    assert np.linalg.norm(rotation(k, r.values[0]) @ p1 - p2) <= best + 1e-9
    solvable = np.isclose(np.linalg.norm(np.cross(k, p1)), np.linalg.norm(np.cross(k, p2)),
                          rtol=0, atol=1e-6) and np.isclose(k @ p1, k @ p2, rtol=0, atol=1e-6)
    if not solvable:
        assert not r.exact


@settings(max_examples=300, deadline=None)
@given(h=vector, p=vector, k=vector, theta=angle)
def test_sp4_finds_every_solution(h: np.ndarray, p: np.ndarray, k: np.ndarray,
                                  theta: float) -> None:
    k = unit(k)
    d = float(h @ rotation(k, theta) @ p)
    r = sp4(h, p, k, d)
    assert r.exact and 1 <= len(r.values) <= 2
    scale = np.linalg.norm(h) * np.linalg.norm(p) + abs(d)
    assert np.all(np.abs(sp4_residual(h, p, k, d, np.array(r.values))) <= 1e-9 * scale)
    if r.degenerate:  # every angle solves it
        assert np.all(np.abs(sp4_residual(h, p, k, d, GRID[::500])) <= 1e-9 * scale)
        return
    # the generating angle is among the solutions, unless it is a (near-)double root
    f = sp4_residual(h, p, k, d, GRID)
    slope = np.abs(np.gradient(f, GRID))[np.argmin(np.abs(GRID - theta))]
    if slope > 1e-3 * scale:
        assert any(same_angle(t, theta, 1e-6) for t in r.values)
    # no root is missed: every sign change of the residual lies next to a returned angle
    changes = GRID[:-1][np.sign(f[:-1]) * np.sign(f[1:]) < 0]
    for c in changes:
        assert any(same_angle(t, c, 1e-3) for t in r.values)


@settings(max_examples=200, deadline=None)
@given(h=vector, p=vector, k=vector, extra=st.floats(1e-3, 5.0))
def test_sp4_out_of_reach_gives_the_least_squares_angle(h: np.ndarray, p: np.ndarray,
                                                        k: np.ndarray, extra: float) -> None:
    k = unit(k)
    values = sp4_residual(h, p, k, 0.0, GRID[::10])
    d = float(values.max()) + extra  # beyond every value of h · rot p
    r = sp4(h, p, k, d)
    assert not r.exact and len(r.values) == 1 and np.isfinite(r.values[0])
    assert abs(sp4_residual(h, p, k, d, np.array(r.values))[0]) <= extra + 1e-9


@settings(max_examples=300, deadline=None)
@given(p1=vector, p2=vector, k=vector, theta=angle)
def test_sp3_angles_give_the_distance(p1: np.ndarray, p2: np.ndarray, k: np.ndarray,
                                      theta: float) -> None:
    k = unit(k)
    d = float(np.linalg.norm(rotation(k, theta) @ p1 - p2))
    r = sp3(p1, p2, k, d)
    assert r.exact
    for t in r.values:
        got = np.linalg.norm(rotation(k, t) @ p1 - p2)
        if r.degenerate:  # every θ solves the squared-distance equation to its tolerance
            size = p1 @ p1 + p2 @ p2 + d * d
            assert abs(got**2 - d**2) <= 2 * REL_TOL * size
        else:
            assert abs(got - d) <= 1e-7 * (1 + d)
    dist = np.linalg.norm(rotated(k, GRID[::10], p1) - p2, axis=1)
    slope = np.abs(np.gradient(dist, GRID[::10]))[np.argmin(np.abs(GRID[::10] - theta))]
    if not r.degenerate and slope > 1e-2:
        assert any(same_angle(t, theta, 1e-5) for t in r.values)


@settings(max_examples=300, deadline=None)
@given(p1=vector, k1=vector, k2=vector, t1=angle, t2=angle)
def test_sp2_pairs_solve_the_equation(p1: np.ndarray, k1: np.ndarray, k2: np.ndarray,
                                      t1: float, t2: float) -> None:
    k1, k2 = unit(k1), unit(k2)
    assume(np.linalg.norm(np.cross(k1, k2)) > 1e-2)
    p2 = rotation(k2, -t2) @ rotation(k1, t1) @ p1
    r = sp2(p1, p2, k1, k2)
    # a vector on (or within 1e-6 of) an axis is ill-conditioned: the tangent root of
    # the first angle is only good to the square root of the rounding, and the answer
    # may be flagged least squares or degenerate; everywhere else it is exact
    size = np.linalg.norm(p1)
    near_axis = (np.linalg.norm(np.cross(k1, p1)) <= 1e-6 * size
                 or np.linalg.norm(np.cross(k2, p2)) <= 1e-6 * size)
    assert (r.exact or r.degenerate or near_axis) and 1 <= len(r.values) <= 2
    for a, b in r.values:
        assert np.allclose(rotation(k1, a) @ p1, rotation(k2, b) @ p2,
                           atol=1e-8 if r.exact else 1e-6)
    # the generating pair is found when it is a simple root of the first angle's equation
    f = sp4_residual(k2, p1, k1, float(k2 @ p2), GRID[::10])
    slope = np.abs(np.gradient(f, GRID[::10]))[np.argmin(np.abs(GRID[::10] - t1))]
    if not r.degenerate and slope > 1e-2 * (1 + np.linalg.norm(p1)):
        assert any(same_angle(a, t1, 1e-5) and same_angle(b, t2, 1e-4) for a, b in r.values)


def test_degenerate_inputs_are_flagged_and_finite() -> None:
    z = np.array([0.0, 0.0, 1.0])
    x = np.array([1.0, 0.0, 0.0])
    on_axis = sp1(z, 2 * z, z, free=0.7)  # a vector on the axis: any angle, lengths differ
    assert on_axis.degenerate and not on_axis.exact and on_axis.values == (0.7,)
    flat = sp4(z, z, z, 1.0, free=0.3)  # h · rot p = 1 for every angle
    assert flat.degenerate and flat.exact and flat.values == (0.3,)
    never = sp4(z, z, z, 2.0)  # ... and never 2
    assert never.degenerate and not never.exact
    parallel = sp2(x, x, z, z, free=0.2)  # two parallel axes: a family of pairs
    assert parallel.degenerate and all(np.isfinite(v) for pair in parallel.values
                                       for v in pair)
    zero = sp3(np.zeros(3), np.zeros(3), z, 0.0)
    assert zero.degenerate and zero.exact and np.isfinite(zero.values).all()
    tangent = sp4(x, x, z, 1.0 + 1e-15)  # a tangent missed by rounding counts as exact
    assert tangent.exact and tangent.values == (0.0,)
