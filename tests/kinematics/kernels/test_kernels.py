"""The kernels equal the generic numpy FK and Jacobian on every example robot."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from acdm.errors import ModelError
from acdm.kinematics import evaluate as api
from acdm.kinematics.chain import fk
from acdm.kinematics.jacobian import jacob0 as generic_jacob0
from acdm.kinematics.kernels import backend
from acdm.robot import Robot
from tests.kinematics.kernels.conftest import ROBOTS, assert_close, random_q
from tests.kinematics.robots import robot, robot_mappings

IDS = [name for name, _ in ROBOTS]


def generic_fk(r: Robot, q: np.ndarray, ee: int) -> np.ndarray:
    """The reference: the chain's steps multiplied out in numpy."""
    return fk(r.model.chain(ee), q[..., list(r.model.joints(ee))])


def test_examples_cover_d_joints_and_trees() -> None:
    kinds = {k for _, r in ROBOTS for b in range(len(r.end_effectors))
             for k in r.model.chain(b).kinds}
    assert kinds == {"R", "D"}
    assert any(len(r.end_effectors) > 1 for _, r in ROBOTS)


@pytest.mark.parametrize(("name", "r"), ROBOTS, ids=IDS)
def test_fkine_equals_generic(name: str, r: Robot, kernels: backend.Kernels) -> None:
    q = random_q(r, 200, seed=1)
    for ee in range(len(r.end_effectors)):
        expected = generic_fk(r, q, ee)
        assert_close(api.fkine(r.model, q, ee), expected)
        for i in (0, 57, 199):
            assert_close(api.fkine(r.model, q[i], ee), expected[i])


@pytest.mark.parametrize(("name", "r"), ROBOTS, ids=IDS)
def test_jacob0_equals_generic(name: str, r: Robot, kernels: backend.Kernels) -> None:
    q = random_q(r, 200, seed=2)
    for ee in range(len(r.end_effectors)):
        expected = generic_jacob0(r.model, q, ee)
        assert_close(api.jacob0(r.model, q, ee), expected)
        for i in (0, 101):
            assert_close(api.jacob0(r.model, q[i], ee), expected[i])


@pytest.mark.parametrize(("name", "r"), ROBOTS[:3], ids=IDS[:3])
def test_threads_give_the_same_bits_as_one_core(name: str, r: Robot, kernels: backend.Kernels,
                                               monkeypatch: pytest.MonkeyPatch) -> None:
    q = random_q(r, 3000, seed=3)
    monkeypatch.setattr(backend, "PARALLEL_MIN", 1000)
    monkeypatch.setenv("ACDM_THREADS", "1")
    one = api.fkine(r.model, q, 0), api.jacob0(r.model, q, 0)
    monkeypatch.setenv("ACDM_THREADS", "3")
    three = api.fkine(r.model, q, 0), api.jacob0(r.model, q, 0)
    for a, b in zip(one, three, strict=True):
        np.testing.assert_array_equal(a, b)
    assert_close(three[0], generic_fk(r, q, 0))


def test_large_batch_is_shared_by_threads(kernels: backend.Kernels) -> None:
    _, r = ROBOTS[0]
    q = random_q(r, backend.PARALLEL_MIN + 3, seed=4)
    assert_close(api.fkine(r.model, q, 0), generic_fk(r, q, 0))
    bad = q.copy()
    bad[-1, 0] = np.nan  # in the last chunk
    with pytest.raises(ModelError, match=rf"q\[{len(q) - 1}, 0\] is nan"):
        api.fkine(r.model, bad, 0)


@settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(data=robot_mappings(), seed=st.integers(0, 2**32 - 1))
def test_random_robots(data: dict[str, object], seed: int) -> None:
    r = robot(data)  # type: ignore[arg-type]
    q = random_q(r, 20, seed=seed)
    assert_close(r.fkine(q), generic_fk(r, q, 0))
    assert_close(r.jacob0(q), generic_jacob0(r.model, q, 0))
    backend.select("numpy")
    try:
        assert_close(r.fkine(q), generic_fk(r, q, 0))
        assert_close(r.jacob0(q[0]), generic_jacob0(r.model, q[0], 0))
    finally:
        backend.select("auto")
