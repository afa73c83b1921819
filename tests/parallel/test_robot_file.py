"""Robot-file keys of closed chains: branches, actuated, platform_home; their errors."""

from __future__ import annotations

import math

import numpy as np
import pytest
import yaml

import acdm
from acdm.errors import ModelError, NotSupportedError, RobotFileError
from acdm.io.robot_file import load_description
from acdm.robot import Robot
from acdm.robots.closed import ParallelRobot
from tests.parallel.helpers import EXAMPLES, make, raw

RPR = """name: t
expression: "(R1 · D2 · R3 + R4 · D5 · R6) · L7"
actuated: [D2, D5]
branches:
  R1: {base: {xyz: [0, 0, 0]}}
  R4: {base: {xyz: [100, 0, 0]}}
modules:
  R1: {dh: {}}
  D2: {dh: {alpha: -pi/2}}
  R3: {dh: {alpha: pi/2}}
  R4: {dh: {}}
  D5: {dh: {alpha: -pi/2}}
  R6: {dh: {alpha: pi/2}}
  L7: {dh: {}}
"""


def _error(text: str) -> RobotFileError:
    with pytest.raises(RobotFileError) as info:
        load_description(text)
    return info.value


def test_load_returns_a_parallel_robot_only_for_closed_chains() -> None:
    assert isinstance(acdm.load(EXAMPLES / "five-bar.yaml"), ParallelRobot)
    assert isinstance(acdm.load(EXAMPLES / "torso-two-arms.yaml"), Robot)
    d = load_description(RPR)
    assert d.actuated == ("D2", "D5") and [b.name for b in d.branches] == ["R1", "R4"]


def test_branch_that_is_not_a_leg_is_located() -> None:
    err = _error(RPR.replace("  R4: {base: {xyz: [100, 0, 0]}}", "  R5: {base: 2}"))
    assert err.key_path == ("branches", "R5") and err.line == 6
    assert "legs (by first instance): R1, R4" in err.message


def test_closed_chain_keys_need_a_closed_sum() -> None:
    legs = "R1 · D2 · R3 + R4 · D5 · R6"
    tree = RPR.replace(f'"({legs}) · L7"', f'"L7 · ({legs})"')
    err = _error(tree)
    assert err.key_path == ("branches",) and "closes no loops" in err.message


@pytest.mark.parametrize(("old", "new", "key", "words"), [
    ("actuated: [D2, D5]", "actuated: [D2, L7]", ("actuated", 1), "a link"),
    ("actuated: [D2, D5]", "actuated: [D2, D9]", ("actuated", 1), "not an instance"),
    ("actuated: [D2, D5]", "actuated: [D2, D2]", ("actuated", 1), "listed twice"),
    ("  R1: {base: {xyz: [0, 0, 0]}}", "  R1: {base: 2}", ("branches", "R1", "base"),
     "robot's base"),
    ("  R1: {base: {xyz: [0, 0, 0]}}", "  R1: {platform: 1}", ("branches", "R1", "platform"),
     "no catalog geometry"),
    ("  R1: {base: {xyz: [0, 0, 0]}}", "  R1: {base: {xyz: [0, 0]}}",
     ("branches", "R1", "base", "xyz"), "at least 3"),
    ("  R1: {base: {xyz: [0, 0, 0]}}", "  R1: {base: x}", ("branches", "R1", "base"),
     "a surface code (an integer) or an anchor pose"),
    ("  R1: {base: {xyz: [0, 0, 0]}}", "  R1: {bse: {xyz: [0, 0, 0]}}", ("branches", "R1", "bse"),
     "unknown key 'bse'"),
])
def test_invalid_closed_chain_keys(old: str, new: str, key: tuple[object, ...],
                                   words: str) -> None:
    err = _error(RPR.replace(old, new))
    assert err.key_path[:len(key)] == key, err
    assert words in str(err)
    assert err.line is not None


def test_surface_codes_on_catalog_carrier_and_platform() -> None:
    data = {"name": "t", "expression": "R1 · L2 · (R3 · D4 · R5 + R6 · D7 · R8) · L9",
            "branches": {"R3": {"base": 3, "platform": 2}, "R6": {"base": 5}},
            "modules": {"R1": {"type": "Type1"}, "L2": {"type": "Link100"},
                        "L9": {"type": "Link100"},
                        **{n: {"dh": {}} for n in ("R3", "R5", "R6", "R8")},
                        "D4": {"dh": {"alpha": "-pi/2"}}, "D7": {"dh": {"alpha": "-pi/2"}}}}
    r = make(data)
    leg = r.model.legs[0]
    surface = r.description.instance("L9").module_type.surface(2).as_matrix()  # type: ignore[union-attr]
    flip = np.diag([1.0, -1.0, -1.0, 1.0])
    assert np.allclose(leg.anchor_matrix, surface @ flip, atol=1e-12)
    data["branches"] = {"R3": {"base": 9}}
    with pytest.raises(RobotFileError, match="no surface 9"):
        load_description(data)
    data["branches"] = {"R3": {"base": 3}}
    data["attach"] = {"R3": 3}
    with pytest.raises(RobotFileError, match="twice"):
        load_description(data)
    data["attach"] = {"R3": 4}
    del data["branches"]
    assert dict(load_description(data).attachments) == {"R3": 4}


def test_platform_surfaces_need_a_link_platform() -> None:
    data = {"name": "t", "expression": "(R1 · D2 + R3 · D4) · R5",
            "branches": {"R1": {"platform": 2}},
            "modules": {"R1": {"dh": {}}, "D2": {"dh": {}}, "R3": {"dh": {}}, "D4": {"dh": {}},
                        "R5": {"type": "Type3"}}}
    with pytest.raises(RobotFileError, match="is a joint"):
        load_description(data)


def test_a_sum_right_after_a_sum_says_why() -> None:
    data = {"name": "t", "expression": "(R1 + R2) · (R4 + R5) · L6",
            "modules": {n: {"dh": {}} for n in ("R1", "R2", "R4", "R5", "L6")}}
    r = make(data)
    with pytest.raises(NotSupportedError, match="platform module to end on"):
        r.model  # noqa: B018
    data["actuated"] = ["R1"]
    with pytest.raises(RobotFileError, match="platform module to end on") as info:
        load_description(data)
    assert info.value.key_path == ("expression",)


def test_keys_of_nested_and_stacked_sums() -> None:
    data = {"name": "t", "expression": "(R1 · L2 · (R3 · L4 + R5 · L6) + R7 · L8) · L9 · "
                                       "(R10 · L11 + R12 · L13) · L14",
            "actuated": ["R1"],
            "branches": {"R3": {"base": {"xyz": [0, 10, 0]}, "platform": {"xyz": [0, 10, 0]}},
                         "R10": {"platform": {"xyz": [5, 0, 0]}}},
            "platform_home": {"L9": {"xyz": [0, 0, 100]}},
            "modules": {n: {"dh": {}} for n in ("R1", "L2", "R3", "L4", "R5", "L6", "R7", "L8",
                                                "L9", "R10", "L11", "R12", "L13", "L14")}}
    d = load_description(data)
    assert dict(d.platform_homes)["L9"].xyz[2] == 100
    bad = {**data, "branches": {"R1": {"platform": {"xyz": [0, 0, 0]}}}}
    with pytest.raises(RobotFileError, match="ends in a sum") as info:
        load_description(bad)
    assert info.value.key_path == ("branches", "R1", "platform")
    with pytest.raises(RobotFileError, match="not a platform") as info:
        load_description({**data, "platform_home": {"L8": {"xyz": [0, 0, 0]}}})
    assert info.value.key_path == ("platform_home", "L8")


def test_kinematics_needs_actuators_and_shapes() -> None:
    r = make({"name": "t", "expression": "(R1 · D2 · R3 + R4 · D5 · R6) · L7",
              "modules": {n: {"dh": {}} for n in ("R1", "D2", "R3", "R4", "D5", "R6", "L7")}})
    assert r.mobility().grubler.mobility == 6 - 6
    with pytest.raises(ModelError, match="actuated"):
        r.fkine([1.0])
    five = make(raw("five-bar"))
    with pytest.raises(ModelError, match="2 finite numbers"):
        five.fkine([1.0, 2.0, 3.0])
    with pytest.raises(ModelError, match="4×4"):
        five.ikine(np.eye(3))
    with pytest.raises(ModelError, match="does not close the loops"):
        five.mobility(np.zeros(5))
    assert math.isfinite(five.fkine([1.2, 1.9], seeds=0).residual)


@pytest.mark.parametrize(("binding", "key", "words"), [
    ({"dh": {}, "range": [2, 1]}, ("modules", "R1", "range"), "above the upper limit"),
    ({"dh": {}, "cone": "30 deg"}, ("modules", "R1", "cone"), "does not start a universal"),
    ({"dh": {}, "cone": {"angle": 0}}, ("modules", "R1", "cone"), "half-angle"),
])
def test_invalid_joint_limits_are_located(binding: dict[str, object], key: tuple[str, ...],
                                          words: str) -> None:
    data = yaml.safe_load(RPR)
    data["modules"]["R1"] = binding
    with pytest.raises(RobotFileError, match=words) as info:
        load_description(data)
    assert info.value.key_path[:len(key)] == key
    link = yaml.safe_load(RPR)
    link["modules"]["L7"] = {"dh": {}, "range": [0, 1]}
    with pytest.raises(RobotFileError, match="only joints"):
        load_description(link)


@pytest.mark.parametrize("name", ["delta-parallelograms", "stacked-3rpr", "arm-parallel-wrist"])
def test_robot_files_with_the_new_keys_round_trip(name: str) -> None:
    from acdm.io.robot_writer import robot_mapping

    d = load_description(EXAMPLES / f"{name}.yaml")
    again = load_description(robot_mapping(d))
    for field in ("expression", "instances", "branches", "actuated", "platform_home",
                  "platform_homes", "tool"):
        assert getattr(again, field) == getattr(d, field), field
