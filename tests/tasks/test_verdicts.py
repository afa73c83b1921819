"""acdm's verdict equals Timor 1.1.1's on every frozen case (tests/data/cobra/verdicts.json,
made by tools/make_cobra_verdicts.py): validity, the cost (to 1e-9 relative), which
constraints fail and which goals are missed."""

from __future__ import annotations

import math
from functools import cache
from typing import Any

import pytest

from acdm.robots.serial import Robot
from acdm.tasks.assembly import build_robot, load_module_set
from acdm.tasks.judge import Verdict, judge
from acdm.tasks.reader import read_task
from acdm.tasks.solution import Assembly, read_solution
from tests.tasks.conftest import DATA, IMPROV, verdicts

#: Relative tolerance on costs (energies, effort: sums of torques from two RNE
#: implementations; times, distances and counts agree exactly).
COST_RTOL = 1e-9

#: Timor's constraint class → the failure kinds acdm reports for it.
KINDS = {"JointLimits": {"q", "dq", "ddq", "tau"}, "SelfCollisionFree": {"self_collision"},
         "CollisionFree": {"collision"}, "EndEffector": {"end_effector"},
         "BasePlacement": {"base_placement"}, "GoalOrderConstraint": {"goal_order"}}


@cache
def _robot(assembly: Assembly) -> Robot:
    return build_robot(assembly, load_module_set(IMPROV))


def _verdict(case: dict[str, Any]) -> Verdict:
    task = read_task(DATA / case["task"])
    solution = read_solution(DATA / case["solution"])
    return judge(task, solution, _robot(solution.assembly))


def test_the_set_covers_every_breakage() -> None:
    cases = verdicts()
    failed = {c for case in cases for c in case["failed_constraints"]}
    assert failed >= {"AllGoalsFulfilled", "JointLimits", "SelfCollisionFree",
                      "CollisionFree", "BasePlacement", "GoalOrderConstraint", "EndEffector"}
    assert {p for case in cases for p in case["joint_parts"]} >= {"q", "dq", "tau"}
    assert sum(case["valid"] for case in cases) >= 8
    assert {c["task"] for c in cases} >= {f"simple/{n}.json" for n in ("Empty", "PTP_1",
                                                                         "PTP_3")}


@pytest.mark.parametrize("case", verdicts(), ids=lambda c: c["case"])
def test_verdict_equals_timor(case: dict[str, Any]) -> None:
    v = _verdict(case)
    assert v.valid == case["valid"]
    assert v.valid == (not v.failures)
    assert math.isclose(v.cost, case["cost"], rel_tol=COST_RTOL, abs_tol=1e-12)
    task_level = [f for f in v.failures if f.goal is None]
    kinds = {f.kind for f in task_level}
    expected = set().union(*(KINDS[c] for c in case["failed_constraints"]
                             if c != "AllGoalsFulfilled"))
    if "JointLimits" in case["failed_constraints"]:
        assert kinds & KINDS["JointLimits"] == set(case["joint_parts"])
        expected = (expected - KINDS["JointLimits"]) | set(case["joint_parts"])
    assert kinds == expected
    goals = {f.goal for f in v.failures if f.goal is not None}
    if "AllGoalsFulfilled" in case["failed_constraints"]:
        assert goals == set(case["failed_goals"])
    else:
        assert not goals
    assert set(v.achieved).isdisjoint(case["failed_goals"])
    assert all(f.t is None or f.t >= 0 for f in v.failures)
