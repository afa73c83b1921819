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


def test_the_collision_example_keeps_the_best_design_on_another_solution(
        tmp_path: Path) -> None:
    """Ignoring collisions, the best arm reaches a target in a pose that collides; with
    ``collision_free`` every other IK solution is tried (the closed forms and, for this
    two-intersecting arm, IK-Geo's search), so the same arm stays the best on a solution
    that is free; with the first solution only (``every_solution: false``) that arm is
    rejected for the collision and another arm is the best."""
    inv = load_inventory(EXAMPLES / "design-collision-inventory.yaml")
    task = load_task(EXAMPLES / "design-collision-task.yaml")
    assert task.collision_free and {o.name for o in task.obstacles} >= {"floor", "feeder"}
    assert task.ik.every_solution
    ignoring = dataclasses.replace(task, collision_free=False, obstacles=())
    free = _search(inv, ignoring, tmp_path / "ignoring.db")
    real = _search(inv, task, tmp_path / "real.db")
    first = dataclasses.replace(task, ik=dataclasses.replace(task.ik, every_solution=False))
    firsts = _search(inv, first, tmp_path / "first.db")
    best_ignoring = rank(free, task.objectives)[0][1]
    best_real = rank(real, task.objectives)[0][1]
    assert best_ignoring.key == best_real.key
    a = build_robot(inv, candidate_from_key(best_ignoring.key))
    hits = [i for i, q in enumerate(best_ignoring.solutions)
            if a.in_collision(np.array(q), obstacles=task.obstacles)]
    assert hits  # the solutions found ignoring collisions collide at some target
    assert not any(a.in_collision(np.array(q), obstacles=task.obstacles)
                   for q in best_real.solutions)
    for i in hits:  # another solution of the same target
        assert np.abs(np.array(best_real.solutions[i])
                      - np.array(best_ignoring.solutions[i])).max() > 1e-3
    # the first solution only: the collision rejects that arm and another is the best
    by_first = {e.key: e for e in firsts}
    rejected = by_first[best_ignoring.key]
    assert rejected.stage == "collision"
    assert "touches" in rejected.reason or "hits" in rejected.reason
    best_first = rank(firsts, first.objectives)[0][1]
    assert best_first.key != best_ignoring.key
    b = build_robot(inv, candidate_from_key(best_first.key))
    assert not any(b.in_collision(np.array(q), obstacles=task.obstacles)
                   for q in best_first.solutions)
    feasible = [e for e in real if e.feasible]
    assert len(feasible) >= sum(e.feasible for e in firsts) and all(
        not build_robot(inv, candidate_from_key(e.key)).in_collision(
            np.array(e.solutions), obstacles=task.obstacles).any() for e in feasible)
    # the robot path gives the same records
    by_key = {e.key: e for e in real}
    problem = Problem.of(inv, task)
    for e in [best_real, *feasible[:2]]:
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
