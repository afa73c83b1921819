"""The reach check over every IK solution (acdm.design.branches): a target that only a
non-first solution reaches inside the workspace box is now feasible, on both
evaluation paths; the numeric chain's solutions are the robot's."""

from __future__ import annotations

import dataclasses
import functools
from typing import Any

import numpy as np
import pytest

from acdm.design.branches import chain_solutions, held, robot_solutions
from acdm.design.enumerate import enumerate_candidates
from acdm.design.evaluate import Problem, build_robot, evaluate, evaluate_many
from acdm.design.inventory import load_inventory
from acdm.design.numeric import numeric_kit
from acdm.design.task import load_task
from acdm.errors import AcdmError
from tests.design.helpers import SEARCH_INVENTORY


def _points(robot: Any, q: np.ndarray) -> np.ndarray:
    """What the workspace box holds: the base, every module's output frame, the tool."""
    return np.vstack([robot.fkine_all(q)[:, :3, 3], robot.fkine(q)[None, :3, 3]])


@functools.cache
def _setting() -> tuple[Any, Any, dict[str, Any], np.ndarray]:
    """A 3R candidate, a position target, and a box that holds one of the target's
    other solutions but not the solution the numeric IK returns (found by search)."""
    inv = load_inventory(SEARCH_INVENTORY)
    kit = numeric_kit(inv)
    assert kit is not None
    rng = np.random.default_rng(4)
    for c in enumerate_candidates(inv):
        robot = build_robot(inv, c)
        for _ in range(4):
            q = rng.uniform(robot.qlim[0] * 0.8, robot.qlim[1] * 0.8)
            p = robot.fkine(q)[:3, 3]
            task = {"name": "one point", "targets": [{"name": "p", "xyz": p.tolist()}],
                    "ik": {"restarts": 3, "attempts": 1}}
            first = evaluate(Problem.of(inv, load_task(task)), c)
            if not first.feasible:
                continue
            x = np.array(first.solutions[0])
            target = load_task(task).targets[0]
            found = robot_solutions(robot, target, x)
            if found is None:
                break  # this chain has no closed form: the next candidate
            rest, complete = found
            assert complete
            for alt in rest:
                lo = _points(robot, alt).min(axis=0) - 1.0
                hi = _points(robot, alt).max(axis=0) + 1.0
                pts = _points(robot, x)
                if np.any(pts < lo - 5.0) or np.any(pts > hi + 5.0):
                    task["workspace"] = {"min": lo.tolist(), "max": hi.tolist()}
                    return inv, c, task, alt
    raise AssertionError("no candidate with a second solution apart from the first")


def test_a_target_reached_only_by_another_solution_is_feasible() -> None:
    inv, c, task, _ = _setting()
    on = load_task(dict(task))
    off = dataclasses.replace(on, ik=dataclasses.replace(on.ik, every_solution=False))
    before = evaluate(Problem.of(inv, off), c)
    assert not before.feasible and before.stage == "workspace"  # the first solution only
    for record in (evaluate(Problem.of(inv, on), c), evaluate_many(Problem.of(inv, on),
                                                                   [c])[0]):
        assert record.feasible and record.stage == "ok"
        q = np.array(record.solutions[0])
        robot = build_robot(inv, c)
        assert np.linalg.norm(robot.fkine(q)[:3, 3] - on.targets[0].pose[:3, 3]) <= 0.5
        box = on.workspace
        assert box is not None
        pts = _points(robot, q)
        assert np.all(pts >= np.array(box[0]) - 1e-6) and np.all(pts <= np.array(box[1])
                                                                   + 1e-6)
    assert evaluate_many(Problem.of(inv, off), [c])[0].stage == "workspace"


def test_every_solution_fails_says_so() -> None:
    inv, c, task, _ = _setting()
    # a box that holds the base only: no solution fits
    task = {**task, "workspace": {"min": [-1.0, -1.0, -1.0], "max": [1.0, 1.0, 1.0]}}
    r = evaluate(Problem.of(inv, load_task(task)), c)
    fast = evaluate_many(Problem.of(inv, load_task(task)), [c])[0]
    assert r.stage == fast.stage == "workspace"
    assert "other IK solutions" in r.reason and r.reason == fast.reason


def test_chain_solutions_are_the_robot_solutions() -> None:
    inv = load_inventory(SEARCH_INVENTORY)
    kit = numeric_kit(inv)
    assert kit is not None
    rng = np.random.default_rng(2)
    compared, nones = 0, 0
    for c in enumerate_candidates(inv):
        chain = kit.chain(c)
        q = rng.uniform(chain.lower * 0.8, chain.upper * 0.8)
        target = load_task({"targets": [{"xyz": chain.tool(chain.moved_frames(q[None]))[
            0, :3, 3].tolist()}]}).targets[0]
        a = chain_solutions(chain, target, q)
        if a is None and nones >= 3:
            continue
        robot = build_robot(inv, c)
        b = robot_solutions(robot, target, q)
        assert (a is None) == (b is None)
        if a is None or b is None:
            nones += 1
            continue
        assert a[1] and b[1] and a[0].shape == b[0].shape
        for x in a[0]:  # the same set (rows of equal distance to q may swap places)
            assert np.min(np.max(np.abs(b[0] - x), axis=1)) <= 1e-9
        for x in a[0]:
            assert np.linalg.norm(robot.fkine(x)[:3, 3] - target.pose[:3, 3]) <= 1e-9 * 1e3
        compared += 1
        if compared == 5:
            break
    assert compared == 5 and nones == 3


def test_the_task_option_and_the_held_joints() -> None:
    base = {"targets": [{"xyz": [300, 0, 300]}]}
    assert load_task(base).ik.every_solution is True
    assert load_task({**base, "ik": {"every_solution": False}}).ik.every_solution is False
    with pytest.raises(AcdmError, match="every_solution"):
        load_task({**base, "ik": {"every_solution": "no"}})
    lo, hi = -np.ones(6), np.ones(6)
    x = np.array([0.1, 0.2, 0.3, 0.4, 0.5, 0.6])
    assert held("position", x, lo, hi) == {3: 0.4, 4: 0.5, 5: 0.6}
    assert held("pose", x, lo, hi) == {}
    assert held("position", x, lo, np.full(6, 0.45)) is None  # a held joint out of range


def test_readme_example_arms_saved_by_another_arm_branch() -> None:
    """On the README example (6R arms, position targets: a continuum of solutions), two
    candidates rejected on their first solution (the box at 'right low', a torque at
    'front') are feasible on another arm branch of the same wrist, on both paths."""
    import itertools

    inv = load_inventory("examples/design-inventory.yaml")
    on = load_task("examples/design-task.yaml")
    off = dataclasses.replace(on, ik=dataclasses.replace(on.ik, every_solution=False))
    candidates = list(itertools.islice(enumerate_candidates(inv), 402))
    for k, stage in ((205, "workspace"), (401, "torque")):
        c = candidates[k]
        assert evaluate_many(Problem.of(inv, off), [c])[0].stage == stage
        fast = evaluate_many(Problem.of(inv, on), [c])[0]
        robot = evaluate(Problem.of(inv, on), c)
        assert fast.feasible and robot.feasible and fast.identical(robot)
        built = build_robot(inv, c)
        for q, target in zip(fast.solutions, on.targets, strict=True):
            err = np.linalg.norm(built.fkine(np.array(q))[:3, 3] - target.pose[:3, 3])
            assert err <= target.tol_position
