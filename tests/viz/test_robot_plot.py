"""Robot pictures: what the scene holds, and files that are written."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import acdm
from acdm.catalog.boxes import box_corners, has_box_layout, module_parts
from acdm.errors import ModelError
from acdm.viz.robot_plot import plot_robot, robot_scene, save_robot_gif, save_robot_plot

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def _robot(name: str) -> acdm.Robot:
    return acdm.load(EXAMPLES / f"{name}.yaml")


def test_catalog_modules_are_boxes_in_their_module_frames() -> None:
    robot = _robot("arm-6dof")
    scene = robot_scene(robot, np.zeros(6))
    # 6 joints × (housing + head) + 1 link, 6 faces each; no sticks
    assert len(scene.polygons) == (6 * 2 + 1) * 6 and not scene.sticks
    # R1's housing stands on the base frame: its lowest corner is at z = 0
    r1 = np.concatenate([p for p, _ in scene.polygons[:12]])
    assert r1[:, 2].min() == pytest.approx(0.0) and r1[:, 2].max() == pytest.approx(293.0)
    assert [t for _, t in scene.labels][:3] == ["$R^{1}_{2}$", "$R^{2}_{4}$", "$L^{7}_{2}$"]


def test_head_moves_with_the_joint_and_housing_does_not() -> None:
    robot = _robot("arm-6dof")
    q = np.zeros(6)
    q[0] = np.pi / 4
    still, turned = robot_scene(robot, np.zeros(6)), robot_scene(robot, q)
    housing0, housing1 = still.polygons[0][0], turned.polygons[0][0]
    head0, head1 = still.polygons[6][0], turned.polygons[6][0]
    assert np.allclose(housing0, housing1)
    assert not np.allclose(head0, head1)


def test_displacement_joint_has_a_rail_of_its_stroke() -> None:
    from acdm.catalog import builtin_catalog

    parts = module_parts(builtin_catalog()["Linear150"], "mm", 120.0)
    rail = next(p for p in parts if p.role == "rail")
    assert rail.size[2] == 120.0 and not rail.moving


def test_explicit_dh_instances_draw_their_types_shapes() -> None:
    # The paper's robot: each module's envelope boxes, output face on D-H frame i.
    robot = _robot("paper-6dof")
    scene = robot_scene(robot)
    assert len(scene.polygons) == 6 * 2 * 6 and not scene.sticks and not scene.cylinders
    tip = scene.tools[0][1]
    np.testing.assert_allclose(tip, robot.home()[:3, 3], atol=1e-9)   # (0, -111, 1394)
    top = np.concatenate([p for p, _ in scene.polygons[-6:]])          # R6's head
    assert top[:, 2].max() == pytest.approx(1394.0)


def test_instances_without_shapes_are_sticks_with_joint_cylinders() -> None:
    robot = acdm.load({"name": "bare", "expression": "R1 · R2",
                       "modules": {"R1": {"kind": "R", "dh": {"d": 100}},
                                   "R2": {"kind": "R", "dh": {"a": 100}}}})
    scene = robot_scene(robot)
    assert not scene.polygons and len(scene.sticks) == 2 and len(scene.cylinders) == 2


def test_module_sets_draw_their_cylinders_spheres_and_meshes() -> None:
    from acdm.viz.robot_plot import MESH_FACES

    robot = _robot("improv-6dof")
    scene = robot_scene(robot)
    sizes = [len(p) for p, _ in scene.polygons]
    # Meshes as triangles (at most MESH_FACES each), cylinders with 16 sides and two
    # 16-gon caps, spheres as quads.
    assert sizes.count(3) <= 3 * MESH_FACES and sizes.count(3) > 1000
    assert sizes.count(16) == 2 * 6 and sizes.count(4) >= 6 * 16 + 3 * 72
    # One label per module, the PowerBalls' two parts included.
    assert [t for _, t in scene.labels] == ["$L^{1}$", "$N^{2}$", "$L^{3}$", "$N^{4}$",
                                            "$L^{5}$", "$N^{6}$", "$L^{7}$"]
    points = np.concatenate([p for p, _ in scene.polygons])
    # The flange's mesh reaches 16 mm past its distal connector (the tool frame).
    assert points[:, 2].max() == pytest.approx(robot.home()[2, 3] + 16.0, abs=0.5)


def test_box_layout_detection() -> None:
    from acdm.catalog import load_catalog

    cat = load_catalog(EXAMPLES / "catalog-user.yaml")
    assert has_box_layout(cat["Type4"]) and has_box_layout(cat["Type0"])
    corners = box_corners((2.0, 4.0, 6.0), np.eye(4))
    assert corners.min(axis=0).tolist() == [-1.0, -2.0, 0.0]


def test_png_and_svg_are_written_deterministically(tmp_path: Path) -> None:
    robot = _robot("torso-two-arms")
    a, b = tmp_path / "a.png", tmp_path / "b.png"
    save_robot_plot(robot, a, views=["iso", "top"])
    save_robot_plot(robot, b, views=["iso", "top"])
    assert a.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and a.read_bytes() == b.read_bytes()
    svg = save_robot_plot(robot, tmp_path / "r.svg", frames=False)
    assert svg.read_text(encoding="utf-8").lstrip().startswith("<?xml")


def test_views_are_subplots() -> None:
    fig = plot_robot(_robot("scara-4dof"), views=["iso", "front", "side", "top"])
    assert len(fig.axes) == 4
    with pytest.raises(ModelError, match="unknown view 'back'"):
        plot_robot(_robot("scara-4dof"), views=["back"])


def test_bad_inputs_are_refused(tmp_path: Path) -> None:
    robot = _robot("scara-4dof")
    with pytest.raises(ModelError, match="4 finite joint values"):
        robot_scene(robot, [0.0, 0.0])
    with pytest.raises(ModelError, match=r"\.png, \.svg or \.pdf"):
        save_robot_plot(robot, tmp_path / "r.bmp")


def test_gif_of_a_motion(tmp_path: Path) -> None:
    robot = _robot("scara-4dof")
    t = np.linspace(0, 1, 11)
    q = np.outer(t, [1.0, -1.0, 100.0, 0.5])
    out = save_robot_gif(robot, t, q, tmp_path / "m.gif", max_frames=5)
    data = out.read_bytes()
    assert data[:6] == b"GIF89a" and data.count(b"\x21\xf9\x04") == 5   # 5 frames
