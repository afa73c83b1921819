"""The LM method of acdm.ik.lm: damping by the error (Gauss–Newton's quadratic
convergence near a solution) and dimensionless joint variables (a prismatic joint in mm
moves as readily as a rotary one in rad)."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from acdm.ik.context import branch_context
from acdm.ik.lm import LAMBDA_ERROR, LAMBDA_MAX, LAMBDA_MIN, error_damping
from tests.kinematics.test_jacobian import load


@given(st.floats(allow_nan=True, allow_infinity=True))
def test_error_damping_is_finite_and_bounded(E: float) -> None:
    lam = float(error_damping(np.array([E]))[0])
    assert LAMBDA_MIN <= lam <= LAMBDA_MAX
    if np.isfinite(E) and LAMBDA_MIN <= LAMBDA_ERROR * E <= LAMBDA_MAX:
        assert lam == LAMBDA_ERROR * E


@pytest.mark.parametrize("seed", [3, 4, 5, 6, 7])
def test_convergence_is_quadratic_near_a_solution(seed: int) -> None:
    """From 0.02 rad off a solution each iteration about squares the dimensionless error
    ``ε = |(Δp / reach, Δθ)|``: ``ε_{k+1} ≤ C ε_k²`` with ``C = 100`` (the constant of
    these targets is ~20). A damping that does not vanish with the error gives a linear
    rate, ``ε_{k+1} ≈ ρ ε_k`` with a fixed ``ρ``, which breaks the bound within the
    three iterations once ``ε`` falls below ``ρ / C``."""
    robot = load("paper-6dof")
    scale = branch_context(robot).length_scale
    rng = np.random.default_rng(seed)
    q = rng.uniform(-3, 3, robot.dof)
    T = robot.fkine(q)
    q0 = q + rng.normal(0, 2e-2, robot.dof)
    results = [robot.ikine(T, q0=q0, restarts=0, max_iterations=k) for k in (1, 2, 3)]
    eps = [float(np.hypot(r.err_pos / scale, r.err_rot)) for r in results]
    assert eps[0] > 1e-6
    for a, b in itertools.pairwise(eps):
        assert b <= 100 * a * a, eps
    r = robot.ikine(T, q0=q0, restarts=0)
    assert r.success and r.iterations <= 4


@pytest.mark.parametrize("method", ["lm", "dls"])
def test_a_prismatic_joint_converges_as_fast_as_a_rotary_one(method: str) -> None:
    """SCARA (R R D R, mm): only the prismatic joint is 60 mm off. The pose is linear in
    it, so a Gauss–Newton step in dimensionless variables lands on the solution at once;
    in mm, its Jacobian column is ~1/reach of a rotary one and the damping would hold it
    to a crawl (hundreds of iterations)."""
    robot = load("scara-4dof")
    q = np.array([0.4, -0.7, 80.0, 0.3])
    T = robot.fkine(q)
    q0 = q.copy()
    q0[2] -= 60.0
    r = robot.ikine(T, q0=q0, restarts=0, method=method)
    assert r.success and r.iterations <= 3
    np.testing.assert_allclose(r.q, q, atol=1e-6)
