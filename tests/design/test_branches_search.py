"""The reach check over every IK solution on chains of a search family
(acdm.design.branches with IK-Geo's 1D search): a pose target whose numeric solution
fails the workspace box, but another exact solution fits, is rejected with
``every_solution: false`` and feasible with it, on both evaluation paths; the numeric
chain's search solutions are the robot's; a chain with a continuum of solutions at
every pose (rank deficient everywhere) gets none."""

from __future__ import annotations

import dataclasses
import functools
import itertools
from typing import Any

import numpy as np
from scipy.spatial.transform import Rotation

from acdm.design.branches import _chain_plan, chain_solutions, robot_solutions
from acdm.design.enumerate import enumerate_candidates
from acdm.design.evaluate import Problem, build_robot, evaluate, evaluate_many
from acdm.design.inventory import load_inventory
from acdm.design.numeric import numeric_kit
from acdm.design.task import load_task
from acdm.ik.closed.every import CLOSED_FAMILIES, SEARCH_FAMILIES
from acdm.ik.closed.reduce import screws_of_kernel
from acdm.ik.closed.search_families import isolated

INVENTORY = "examples/design-inventory.yaml"


def _points(robot: Any, q: np.ndarray) -> np.ndarray:
    """What the workspace box holds: the base, every module's output frame, the tool."""
    return np.vstack([robot.fkine_all(q)[:, :3, 3], robot.fkine(q)[None, :3, 3]])


def _pose_task(T: np.ndarray) -> dict[str, Any]:
    rpy = Rotation.from_matrix(T[:3, :3]).as_euler("xyz").tolist()  # Rz·Ry·Rx
    return {"name": "one pose", "units": {"length": "mm", "angle": "rad"},
            "targets": [{"name": "p", "xyz": T[:3, 3].tolist(), "rpy": rpy}],
            "ik": {"restarts": 3, "attempts": 1}}


@functools.cache
def _setting() -> tuple[Any, Any, dict[str, Any], np.ndarray, np.ndarray]:
    """A 6R candidate of a search family, a pose target, the numeric solution ``x``
    and a box that holds another exact solution of the target but not ``x``."""
    inv = load_inventory(INVENTORY)
    kit = numeric_kit(inv)
    assert kit is not None
    rng = np.random.default_rng(5)
    for c in itertools.islice(enumerate_candidates(inv), 2000):
        chain = kit.chain(c)
        if chain.dof != 6:
            continue
        p = _chain_plan(chain, "pose", {})
        if p is None or p.method != "search":
            continue
        robot = build_robot(inv, c)
        for _ in range(3):
            q = rng.uniform(-np.pi, np.pi, 6)
            task = _pose_task(robot.fkine(q))
            first = evaluate(Problem.of(inv, load_task(task)), c)
            if not first.feasible:
                continue
            x = np.array(first.solutions[0])  # passed at once: the first numeric one
            found = chain_solutions(chain, load_task(task).targets[0], x)
            assert found is not None
            for alt in found[0]:
                lo = _points(robot, alt).min(axis=0) - 1.0
                hi = _points(robot, alt).max(axis=0) + 1.0
                pts = _points(robot, x)
                if np.any(pts < lo - 5.0) or np.any(pts > hi + 5.0):
                    task["workspace"] = {"min": lo.tolist(), "max": hi.tolist()}
                    return inv, c, task, x, alt
    raise AssertionError("no search-family candidate with a second solution apart")


def test_a_pose_reached_only_by_another_search_solution_is_feasible() -> None:
    inv, c, task, x, _ = _setting()
    robot = build_robot(inv, c)
    family = robot.ik_structure().family
    assert family in SEARCH_FAMILIES and family not in CLOSED_FAMILIES
    on = load_task(dict(task))
    off = dataclasses.replace(on, ik=dataclasses.replace(on.ik, every_solution=False))
    for before in (evaluate(Problem.of(inv, off), c), evaluate_many(Problem.of(inv, off),
                                                                    [c])[0]):
        assert not before.feasible and before.stage == "workspace"  # x alone: outside
    T = on.targets[0].pose
    box = on.workspace
    assert box is not None
    for record in (evaluate(Problem.of(inv, on), c), evaluate_many(Problem.of(inv, on),
                                                                   [c])[0]):
        assert record.feasible and record.stage == "ok"
        q = np.array(record.solutions[0])
        assert np.max(np.abs(q - x)) > 1e-3  # not the numeric solution: another one
        F = robot.fkine(q)
        assert np.linalg.norm(F[:3, 3] - T[:3, 3]) <= 1e-9 * 1e4  # exact: 1e-9 × reach
        assert np.max(np.abs(F[:3, :3] - T[:3, :3])) <= 1e-8
        pts = _points(robot, q)
        assert np.all(pts >= np.array(box[0]) - 1e-6)
        assert np.all(pts <= np.array(box[1]) + 1e-6)


def test_chain_search_solutions_are_the_robot_solutions() -> None:
    inv, c, task, x, alt = _setting()
    chain = numeric_kit(inv).chain(c)  # type: ignore[union-attr]
    target = load_task(task).targets[0]
    robot = build_robot(inv, c)
    a, b = chain_solutions(chain, target, x), robot_solutions(robot, target, x)
    assert a is not None and b is not None
    assert not a[1] and not b[1]  # a search never settles a target
    assert a[0].shape == b[0].shape and len(a[0]) >= 1
    assert np.min(np.max(np.abs(a[0] - alt), axis=1)) == 0.0
    for y in a[0]:  # the same set (rows of equal distance to x may swap places)
        assert np.min(np.max(np.abs(b[0] - y), axis=1)) <= 1e-7
        assert np.linalg.norm(robot.fkine(y)[:3, 3] - target.pose[:3, 3]) <= 1e-9 * 1e4


def test_a_rank_deficient_search_chain_gets_no_search() -> None:
    """Many two-parallel candidates of the README example have axes in three
    directions only: a continuum of solutions at every pose. They get no search (it
    finds nothing there and can take seconds)."""
    inv = load_inventory(INVENTORY)
    kit = numeric_kit(inv)
    assert kit is not None
    c = next(itertools.islice(enumerate_candidates(inv), 12, None))
    chain = kit.chain(c)
    robot = build_robot(inv, c)
    assert robot.ik_structure().family == "two parallel"
    assert not isolated(screws_of_kernel(chain.consts, chain.kinds))
    J = robot.jacob0(np.random.default_rng(0).uniform(-3, 3, 6))
    assert np.linalg.matrix_rank(J, tol=1e-6 * np.abs(J).max()) < 6
    x = np.random.default_rng(1).uniform(-3, 3, 6)
    target = load_task(_pose_task(robot.fkine(x))).targets[0]
    assert chain_solutions(chain, target, x) is None
    assert robot_solutions(robot, target, x) is None


def test_every_solution_of_a_rank_deficient_search_chain_is_numeric() -> None:
    """``ikine_all`` on such a chain: the numeric solves (a sample of the continuum,
    never flagged exact), each within the numeric tolerance, not an empty search."""
    inv = load_inventory(INVENTORY)
    c = next(itertools.islice(enumerate_candidates(inv), 12, None))
    robot = build_robot(inv, c)
    assert robot.ik_structure().family == "two parallel"
    x = np.random.default_rng(1).uniform(-3, 3, 6)
    T = robot.fkine(x)
    s = robot.ikine_all(T, x)
    assert s.method == "numeric" and len(s) >= 1 and not s.exact.any()
    reach = robot.ik_context.branch(None).length_scale
    for q in s.q:
        F = robot.fkine(q)
        assert np.linalg.norm(F[:3, 3] - T[:3, 3]) <= 1e-6 * reach
        assert np.abs(F[:3, :3] - T[:3, :3]).max() <= 1e-5
