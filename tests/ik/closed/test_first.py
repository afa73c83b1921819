"""``Robot.ikine`` tries the closed form first (acdm.ik.closed.first): the answer is the
solution of ``ikine_all`` nearest to ``q0`` inside the ranges, the same with the
compiled and the numpy kernels; the numeric solver answers what the closed form
cannot (no closed form, an unreachable target, bad arguments keep their errors)."""

from __future__ import annotations

import numpy as np
import pytest

from acdm.errors import ModelError
from acdm.ik.closed.every import ikine_all
from acdm.ik.closed.first import closed_first
from tests.ik.arms import arms
from tests.ik.closed.test_compiled import kernels

PI = np.pi


@pytest.mark.parametrize("name", ["ur5-like", "kuka-like", "abb-like"])
def test_ikine_is_the_nearest_in_range_solution(name: str) -> None:
    arm = arms()[name]
    robot = arm.robot  # its own ranges (±2π: 64 whole-turn variants of a set)
    lo, hi = robot.qlim
    rng = np.random.default_rng(7)
    for _ in range(10):
        q = rng.uniform(np.maximum(lo, -PI), np.minimum(hi, PI))
        q0 = np.clip(q + rng.normal(0, 1.5, 6), lo, hi)
        T = robot.fkine(q)
        answers = []
        for backend in ("numba", "numpy"):
            with kernels(backend):
                r = robot.ikine(T, q0)
            assert r.success and r.iterations == 0 and r.reason == "converged"
            assert np.all((r.q >= lo) & (r.q <= hi))
            F = robot.fkine(r.q)
            assert np.linalg.norm(F[:3, 3] - T[:3, 3]) <= 1e-6
            answers.append(r.q)
        assert np.allclose(answers[0], answers[1], atol=1e-9)
        every = ikine_all(robot.ik_context, T, q0)  # every variant inside the ranges
        nearest = every.q[0]
        assert np.linalg.norm(answers[0] - q0) == pytest.approx(
            np.linalg.norm(nearest - q0), abs=1e-9)


def test_the_numeric_solver_answers_the_rest() -> None:
    arm = arms()["ur5-like"]
    robot = arm.robot
    T = robot.fkine(np.full(6, 0.4))
    far = T.copy()
    far[:3, 3] *= 50.0  # unreachable: no closed-form answer, the numeric failure
    assert closed_first(robot.ik_context, far, None, 1e-6, 1e-6, None) is None
    r = robot.ikine(far)
    assert not r.success and r.reason != "converged"
    paper = arms()["paper-pi"].robot  # two parallel: no closed form here
    assert closed_first(paper.ik_context, paper.fkine(np.full(6, 0.2)), None, 1e-6, 1e-6,
                        None) is None
    assert paper.ikine(paper.fkine(np.full(6, 0.2))).iterations > 0
    with pytest.raises(ModelError):
        robot.ikine(T, q0=np.zeros(5))  # the numeric path's error, as before
    with pytest.raises(ModelError):
        robot.ikine(T, tol=-1.0)
    assert robot.ikine(T.tolist(), q0=[0.4] * 6).iterations == 0  # lists are converted
