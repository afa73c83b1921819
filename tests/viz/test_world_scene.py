"""The world around a robot: the base pose moves the robot, obstacles are converted and
placed, the view box holds what matters, coincident goals share one triad."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import acdm
from acdm.catalog.parts import Shape, translation
from acdm.description.obstacles import Obstacle
from acdm.errors import ModelError
from acdm.viz.robot_plot import robot_scene
from acdm.viz.world_scene import (
    MARGIN,
    World,
    merged_goals,
    obstacle_faces,
    robot_in_world,
    tool_paths,
    view_box,
)

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def _turn_z(angle: float, shift: tuple[float, float, float]) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    T = np.eye(4)
    T[:3, :3] = [[c, -s, 0], [s, c, 0], [0, 0, 1]]
    T[:3, 3] = shift
    return T


@pytest.fixture(scope="module")
def arm() -> acdm.Robot:
    robot = acdm.load(EXAMPLES / "arm-6dof.yaml")
    assert isinstance(robot, acdm.Robot)
    return robot


def test_the_base_pose_moves_every_face_of_the_robot(arm: acdm.Robot) -> None:
    q = np.array([0.3, -0.4, 0.5, 0.0, 0.2, 0.0])
    base = _turn_z(np.pi / 2, (1000.0, 0.0, 50.0))
    here, there = robot_scene(arm, q), robot_in_world(arm, q, base)
    assert len(there.polygons) == len(here.polygons) > 0
    for (a, _), (b, _) in zip(here.polygons, there.polygons, strict=True):
        np.testing.assert_allclose(b, a @ base[:3, :3].T + base[:3, 3], atol=1e-9)
    assert not there.axes and not there.labels  # the world view leaves them out


def test_tool_path_is_the_tool_point_in_the_world(arm: acdm.Robot) -> None:
    q = np.array([[0.0] * 6, [0.5, 0.2, -0.3, 0.0, 0.4, 0.0]])
    base = _turn_z(0.3, (10.0, 20.0, 30.0))
    (path,) = tool_paths(arm, q, base)
    expected = [(base @ arm.fkine(qk))[:3, 3] for qk in q]
    np.testing.assert_allclose(path, expected, atol=1e-9)


def test_obstacles_are_converted_to_the_robots_unit_and_placed_by_the_base() -> None:
    box = Obstacle("box", Shape("box", (0.2, 0.4, 0.6), translation(1.0, 0.0, 0.0)), "m")
    base = _turn_z(np.pi / 2, (0.0, 0.0, 100.0))  # mm
    (faces,) = obstacle_faces([box], "mm", base)
    pts = np.concatenate(faces)
    assert len(faces) == 6
    # the base turns x into y: centre (0, 1000, 100) mm, sides 400 × 200 × 600 mm
    np.testing.assert_allclose(pts.mean(axis=0), [0.0, 1000.0, 100.0], atol=1e-9)
    np.testing.assert_allclose(np.ptp(pts, axis=0), [400.0, 200.0, 600.0], atol=1e-9)


def test_world_goals_are_posed_by_the_base() -> None:
    base = _turn_z(np.pi, (1.0, 2.0, 3.0))
    goal = np.eye(4)
    goal[:3, 3] = (0.5, 0.0, 0.0)
    world = World(base, goals=(("g", goal),), goal_paths=(np.array([[0.5, 0.0, 0.0]]),))
    ((label, T),) = world.goal_poses()
    assert label == "g"
    np.testing.assert_allclose(T[:3, 3], [0.5, 2.0, 3.0], atol=1e-12)
    np.testing.assert_allclose(world.goal_lines()[0], [[0.5, 2.0, 3.0]], atol=1e-12)
    with pytest.raises(ModelError, match="4×4"):
        World(np.eye(3)).goal_poses()


def _cube(centre: tuple[float, float, float], side: float) -> list[np.ndarray]:
    shape = Shape("box", (side, side, side), translation(*centre))
    return obstacle_faces([Obstacle("c", shape, "m")], "m", np.eye(4))[0]


def test_view_box_holds_the_points_with_a_margin() -> None:
    points = np.array([[0.0, 0.0, 0.0], [1.0, 0.5, 0.2]])
    box = view_box(points, [])
    np.testing.assert_allclose(box.lo, [-MARGIN] * 3)
    np.testing.assert_allclose(box.hi, [1 + MARGIN, 0.5 + MARGIN, 0.2 + MARGIN])


def test_view_box_grows_for_a_small_near_obstacle_only() -> None:
    points = np.array([[0.0, 0.0, 0.0], [1.0, 1.0, 1.0]])
    plain = view_box(points, [])
    near = view_box(points, [_cube((1.5, 0.5, 0.5), 0.4)])       # sticks out in x
    far = view_box(points, [_cube((9.0, 0.5, 0.5), 0.4)])        # far away
    huge = view_box(points, [_cube((0.5, 0.5, -5.0), 10.0)])     # a floor-like block
    assert near.hi[0] == pytest.approx(1.7) and near.lo[0] == plain.lo[0]
    for other in (far, huge):
        np.testing.assert_allclose(other.lo, plain.lo)
        np.testing.assert_allclose(other.hi, plain.hi)
    assert plain.holds(points) and not plain.holds(np.array([[5.0, 0, 0]]))


def test_goals_at_one_pose_share_a_triad() -> None:
    moved = np.eye(4)
    moved[0, 3] = 0.1
    turned = _turn_z(0.5, (0.0, 0.0, 0.0))
    goals = [("goal 1", np.eye(4)), ("goal 2", moved), ("goal 3", np.eye(4)),
             ("", turned), ("goal 4", turned)]
    merged = merged_goals(goals, 1e-9)
    assert [label for label, _ in merged] == ["goal 1, goal 3", "goal 2", "goal 4"]
