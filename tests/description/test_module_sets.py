"""Robots of module sets as descriptions: one term per module, joins of connectors."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import acdm
from acdm.errors import RobotFileError
from tests import sets

ROOT = Path(__file__).resolve().parents[2]
IMPROV = str(sets.IMPROV)
PRIMITIVES = sets.PRIMITIVES


def improv(expression: str, modules: dict[str, Any], **more: Any) -> acdm.Robot:
    robot = acdm.load({"name": "x", "catalogs": [IMPROV], "expression": expression,
                       "modules": modules, **more})
    assert isinstance(robot, acdm.Robot)
    return robot


def refused(expression: str, modules: dict[str, Any], **more: Any) -> RobotFileError:
    with pytest.raises(RobotFileError) as info:
        improv(expression, modules, **more)
    return info.value


def test_a_module_with_two_joints_is_one_generic_term() -> None:
    robot = improv("L1 · N2", {"L1": {"type": "base"}, "N2": {"type": "PB22"}})
    assert robot.dof == 2 and robot.joint_names == ("N2.1", "N2.2")
    assert [i.dof for i in robot.instances] == [0, 2]
    assert [lim.name for lim in robot.limits] == ["N2.1", "N2.2"]
    assert len(robot.dh_table().rows) == 2
    # printed and read back like any term
    assert acdm.parse(str(robot.expression)) == robot.expression
    err = refused("L1 · R2", {"L1": {"type": "base"}, "R2": {"type": "PB22"}})
    assert "write it as a generic term, N2" in err.message and "N2.1, N2.2" in err.message
    assert err.key_path == ("modules", "R2", "type")
    err = refused("L1 · N2", {"L1": {"type": "base"}, "N2": {"type": "PB22", "kind": "R"}})
    assert err.key_path == ("modules", "N2", "kind")
    err = refused("L1 · N2", {"L1": {"type": "base"},
                              "N2": {"type": "PB22", "dh": {"d": 100}}})
    assert err.key_path == ("modules", "N2", "dh")
    err = refused("L1 · (N2 x N3)", {"L1": {"type": "base"}, "N2": {"type": "PB22"},
                                     "N3": {"type": "PB21"}})
    assert "cannot be an operand of '×'" in err.message
    err = refused("L1 · N2_4", {"L1": {"type": "base"}, "N2": {"type": "PB22"}})
    assert "has no surface 4" in err.message


def test_connectors_must_fit() -> None:
    # L11 ends in an end-effector connector ("eef"): nothing of IMPROV mounts on it.
    err = refused("L1 · L2 · N3", {"L1": {"type": "base"}, "L2": {"type": "L11"},
                                   "N3": {"type": "PB21"}})
    assert err.key_path == ("expression",)
    assert "'101_distal_connector' (male, type eef, size 1)" in err.message
    assert "'21_proximal_connector' (female, type schunk, size 1)" in err.message
    assert "types differ" in err.message
    # The base connector is the robot's: a base cannot follow a module.
    err = refused("L1 · L2", {"L1": {"type": "base"}, "L2": {"type": "base"}})
    assert "types differ (schunk and base)" in err.message
    # Each branch of a tree is checked on its carrier's connector too.
    err = refused("L1 · N2 · (L3 + L4 · N5)", {"L1": {"type": "base"}, "N2": {"type": "PB21"},
                                              "L3": {"type": "L11"}, "L4": {"type": "L11"},
                                              "N5": {"type": "PB23"}})
    assert "L4 cannot carry N5" in err.message


def test_genders_must_be_opposite(tmp_path: Path) -> None:
    data = json.loads(PRIMITIVES.read_text())
    for module in data["modules"]:  # every I link's in and out both male
        if module["header"]["name"].startswith("I shaped"):
            for c in module["bodies"][0]["connectors"]:
                c["gender"] = "m"
    path = tmp_path / "modules.json"
    path.write_text(json.dumps(data))
    with pytest.raises(RobotFileError) as info:
        acdm.load({"name": "x", "catalogs": [str(path)], "expression": "L1 · R2 · L3",
                   "modules": {"L1": {"type": "Base"}, "R2": {"type": "Revolute Joint"},
                               "L3": {"type": "I shaped link 0.08-0.08-15"}}})
    assert "R2 cannot carry L3" in info.value.message and "genders" in info.value.message


def test_closed_chains_of_multi_joint_modules_are_refused() -> None:
    err = refused("L1 · (N2 · L3 + N4 · L5) · L6",
                  {"L1": {"type": "base"}, "N2": {"type": "PB21"}, "L3": {"type": "L4"},
                   "N4": {"type": "PB21"}, "L5": {"type": "L4"}, "L6": {"type": "L4"}})
    assert "closed chains of such modules are not supported" in err.message


def test_dynamics_see_every_body() -> None:
    """The PowerBall's mass sits on its middle body (after joint 1), not at its mount:
    turning joint 1 moves the centre of mass, and gravity torques follow the bodies."""
    robot = improv("L1 · N2 · L3", {"L1": {"type": "base"}, "N2": {"type": "PB21"},
                                    "L3": {"type": "L4"}}, units={"length": "m"})
    names = [b.name for b in robot.bodies.bodies]
    assert names == ["N2:21_body_2", "L3:6"]
    g = robot.gravload(np.array([0.0, 1.0]))
    # joint 2 (horizontal when joint 1 is 0) carries L4 and the body's offset mass
    assert abs(g[1]) > 0 and abs(g[0]) < 1e-12
