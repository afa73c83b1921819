"""Which fixed links of a URDF are frames (acdm.io.urdf_frames)."""

from __future__ import annotations

import pytest

from acdm.io.urdf_frames import frame_joints
from acdm.io.urdf_read import read_urdf

LIMIT = '<limit lower="-1" upper="1" effort="1" velocity="1"/>'
MASS = '<inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1"/></inertial>'
BOX = '<visual><geometry><box size="0.1 0.1 0.1"/></geometry></visual>'


def _urdf(links: dict[str, str], joints: list[tuple[str, str, str, str]]) -> str:
    body = "".join(f'<link name="{n}">{inner}</link>' for n, inner in links.items())
    for name, kind, parent, child in joints:
        body += (f'<joint name="{name}" type="{kind}"><parent link="{parent}"/>'
                 f'<child link="{child}"/>{LIMIT if kind != "fixed" else ""}</joint>')
    return f'<robot name="t">{body}</robot>'


def _frames(text: str) -> list[str]:
    return [j.child for j in frame_joints(read_urdf("t.urdf", text=text))[0]]


def test_ros_industrial_base_and_tool_frames() -> None:
    text = _urdf({"base_link": MASS, "base": "", "link_1": MASS, "flange": "", "tool0": ""},
                 [("b", "fixed", "base_link", "base"), ("a1", "revolute", "base_link", "link_1"),
                  ("f", "fixed", "link_1", "flange"), ("t", "fixed", "link_1", "tool0")])
    assert _frames(text) == ["base", "flange"]


def test_a_single_plain_child_stays_the_end_and_a_chain_of_frames_goes_whole() -> None:
    text = _urdf({"a": MASS, "b": MASS, "flange": "", "tool0": "", "marker": "", "dot": ""},
                 [("j", "revolute", "a", "b"), ("f", "fixed", "b", "flange"),
                  ("t", "fixed", "flange", "tool0"), ("m", "fixed", "a", "marker"),
                  ("d", "fixed", "marker", "dot")])
    assert _frames(text) == ["marker", "dot"]  # flange -> tool0 is the chain's end


@pytest.mark.parametrize("inner", [MASS, BOX])
def test_links_with_mass_or_geometry_are_no_frames(inner: str) -> None:
    text = _urdf({"a": MASS, "b": MASS, "c": inner},
                 [("j", "revolute", "a", "b"), ("k", "fixed", "a", "c")])
    assert _frames(text) == []


def test_a_fixed_link_carrying_a_joint_is_no_frame() -> None:
    text = _urdf({"a": MASS, "b": "", "c": MASS, "d": MASS},
                 [("k", "fixed", "a", "b"), ("j", "revolute", "b", "c"),
                  ("i", "revolute", "a", "d")])
    assert _frames(text) == []


def test_without_tool0_or_flange_the_first_frame_stays_the_end() -> None:
    text = _urdf({"a": MASS, "b": MASS, "x": "", "y": ""},
                 [("j", "revolute", "a", "b"), ("p", "fixed", "b", "x"),
                  ("q", "fixed", "b", "y")])
    joints, notes = frame_joints(read_urdf("t.urdf", text=text))
    assert [j.child for j in joints] == ["y"]
    assert "'x' stays the end effector of the frames 'x', 'y' on 'b'" in notes
