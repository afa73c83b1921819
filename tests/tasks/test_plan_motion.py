"""A motion through a task's goals (acdm.tasks.plan_motion): the goals in the order an
``allGoalsFulfilledInOrder`` constraint asks, a pause held exactly, every goal claimed
at a sample time, at rest at every ``at`` and ``reach`` goal."""

from __future__ import annotations

import re
from dataclasses import replace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from acdm.tasks import model as m
from acdm.tasks.plan_motion import GoalPlanner, PlannedMotion, PlanningFailed, goal_sequence
from acdm.tasks.reader import read_task
from tests.tasks.conftest import ARM, DATA, robot_for

GOALS = read_task(DATA / "acdm" / "goals.json")


@pytest.fixture(scope="module")
def planned() -> PlannedMotion:
    """acdm/goals (at, reach, pause, follow, at, returnTo, follow; the first three in
    order) planned once at the nominal base."""
    return GoalPlanner(GOALS, robot_for(ARM), np.eye(4), seed=1).plan()


def _ordered(order: tuple[str, ...]) -> m.Task:
    others = tuple(c for c in GOALS.constraints if not isinstance(c, m.GoalOrder))
    return replace(GOALS, constraints=(*others, m.GoalOrder(order)))


@settings(max_examples=100, deadline=None)
@given(st.permutations([g.id for g in GOALS.goals]), st.integers(0, len(GOALS.goals)))
def test_goal_sequence_honours_the_order(ids: list[str], listed: int) -> None:
    order = tuple(ids[:listed])
    sequence = [g.id for g in goal_sequence(_ordered(order))]
    file_order = [g.id for g in GOALS.goals]
    assert sorted(sequence) == sorted(file_order)
    assert [gid for gid in sequence if gid in order] == list(order)
    for index, gid in enumerate(file_order):  # goals not listed keep their place
        if gid not in order:
            assert sequence[index] == gid


def test_goal_sequence_without_an_order_is_the_file_order() -> None:
    task = replace(GOALS, constraints=tuple(c for c in GOALS.constraints
                                            if not isinstance(c, m.GoalOrder)))
    assert goal_sequence(task) == list(GOALS.goals)


def test_the_goals_are_done_in_sequence(planned: PlannedMotion) -> None:
    by_time = sorted(planned.goal2time, key=lambda gid: planned.goal2time[gid])
    assert by_time == [g.id for g in goal_sequence(GOALS)]
    assert len(set(planned.goal2time.values())) == len(planned.goal2time)


def _index(planned: PlannedMotion, goal: str) -> int:
    hits = np.flatnonzero(planned.t == planned.goal2time[goal])
    assert hits.shape == (1,), f"goal {goal} at {planned.goal2time[goal]}: not one sample"
    return int(hits[0])


def test_every_goal_is_claimed_at_a_sample_time(planned: PlannedMotion) -> None:
    assert set(planned.goal2time) == {g.id for g in GOALS.goals}
    for goal in planned.goal2time:
        _index(planned, goal)
    dt = GOALS.header.time_step
    assert np.allclose(np.diff(planned.t), dt, rtol=0, atol=1e-12)
    assert planned.q.shape == planned.dq.shape == planned.ddq.shape == (len(planned.t), 6)


def test_a_pause_holds_still_for_its_duration(planned: PlannedMotion) -> None:
    pauses = [g for g in GOALS.goals if isinstance(g, m.Pause)]
    assert pauses
    for goal in pauses:
        end = _index(planned, goal.id)
        begin = int(np.flatnonzero(planned.t <= planned.t[end] - goal.duration + 1e-9)[-1])
        assert (end - begin) * GOALS.header.time_step >= goal.duration - 1e-9
        held = slice(begin, end + 1)
        assert np.all(planned.q[held] == planned.q[end])
        assert np.all(planned.dq[held] == 0.0) and np.all(planned.ddq[held] == 0.0)


def test_the_motion_rests_at_every_at_and_reach_goal(planned: PlannedMotion) -> None:
    robot = robot_for(ARM)
    targets = [g for g in GOALS.goals if isinstance(g, m.At | m.Reach)]
    assert {type(g) for g in targets} == {m.At, m.Reach}
    for goal in targets:
        i = _index(planned, goal.id)
        assert np.all(np.abs(planned.dq[i]) <= 1e-12), (goal.id, planned.dq[i])
        assert goal.pose.accepts(robot.fkine(planned.q[i], check_limits="ignore"))


def test_the_motion_moves(planned: PlannedMotion) -> None:
    """Between the goals the arm travels (the goals lie apart): no trivial plan."""
    assert float(np.max(np.ptp(planned.q, axis=0))) > 0.1
    assert float(np.max(np.abs(planned.dq))) > 0.0


def test_an_unreachable_goal_fails_naming_it() -> None:
    task = read_task(DATA / "simple" / "PTP_1.json")  # beyond this arm, as placed
    with pytest.raises(PlanningFailed, match=r"^goal 1: "):
        GoalPlanner(task, robot_for(ARM), np.eye(4), seed=0).plan()


@pytest.mark.parametrize("name", ["acdm/goals", "simple/PTP_3"])
def test_a_motion_too_heavy_to_time_fails_naming_its_goals(name: str) -> None:
    """Gravity 30 times Earth's: no timing keeps the torques (the reason names the
    goals whose segments were being timed: in PTP_3 the last run of reach goals)."""
    task = read_task(DATA / f"{name}.json")
    heavy = replace(task, header=replace(task.header, gravity=(0.0, 0.0, -300.0)))
    with pytest.raises(PlanningFailed) as info:
        GoalPlanner(heavy, robot_for(ARM), np.eye(4), seed=1).plan()
    named = re.match(r"goals? ([^:]+): ", str(info.value))
    assert named, info.value
    assert set(named.group(1).split(", ")) <= {g.id for g in task.goals}
    assert "torque" in str(info.value)
