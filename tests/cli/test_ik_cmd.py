"""``acdm ik``: solves, prints q in rad and deg, exit 1 on failure, 2 on bad input."""

from __future__ import annotations

import json

import numpy as np
import pytest

from acdm.io.robot_file import load_description
from acdm.robot import Robot
from tests.cli.conftest import EXAMPLES, run_cli

PAPER = str(EXAMPLES / "paper-6dof.yaml")


def _robot(name: str = "paper-6dof") -> Robot:
    return Robot(load_description(EXAMPLES / f"{name}.yaml"))


def test_home_pose_from_the_paper() -> None:
    result = run_cli("ik", PAPER, "--xyz", "0 -111 1394", "--rpy", "0 0 0", "--format", "json")
    assert result.code == 0, result.err
    data = json.loads(result.out)
    assert data["success"] and data["reason"] == "converged"
    T = _robot().fkine(data["q"])
    np.testing.assert_allclose(T[:3, 3], [0, -111, 1394], atol=1e-6)
    np.testing.assert_allclose(T[:3, :3], np.eye(3), atol=1e-6)
    np.testing.assert_allclose(data["q_deg"], np.degrees(data["q"]))
    assert data["err_pos"] <= 1e-6 and data["err_rot_rad"] <= 1e-6


def test_text_output_lists_joints_in_rad_and_deg() -> None:
    q = [0.3, -0.5, 0.8, 1.1, -0.7, 2.0]
    T = _robot().fkine(q)
    matrix = " ".join(repr(float(v)) for v in T.ravel())
    result = run_cli("ik", PAPER, "--matrix", matrix, "--q0", "0.25 -0.45 0.75 1 -0.6 2.1")
    assert result.code == 0, result.err
    assert result.out.startswith("IK solved")
    for name in ("R1", "R6"):
        assert name in result.out
    assert "°" in result.out and "err_pos" in result.out and "iterations" in result.out


def test_quaternion_degrees_mask_seed_restarts() -> None:
    q = np.array([0.1, 0.2, 0.3, 0.4, 0.5, 0.6])
    T = _robot().fkine(q)
    xyz = " ".join(repr(float(v)) for v in T[:3, 3])
    result = run_cli("ik", PAPER, "--xyz", xyz, "--quat", "0 0 0 1", "--quat-order", "xyzw",
                     "--mask", "1 1 1 0 0 0", "--seed", "3", "--restarts", "5",
                     "--q0", "5 10 15 20 25 30", "--deg", "--format", "json")
    assert result.code == 0, result.err
    data = json.loads(result.out)
    assert data["mask"] == [1, 1, 1, 0, 0, 0]
    np.testing.assert_allclose(np.array(data["pose"])[:3, 3], T[:3, 3], atol=1e-6)


def test_position_alone_means_position_only() -> None:
    result = run_cli("ik", PAPER, "--xyz", "300 200 900", "--format", "json")
    assert result.code == 0, result.err
    assert json.loads(result.out)["mask"] == [1, 1, 1, 0, 0, 0]


def test_tree_needs_and_takes_an_end_effector() -> None:
    robot = _robot("torso-two-arms")
    T = robot.fkine(np.full(7, 0.3), "R7")
    xyz = " ".join(repr(float(v)) for v in T[:3, 3])
    tree = str(EXAMPLES / "torso-two-arms.yaml")
    assert run_cli("ik", tree, "--xyz", xyz).code == 2
    result = run_cli("ik", tree, "--xyz", xyz, "--ee", "R7", "--format", "json")
    assert result.code == 0, result.err
    assert json.loads(result.out)["end_effector"] == "R7"


@pytest.mark.parametrize("pose", [["--xyz", "3000 0 0", "--rpy", "0 0 0"],
                                  ["--xyz", "0 0 -1200", "--rpy", "0 0 0"]])
def test_unreachable_is_exit_1(pose: list[str]) -> None:
    result = run_cli("ik", PAPER, *pose, "--restarts", "2", "--format", "json")
    assert result.code == 1
    data = json.loads(result.out)
    assert not data["success"] and data["reason"]
    text = run_cli("ik", PAPER, *pose, "--restarts", "2")
    assert text.code == 1 and text.out.startswith("IK FAILED")


@pytest.mark.parametrize("args", [
    ["--xyz", "0 -111"],
    ["--xyz", "0 -111 abc", "--rpy", "0 0 0"],
    ["--xyz", "0 0 0", "--rpy", "0 0 0", "--quat", "1 0 0 0"],
    ["--rpy", "0 0 0"],
    ["--xyz", "0 0 0", "--quat", "0 0 0 0"],
    ["--xyz", "0 0 0", "--quat-order", "zyx"],
    ["--matrix", "2 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1"],
    ["--xyz", "0 0 0", "--mask", "1 1 1"],
    ["--xyz", "0 0 0", "--mask", "1 1 1 1 1 1"],
    ["--xyz", "0 0 0", "--q0", "0 0"],
    ["--xyz", "0 0 0", "--tol", "1 2 3"],
    ["--xyz", "0 0 0", "--tol", "-1"],
    ["--xyz", "0 0 0", "--restarts", "-1"],
    ["--xyz", "0 0 0", "--seed", "x"],
])
def test_bad_input_is_exit_2(args: list[str]) -> None:
    result = run_cli("ik", PAPER, *args)
    assert result.code == 2, (result.out, result.err)
    assert "Traceback" not in result.err and result.err


def test_missing_file_is_exit_2() -> None:
    assert run_cli("ik", "no-such-robot.yaml", "--xyz", "0 0 0").code == 2
