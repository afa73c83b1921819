"""Serial FK: shapes, validation, batching, symbolic = numeric, the paper's FK values."""

from __future__ import annotations

import math

import numpy as np
import pytest
import sympy
from hypothesis import given, settings
from hypothesis import strategies as st

from acdm.errors import ModelError
from acdm.kinematics import Chain, Fixed, Revolute, fk, fk_all, is_rotation, symbolic_fk
from tests.kinematics import paper
from tests.kinematics.strategies import chains, random_q


def test_joint_bookkeeping() -> None:
    c = Chain([Fixed(), Revolute(), Fixed(), Revolute(), Fixed()])  # type: ignore[arg-type]
    assert c.steps[0] == Fixed() and isinstance(c.steps, tuple)
    assert c.dof == 2 and c.joint_index == (None, 0, None, 1, None) and c.joint_steps == (1, 3)
    assert c.kinds == ("R", "R")
    with pytest.raises(ModelError, match=r"Chain.steps\[1\] is not a step"):
        Chain((Fixed(), "R1"))  # type: ignore[arg-type]


@pytest.mark.parametrize(("q", "message"), [
    ([0.0] * 5, "expected 6 joint values, got 5"),
    (np.zeros((3, 7)), r"expected joint values of shape \(N, 6\), got shape \(3, 7\)"),
    (np.zeros((2, 3, 6)), "got shape"),
    (0.0, "got shape"),
    (["0"] * 6, "must be real numbers"),
    ([0, 0, 0, math.nan, 0, 0], r"must be finite; q\[3\] is nan"),
    (np.array([[0.0] * 6, [0, 0, math.inf, 0, 0, 0]]), r"q\[1, 2\] is inf"),
    ([sympy.Symbol("x")] * 6, "must be real numbers"),
    ([1j] * 6, "must be real numbers"),
])
def test_bad_joint_values(q: object, message: str) -> None:
    with pytest.raises(ModelError, match=message):
        fk(paper.chain(), q)  # type: ignore[arg-type]


def test_paper_home_pose() -> None:
    T = fk(paper.chain(), np.zeros(6))
    assert np.allclose(T[:3, :3], np.eye(3), atol=1e-12)
    assert np.allclose(T[:3, 3], [0, -111, 1394], atol=1e-12)


@pytest.mark.parametrize("case", range(len(paper.data()["fk_cases"])))
def test_paper_fk_cases(case: int) -> None:
    """The reference values are rounded to 9 decimals (error ≤ 5e-10), so 1e-9 holds."""
    item = paper.data()["fk_cases"][case]
    T = fk(paper.chain(), item["q_rad"])
    assert np.abs(T - np.array(item["T_mm"])).max() <= 1e-9


def test_batch_equals_single() -> None:
    q = random_q(paper.chain(), 1, 50)
    batch = fk(paper.chain(), q)
    assert batch.shape == (50, 4, 4)
    assert all(np.array_equal(batch[i], fk(paper.chain(), q[i])) for i in range(50))
    assert fk(paper.chain(), q[:0]).shape == (0, 4, 4)


def test_fk_all() -> None:
    c = paper.chain()
    q = random_q(c, 2, 4)
    frames = fk_all(c, q)
    assert frames.shape == (4, 7, 4, 4)
    assert np.array_equal(frames[:, 0], np.broadcast_to(np.eye(4), (4, 4, 4)))
    assert np.allclose(frames[:, -1], fk(c, q), atol=1e-12)
    assert np.allclose(fk_all(c, q[0])[3], fk(Chain(c.steps[:3]), q[0, :3]), atol=1e-12)


def test_zero_dof_chain() -> None:
    c = Chain((Fixed(xyz=(1, 2, 3)),))
    assert np.allclose(fk(c, [])[:3, 3], [1, 2, 3])
    assert fk(c, np.zeros((5, 0))).shape == (5, 4, 4)
    assert fk(Chain(), []).tolist() == np.eye(4).tolist()


def test_symbolic_paper_matches_numeric() -> None:
    T = symbolic_fk(paper.chain(), paper.THETA)
    f = sympy.lambdify(paper.THETA, T, "numpy")
    for q in random_q(paper.chain(), 3, 5):
        assert np.allclose(np.array(f(*q), dtype=float), fk(paper.chain(), q), atol=1e-9)
    assert not T.atoms(sympy.Float)


@settings(max_examples=200, deadline=None)
@given(chains(max_joints=6), st.integers(0, 2**32 - 1))
def test_random_chains_fk(chain: Chain, seed: int) -> None:
    q = random_q(chain, seed, 8)
    T = fk(chain, q)
    assert np.all(np.isfinite(T))
    assert is_rotation(T, tol=1e-12)
    assert np.array_equal(T[:, 3], np.broadcast_to([0.0, 0.0, 0.0, 1.0], (8, 4)))
    assert np.allclose(T[0], fk(chain, q[0]), rtol=0, atol=1e-12 * max(1, np.abs(T).max()))


@settings(max_examples=25, deadline=None)
@given(chains(max_joints=3), st.integers(0, 2**32 - 1))
def test_random_chains_symbolic_equals_numeric(chain: Chain, seed: int) -> None:
    q = random_q(chain, seed, 1)[0]
    symbols = sympy.symbols(f"q1:{chain.dof + 1}")
    f = sympy.lambdify(symbols, symbolic_fk(chain, symbols), "numpy")
    assert np.allclose(np.array(f(*q), dtype=float), fk(chain, q), rtol=0, atol=1e-9)
