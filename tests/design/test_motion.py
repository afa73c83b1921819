"""Paths in the task: motions checked by inverse dynamics; cycle time and energy."""

from __future__ import annotations

import numpy as np
import pytest

from acdm.design.enumerate import candidate_from_key, enumerate_candidates
from acdm.design.evaluate import Problem, build_robot, evaluate, evaluate_many
from acdm.design.task import load_task
from acdm.dynamics.bodies import Payload
from acdm.errors import FileError
from tests.design.helpers import SEARCH_TASK, search_problem


def _task(**paths: object) -> dict[str, object]:
    spec = dict(SEARCH_TASK)
    spec["targets"] = [{"name": "a", "xyz": [300, 0, 300]}, {"name": "b", "xyz": [0, 250, 350]}]
    spec["paths"] = [{"through": ["a", "b", "a"], **paths}]
    spec["objectives"] = ["cycle_time", "energy", "mass"]
    return spec


def test_fastest_paths_give_cycle_time_and_energy() -> None:
    inv, _ = search_problem()
    task = load_task(_task())
    problem = Problem.of(inv, task)
    records = evaluate_many(problem, list(enumerate_candidates(inv)))
    ok = [e for e in records if e.feasible]
    assert ok and all(e.cycle_time and e.cycle_time > 0 and e.energy and e.energy > 0
                      for e in ok)
    e = ok[0]
    robot = build_robot(inv, candidate_from_key(e.key))
    Q = np.array(e.solutions)
    legs = [robot.jtraj(Q[0], Q[1]), robot.jtraj(Q[1], Q[0])]
    # the fastest legs within the speed ratings (no torque stretch here: checked below)
    assert e.cycle_time == pytest.approx(sum(t.duration for t in legs), rel=1e-9)
    work = 0.0
    for t in legs:  # joint power from the inverse dynamics, integrated (trapezoids)
        tau = robot.rne(t.q, t.qd, t.qdd, payload=Payload(1.0))
        power = np.abs(np.sum(tau * t.qd, axis=1))
        work += float(np.sum((power[1:] + power[:-1]) * np.diff(t.t)) / 2)
        assert np.all(np.abs(tau) <= 0.9 * np.array(
            [lim.rated_effort for lim in robot.limits]) * (1 + 1e-9))
    assert e.energy == pytest.approx(work, rel=1e-6)
    assert evaluate(problem, candidate_from_key(e.key, e.index)).energy == pytest.approx(
        e.energy, rel=1e-9)


def test_a_path_too_fast_for_the_ratings_is_rejected() -> None:
    inv, _ = search_problem()
    task = load_task(_task(duration=0.05))
    records = evaluate_many(Problem.of(inv, task), list(enumerate_candidates(inv)))
    motion = [e for e in records if e.stage == "motion"]
    assert motion and not any(e.feasible for e in records)
    assert "speed" in motion[0].reason or "torque" in motion[0].reason


def test_path_keys_are_checked() -> None:
    spec = _task()
    spec["paths"] = [{"through": ["a", "nowhere"]}]
    with pytest.raises(FileError, match="not a target"):
        load_task(spec)
    spec = _task()
    del spec["paths"]
    with pytest.raises(FileError, match="need paths"):
        load_task(spec)
