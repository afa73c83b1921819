"""A closed chain's scene: its module shapes placed on the spanning tree and posed from
its compiled chains; the page and the picture draw those shapes."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import yaml

import acdm
from acdm.kinematics import Chain
from acdm.kinematics.compiled import compile_chain
from acdm.robots.closed import ParallelRobot
from acdm.scene.closed import closed_scene, closed_shapes
from acdm.viz.faces import scene_faces
from acdm.viz.plot import plot
from acdm.web import closed

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def _typed_five_bar() -> ParallelRobot:
    """The five-bar with a catalog type on every instance (shapes placed by D-H)."""
    data = yaml.safe_load((EXAMPLES / "five-bar.yaml").read_text(encoding="utf-8"))
    types = {"R": "Type3", "L": "Link100"}
    data["modules"] = {name: {**binding, "type": types[name[0]]}
                       for name, binding in data["modules"].items()}
    robot = acdm.load({**data, "name": "five-bar-typed"})
    assert isinstance(robot, ParallelRobot)
    return robot


def test_closed_shapes_are_posed_on_the_spanning_tree() -> None:
    robot = _typed_five_bar()
    home = robot.home()
    assert home.success
    scene = closed_scene(robot, home.q)
    tree, visual = closed_shapes(robot)
    assert [s.placed for s in scene.shapes] == list(visual) and len(visual) >= 10
    for s in scene.shapes:  # the compiled FK of the tree's chain up to the shape's frame
        prefix = compile_chain(Chain(tree.chain(s.placed.branch).steps[:s.placed.frame]))
        q_branch = home.q[list(tree.joints(s.placed.branch))][:prefix.n]
        expected = prefix.end(q_branch) @ s.placed.shape.matrix()
        assert np.abs(s.pose - expected).max() <= 1e-12
    # the numpy reference of the shape model agrees to rounding
    from acdm.kinematics.shapes import shape_model

    reference = shape_model(robot.description, tree).world_poses(tree, home.q, visual)
    size = max(1.0, float(np.abs(reference[:, :3, 3]).max()))
    assert np.abs(scene.shape_poses() - reference).max() <= 1e-12 * size


def test_page_and_picture_show_the_closed_chains_shapes() -> None:
    robot = _typed_five_bar()
    page = closed.scene_data(robot, None, None, False, None)
    geometry = closed.geometry_data(robot)
    scene = closed_scene(robot, np.array(page["assembly"]["q"]))
    names = [s.placed.name for s in scene.shapes]
    assert [r["name"] for r in page["shapes"]] == [r["name"] for r in geometry["shapes"]] == names
    for record, s in zip(page["shapes"], scene.shapes, strict=True):
        assert np.array_equal(np.array(record["pose"]), s.pose)
    fig = plot(robot)
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    # the first collection holds the scene's polygons: the plates and every shape's faces
    first = next(c for c in fig.axes[0].collections if isinstance(c, Poly3DCollection))
    shape_faces = scene_faces(scene)
    assert len(shape_faces) >= 6 * len(scene.shapes)
    assert len(first.get_paths()) == len(scene.polygons) + len(shape_faces)
