"""FK against an outside reference: pinocchio, built from the same chain (pin_model.py)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from acdm.kinematics import Chain, derive_mdh, fk, is_rotation
from tests.kinematics import paper
from tests.kinematics.strategies import chains, random_q

pytest.importorskip("pinocchio")
from tests.kinematics.pin_model import fk_pin


def _assert_matches(ours: np.ndarray, ref: np.ndarray) -> None:
    size = np.maximum(1.0, np.linalg.norm(ref[..., :3, 3], axis=-1))
    pos_err = np.linalg.norm(ours[..., :3, 3] - ref[..., :3, 3], axis=-1) / size
    assert pos_err.max() <= 1e-12
    assert np.abs(ours[..., :3, :3] - ref[..., :3, :3]).max() <= 1e-12
    assert is_rotation(ours, tol=1e-12) and is_rotation(ref, tol=1e-12)


def test_paper_robot_against_pinocchio() -> None:
    chain = paper.chain()
    q = random_q(chain, 11, 1000)
    _assert_matches(fk(chain, q), fk_pin(chain, q))


def test_paper_fk_cases_against_pinocchio() -> None:
    """The reference JSON's FK values agree with pinocchio too (they are rounded to 9 decimals)."""
    cases = paper.data()["fk_cases"]
    ref = fk_pin(paper.chain(), np.array([c["q_rad"] for c in cases]))
    assert np.abs(ref - np.array([c["T_mm"] for c in cases])).max() <= 1e-9


@settings(max_examples=200, deadline=None)
@given(chains(), st.integers(0, 2**32 - 1))
def test_random_chains_against_pinocchio(chain: Chain, seed: int) -> None:
    q = random_q(chain, seed, 5)  # 200 chains × 5 = 1000 random q
    _assert_matches(fk(chain, q), fk_pin(chain, q))


def test_derived_paper_table_against_pinocchio() -> None:
    chain = derive_mdh(paper.chain()).to_chain()
    q = random_q(chain, 12, 200)
    _assert_matches(fk(chain, q), fk_pin(paper.chain(), q))
