"""Names kept for export and fixed frames in robot files (acdm.description.names)."""

from __future__ import annotations

import re

import pytest

import acdm
from acdm.errors import ModelError, RobotFileError
from acdm.io.robot_file import load_description

ROBOT = """name: t
units: {length: mm}
expression: "R1 · R2 · L3"
modules:
  R1: {type: Type1}
  R2: {type: Type1}
  L3: {type: Link100}
"""
NAMES = re.compile(r'<(link|joint) name="([^"]*)"')


def test_names_and_frames_are_used_by_the_exports() -> None:
    text = ROBOT + """names:
  R1: {joint: joint_a1, link: link_1}
  R2: {joint: joint_a2}
frames:
  flange: {parent: L3, joint: l3-flange, xyz: [0, 0, 100]}
  tool0: {parent: flange, joint: flange-tool0, rpy: [0, pi/2, 0]}
"""
    robot = acdm.load(text)
    found = NAMES.findall(robot.to_urdf())
    links = [n for k, n in found if k == "link"]
    joints = [n for k, n in found if k == "joint"]
    assert links == ["base_link", "link_1", "R2_link", "L3_link", "flange", "tool0", "tool"]
    assert joints == ["joint_a1", "joint_a2", "L3", "l3-flange", "flange-tool0", "tool_joint"]
    assert '<joint name="joint_a1" type="hinge"' in robot.to_mjcf()
    assert '<body name="tool0"' in robot.to_mjcf()
    flange = robot.description.frames[0]
    assert [float(v) for v in flange.pose.xyz] == [0.0, 0.0, 100.0]  # robot units (mm)
    assert 'xyz="0 0 0.1"' in robot.to_urdf()  # written in metres


def test_names_change_no_kinematics() -> None:
    plain = acdm.load(ROBOT)
    named = acdm.load(ROBOT + "names: {R1: {joint: a, link: b}}\n")
    assert plain.fkine([0.3, -0.2]).tolist() == named.fkine([0.3, -0.2]).tolist()
    assert named.joint_names == ("R1", "R2")


@pytest.mark.parametrize(("extra", "key", "message"), [
    ("names: {R9: {joint: a}}", "names.R9", "not an instance of the expression"),
    ("names: {R1: {joint: a}, R2: {joint: a}}", "names.R2.joint",
     "joint name 'a' is used twice"),
    ("names: {R1: {link: x}}\nframes: {x: {parent: L3, joint: j}}", "frames.x",
     "link name 'x' is used twice"),
    ("names: {R1: {link: ''}}", "names.R1.link", "printable text"),
    ("frames: {f: {parent: R7, joint: j}}", "frames.f.parent",
     "neither an instance nor an earlier frame"),
    ("names: {R1: {joint: a, limb: b}}", "names.R1.limb", "unknown key .limb."),
])
def test_bad_names_are_clear_errors_with_their_key(extra: str, key: str, message: str) -> None:
    with pytest.raises(RobotFileError, match=message) as info:
        load_description(ROBOT + extra + "\n")
    assert ".".join(str(k) for k in info.value.key_path) == key
    assert info.value.line is not None


def test_a_kept_name_that_meets_a_derived_one_is_refused_on_export() -> None:
    robot = acdm.load(ROBOT + "names: {R1: {link: R2_link}}\n")
    with pytest.raises(ModelError, match="two links of the export would be called 'R2_link'"):
        robot.to_urdf()
