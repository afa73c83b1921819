"""The one dispatch and the shared robot contract (acdm.robots)."""

from __future__ import annotations

import pickle
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

import acdm
from acdm.errors import NotSupportedError
from acdm.io.robot_file import load_description
from acdm.kinematics.transforms import is_rotation
from acdm.robots import ParallelRobot, Robot, RobotBase

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
ROBOT_FILES = sorted(p for p in EXAMPLES.glob("*.yaml")
                     if "expression:" in p.read_text(encoding="utf-8"))


def _home_q(robot: RobotBase) -> np.ndarray:
    if isinstance(robot, ParallelRobot):
        return robot.home().q
    return np.zeros(len(robot.joint_names))


@pytest.mark.parametrize("path", ROBOT_FILES, ids=lambda p: p.stem)
def test_every_example_keeps_the_shared_contract(path: Path) -> None:
    robot = acdm.load(path)
    assert isinstance(robot, RobotBase)
    closed = isinstance(robot, ParallelRobot)
    assert robot.kind == ("closed chain" if closed else
                          "serial" if len(robot.end_effectors) == 1 else "tree")
    assert robot.name == robot.description.name and robot.units == robot.description.units
    assert len(robot.limits) == len(robot.joint_names) == robot.qlim.shape[1]
    frames = robot.fkine_all(_home_q(robot))
    assert frames.shape == (len(robot.instances) + 1, 4, 4)
    assert all(is_rotation(F[:3, :3], 1e-9) for F in frames)
    assert ET.fromstring(robot.to_mjcf()).tag == "mujoco"
    if closed:
        with pytest.raises(NotSupportedError, match="URDF holds kinematic trees only"):
            robot.to_urdf()
    else:
        assert ET.fromstring(robot.to_urdf()).tag == "robot"
    again = pickle.loads(pickle.dumps(robot))
    assert type(again) is type(robot) and again.description == robot.description


def test_the_dispatch_decides_once_and_the_classes_refuse_the_other_kind() -> None:
    closed = load_description(EXAMPLES / "five-bar.yaml")
    serial = load_description(EXAMPLES / "paper-6dof.yaml")
    assert type(acdm.load(EXAMPLES / "five-bar.yaml")) is ParallelRobot
    assert type(acdm.load(EXAMPLES / "paper-6dof.yaml")) is Robot
    with pytest.raises(NotSupportedError, match=r"is a closed chain .*ParallelRobot"):
        Robot(closed)
    with pytest.raises(NotSupportedError, match=r"closes no loop .*returns a Robot"):
        ParallelRobot(serial)


def test_the_old_import_paths_still_work() -> None:
    from acdm.fast import backend
    from acdm.kinematics.kernels import backend as kernels_backend
    from acdm.robot import Robot as OldRobot

    assert OldRobot is Robot and backend is kernels_backend
    assert acdm.Robot is Robot and acdm.ParallelRobot is ParallelRobot
