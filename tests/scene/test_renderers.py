"""One scene for every renderer: the matplotlib picture and the page's geometry and scene
of the same robot list the same shapes in the same poses, with the same marks."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import acdm
from acdm.robots.serial import Robot
from acdm.scene.model import RAIL_COLOUR
from acdm.viz.faces import shape_faces
from acdm.viz.robot_plot import robot_scene
from acdm.web import api

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def _robot(name: str) -> Robot:
    robot = acdm.load(EXAMPLES / f"{name}.yaml")
    assert isinstance(robot, Robot)
    return robot


#: Robot → its linear axes drawn with a rail.
RAILS = {"improv-6dof": 0, "arm-6dof": 0, "primitives-5dof": 1, "torso-two-arms": 0}


@pytest.mark.parametrize("name", list(RAILS))
def test_picture_and_page_show_the_same_shapes_in_the_same_poses(name: str) -> None:
    robot = _robot(name)
    q = np.linspace(0.3, -0.4, robot.dof)
    picture = robot_scene(robot, q)
    geometry = api.geometry_data(robot)
    page = api.scene_data(robot, q.tolist())
    names = [s.placed.name for s in picture.shapes]
    assert names == [r["name"] for r in geometry["shapes"]] == [r["name"] for r in page["shapes"]]
    assert names  # every one of these robots has shapes
    for shape, record in zip(picture.shapes, page["shapes"], strict=True):
        assert record["kind"] == shape.placed.shape.kind
        assert record["dims"] == list(shape.placed.shape.dims)
        assert np.array_equal(np.array(record["pose"]), shape.pose)
    # the picture's polygons are those shapes' faces at those poses (and a linear axis's
    # rail: a box in its own colour)
    faces = [f for r, s in zip(page["shapes"], picture.shapes, strict=True)
             for f in shape_faces(s.placed.shape, np.array(r["pose"]))]
    drawn = [p for p, c in picture.polygons if c != RAIL_COLOUR]
    assert len(picture.polygons) - len(drawn) == 6 * RAILS[name]
    for polygon, face in zip(drawn, faces, strict=True):
        assert np.array_equal(polygon, face)
    # and the marks around them are the same
    assert [t for _, t in picture.labels] == [label["text"] for label in page["labels"]]
    assert np.array_equal([p for p, _ in picture.labels],
                          [label["position"] for label in page["labels"]])
    assert np.array_equal(picture.axes, page["axes"])
    assert np.array_equal(picture.frames, page["frames"])
    kernels = api.fk_data(robot, q.tolist())["tool"]  # the FK kernels' tool poses
    assert list(page["tool"]) == list(kernels) == list(robot.end_effectors)
    for ee, tool in page["tool"].items():
        assert np.abs(np.subtract(tool["matrix"], kernels[ee]["matrix"])).max() <= 1e-12
    slim = api.scene_data(robot, q.tolist(), poses_only=True)
    assert np.array_equal(slim["shape_poses"], [r["pose"] for r in page["shapes"]])


def test_a_linear_axis_rail_is_drawn_in_the_picture_only() -> None:
    robot = acdm.load({"name": "rail", "expression": "D1 · R2",
                       "modules": {"D1": {"type": "Linear150"}, "R2": {"type": "Type3"}}})
    assert isinstance(robot, Robot)
    picture = robot_scene(robot, [50.0, 0.2])
    shape_faces_count = sum(len(shape_faces(s.placed.shape, s.pose)) for s in picture.shapes)
    assert len(picture.polygons) == shape_faces_count + 6  # the rail: one box
    assert api.scene_data(robot, [50.0, 0.2])["polygons"] == []
