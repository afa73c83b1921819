"""``collision_free``: the example whose best collision-free design differs from its best
design when collisions are ignored; records checked against the robot's collision
checks; the task keys."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from acdm.design.enumerate import candidate_from_key
from acdm.design.evaluate import Problem, build_robot, evaluate, evaluate_many
from acdm.design.inventory import load_inventory
from acdm.design.pareto import rank
from acdm.design.runner import run_search
from acdm.design.store import Store
from acdm.design.task import load_task
from acdm.errors import FileError

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def _search(inv, task, db):  # type: ignore[no-untyped-def]
    run_search(inv, task, db, single_process=True)
    with Store(db, readonly=True) as s:
        return s.results()


def test_the_collision_example_changes_the_best_design(tmp_path: Path) -> None:
    inv = load_inventory(EXAMPLES / "design-collision-inventory.yaml")
    task = load_task(EXAMPLES / "design-collision-task.yaml")
    assert task.collision_free and {o.name for o in task.obstacles} >= {"floor", "feeder"}
    ignoring = dataclasses.replace(task, collision_free=False, obstacles=())
    free = _search(inv, ignoring, tmp_path / "ignoring.db")
    real = _search(inv, task, tmp_path / "real.db")
    best_ignoring = rank(free, task.objectives)[0][1]
    best_real = rank(real, task.objectives)[0][1]
    assert best_ignoring.key != best_real.key
    by_key = {e.key: e for e in real}
    assert by_key[best_ignoring.key].stage == "collision"
    assert "touches" in by_key[best_ignoring.key].reason or "hits" in \
        by_key[best_ignoring.key].reason
    # the robot's own checks: the collision-free best is free at every target, the other
    # collides at one of the solutions it had without the check
    a = build_robot(inv, candidate_from_key(best_ignoring.key))
    b = build_robot(inv, candidate_from_key(best_real.key))
    assert not any(b.in_collision(np.array(q), obstacles=task.obstacles)
                   for q in best_real.solutions)
    assert any(a.in_collision(np.array(q), obstacles=task.obstacles)
               for q in best_ignoring.solutions)
    feasible = [e for e in real if e.feasible]
    assert feasible and all(
        not build_robot(inv, candidate_from_key(e.key)).in_collision(
            np.array(e.solutions), obstacles=task.obstacles).any() for e in feasible)
    # the robot path gives the same records
    problem = Problem.of(inv, task)
    for e in [best_ignoring, best_real]:
        c = candidate_from_key(e.key, by_key[e.key].index)
        fast, slow = evaluate_many(problem, [c])[0], evaluate(problem, c)
        assert fast.stage == slow.stage and fast.solutions == slow.solutions


def test_obstacles_need_collision_free() -> None:
    with pytest.raises(FileError, match="collision_free"):
        load_task({"targets": [{"xyz": [300, 0, 300]}],
                   "obstacles": [{"shape": "sphere", "radius": 10}]})
    task = load_task({"targets": [{"xyz": [300, 0, 300]}], "collision_free": True,
                      "units": {"length": "m"},
                      "obstacles": [{"shape": "sphere", "radius": 0.1,
                                     "pose": {"xyz": [0, 0, 1]}}]})
    mm = task.in_unit("mm")
    assert mm.obstacles[0].shape.dims == pytest.approx((100.0,))
    plain = load_task({"targets": [{"xyz": [300, 0, 300]}], "units": {"length": "m"}})
    assert plain.digest != task.digest
