"""What a solver uses: evaluate a candidate (robot built once; base pose and trajectory
vary) and goal poses as IK acceptance tests."""

from __future__ import annotations

import numpy as np

from acdm.tasks import model as m
from acdm.tasks.judge import evaluate
from acdm.tasks.reader import read_task
from acdm.tasks.solution import Trajectory
from tests.tasks.conftest import DATA, robot_for

ARM = ("1", "21", "4", "22", "5", "23", "101")


def test_evaluate_a_candidate_and_accept_an_ik_solution() -> None:
    task = read_task(DATA / "acdm" / "base.json")
    robot = robot_for(ARM)
    goal = task.goals[0]
    assert isinstance(goal, m.At)
    base = task.base_placement()
    assert base is not None
    B = base.pose.matrix()
    qa = np.array([0.3, 0.6, 0.2, 1.0, -0.4, 0.5])
    # the goal pose is an IK acceptance test in the world frame
    assert goal.pose.accepts(B @ robot.fkine(qa))
    assert not goal.pose.accepts(B @ robot.fkine(-qa))
    t = np.arange(3) * 0.5
    q = np.array([qa * 0, qa / 2, qa])
    good = evaluate(task, robot, B, Trajectory.of(t, q, goal2time={"1": 1.0}), "cyc")
    assert good.valid and good.cost == 1.0 and good.achieved == ("1",)
    moved = B.copy()
    moved[0, 3] += 0.3  # base and goal (r_sph ≤ 0.1 m) both missed
    bad = evaluate(task, robot, moved, Trajectory.of(t, q, goal2time={"1": 1.0}), "cyc")
    assert not bad.valid
    assert {f.kind for f in bad.failures} == {"base_placement", "goal"}
    assert bad.to_json()["failures"][0].keys() == {"kind", "goal", "t"}


def test_a_gap_in_a_followed_path_misses_the_goal() -> None:
    # Timor 1.1.1 cannot judge this (a TypeError in its torques), so it is not frozen:
    # the motion of the frozen valid traj_1 solution with a 24 cm gap
    from acdm.tasks.solution import read_solution

    task = read_task(DATA / "simple" / "traj_1.json")
    sol = read_solution(DATA / "solutions" / "traj_valid.json")
    _, q, dq, ddq = sol.trajectory.arrays()
    keep = np.r_[0:120, 200:q.shape[0]]
    tk = np.arange(keep.shape[0]) * 0.01
    robot = robot_for(sol.assembly.module_order)
    whole = evaluate(task, robot, np.array(sol.base_pose), sol.trajectory, "qDist")
    assert whole.valid and whole.achieved == ("1",)
    gap = Trajectory.of(tk, q[keep], dq[keep], ddq[keep], goal2time={"1": float(tk[-1])})
    verdict = evaluate(task, robot, np.array(sol.base_pose), gap, "qDist")
    assert not verdict.valid and verdict.achieved == ()
    assert [(f.kind, f.goal) for f in verdict.failures] == [("goal", "1")]
