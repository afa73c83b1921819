"""Batches: results, worker processes, fallbacks, per-target starts."""

from __future__ import annotations

import numpy as np
import pytest

import acdm.ik.batch as batch_module
from acdm.ik.result import IKBatchResult, IKResult
from tests.kinematics.test_jacobian import load, sample_q


@pytest.fixture(scope="module")
def robot():  # type: ignore[no-untyped-def]
    return load("paper-6dof")


def test_two_workers_give_the_same_answers_as_one(robot) -> None:  # type: ignore[no-untyped-def]
    n = batch_module.PARALLEL_MIN + 50
    T = robot.fkine(sample_q(robot, n, 1))
    serial = robot.ikine_batch(T, workers=1)
    parallel = robot.ikine_batch(T, workers=2)
    np.testing.assert_array_equal(serial.q, parallel.q)
    np.testing.assert_array_equal(serial.iterations, parallel.iterations)
    assert serial.reasons == parallel.reasons and serial.success.all()


def test_small_batches_stay_in_this_process(monkeypatch, robot) -> None:  # type: ignore[no-untyped-def]
    def boom(*args, **kwargs):  # type: ignore[no-untyped-def]
        raise AssertionError("no pool for a small batch")

    monkeypatch.setattr(batch_module, "ProcessPoolExecutor", boom)
    res = robot.ikine_batch(robot.fkine(sample_q(robot, 5, 2)), workers=2)
    assert res.success.all()


def test_no_processes_falls_back_to_serial(monkeypatch, robot) -> None:  # type: ignore[no-untyped-def]
    def refuse(*args, **kwargs):  # type: ignore[no-untyped-def]
        raise PermissionError("no processes here")

    monkeypatch.setattr(batch_module, "ProcessPoolExecutor", refuse)
    n = batch_module.PARALLEL_MIN
    res = robot.ikine_batch(robot.fkine(sample_q(robot, n, 3)), workers=2)
    assert len(res) == n and res.success_rate >= 0.99


def test_result_container(robot) -> None:  # type: ignore[no-untyped-def]
    T = robot.fkine(sample_q(robot, 4, 4))
    res = robot.ikine_batch(T)
    assert isinstance(res, IKBatchResult) and len(res) == 4
    items = list(res)
    assert all(isinstance(r, IKResult) for r in items)
    assert [r.success for r in items] == res.success.tolist()
    np.testing.assert_array_equal(items[2].q, res.q[2])
    assert res.q.shape == (4, 6) and res.iterations.dtype.kind == "i"


def test_per_target_start_points(robot) -> None:  # type: ignore[no-untyped-def]
    q = sample_q(robot, 6, 5)
    res = robot.ikine_batch(robot.fkine(q), q0=q)
    assert res.success.all() and np.all(res.iterations == 0)
    np.testing.assert_array_equal(res.q, q)


def test_empty_batch(robot) -> None:  # type: ignore[no-untyped-def]
    res = robot.ikine_batch(np.zeros((0, 4, 4)))
    assert len(res) == 0 and res.success_rate == 0.0
