"""Evaluation of one candidate: honest success, and a reason for every rejection."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from acdm.design.enumerate import candidate_from_key
from acdm.design.evaluate import Problem, build_robot, evaluate
from acdm.design.inventory import load_inventory
from acdm.design.task import load_task
from acdm.dynamics.bodies import Payload

INVENTORY = {"modules": {"Type1": 2, "Type2": 2, "Type3": 2}, "dof": 6,
             "tool": {"xyz": [0, 0, 50]}}
#: An anthropomorphic arm from the paper's modules (shoulder and elbow on side faces).
ARM = ("R1_2 * R2_4 * R3_4 * R4_2 * R5_4 * R6_1 | "
       "R1=Type1 R2=Type1 R3=Type2 R4=Type2 R5=Type3 R6=Type3")
WEAK = ("R1_2 * R2_4 * R3_4 * R4_2 * R5_4 * R6_1 | "
        "R1=Type3 R2=Type3 R3=Type2 R4=Type2 R5=Type1 R6=Type1")


def _problem(**task: Any) -> Problem:
    # points the arm reaches (forward kinematics of the arm at two poses), and a pose
    spec = {"targets": [{"xyz": [593.0, -194.4, 4.0]}, {"xyz": [508.7, -609.1, 331.2]},
                        {"xyz": [250, 200, 200], "rpy": ["pi", 0, 0]}],
            "payload": {"mass": 2}, "torque_margin": 0.1, "ik": {"restarts": 10}}
    spec.update(task)
    return Problem.of(load_inventory(INVENTORY), load_task(spec))


def test_feasible_candidate_is_checked_honestly() -> None:
    problem = _problem()
    e = evaluate(problem, candidate_from_key(ARM, 3))
    assert e.feasible and e.stage == "ok" and e.reason == ""
    assert e.index == 3 and e.modules == 6 and e.dof == 6
    assert e.mass == pytest.approx(2 * 13.0 + 2 * 8.5 + 2 * 5.5)
    robot = build_robot(problem.inventory, candidate_from_key(ARM))
    Q = np.array(e.solutions)
    for target, q in zip(problem.task.targets, Q, strict=True):
        T = robot.fkine(q)
        assert np.linalg.norm(T[:3, 3] - target.pose[:3, 3]) <= target.tol_position
        if not target.position_only:
            assert np.allclose(T[:3, :3], target.pose[:3, :3], atol=2 * target.tol_rotation)
        assert np.all(q >= robot.qlim[0]) and np.all(q <= robot.qlim[1])
    tau = robot.gravload(Q, payload=Payload(2.0))
    rated = np.array([lim.rated_effort for lim in robot.limits])
    ratio = np.abs(tau) / rated
    assert ratio.max() <= 0.9 + 1e-9
    assert e.torque_margin == pytest.approx(1 - ratio.max(), abs=1e-9)
    assert e.manipulability == pytest.approx(float(np.min(robot.manipulability(Q))), rel=1e-9)
    assert e.objective("mass") == e.mass and e.objective("modules") == 6.0


def test_evaluation_is_deterministic() -> None:
    problem = _problem()
    a = evaluate(problem, candidate_from_key(ARM))
    b = evaluate(problem, candidate_from_key(ARM))
    assert a.identical(b) and a.seconds > 0


def test_out_of_reach() -> None:
    e = evaluate(_problem(targets=[{"xyz": [5000, 0, 0], "name": "far"}]),
                 candidate_from_key(ARM))
    assert not e.feasible and e.stage == "reach"
    assert "far" in e.reason and "reach bound" in e.reason
    assert e.manipulability is None and e.solutions == ()


def test_not_reached_by_ik() -> None:
    """Inside the reach sphere but not reachable: a point on the base axis below the
    first joint's reach of the shoulder, with the tool pointing up."""
    e = evaluate(_problem(targets=[{"xyz": [0, 0, 60], "rpy": [0, 0, 0]}]),
                 candidate_from_key(ARM))
    assert not e.feasible and e.stage == "ik" and "not reached" in e.reason


def test_torque_rejection_names_the_joint() -> None:
    # 100 kg at 650 mm from the base axis: about 500 N·m on the shoulder (Type3, rated
    # 100 N·m) in every configuration that reaches the point, whichever the IK finds
    # (with 20 kg it depended on the solution found: some hold it)
    e = evaluate(_problem(payload={"mass": 100}, targets=[{"xyz": [650, 0, 500]}]),
                 candidate_from_key(WEAK))
    assert not e.feasible and e.stage == "torque"
    assert "joint R2" in e.reason or "joint R1" in e.reason or "joint R3" in e.reason
    assert "margin" in e.reason and "N·m" in e.reason


def test_margin_makes_the_difference() -> None:
    strict = evaluate(_problem(torque_margin=0.99), candidate_from_key(ARM))
    assert not strict.feasible and strict.stage == "torque" and "99%" in strict.reason


def test_workspace_box() -> None:
    e = evaluate(_problem(workspace={"min": [-100, -100, 0], "max": [100, 100, 2000]}),
                 candidate_from_key(ARM))
    assert not e.feasible and e.stage == "workspace"
    assert "outside the workspace box" in e.reason


def test_model_error_is_a_rejection() -> None:
    e = evaluate(_problem(), candidate_from_key("R1_9 * R2_1 | R1=Type1 R2=Type1"))
    assert not e.feasible and e.stage == "model" and "surface 9" in e.reason
