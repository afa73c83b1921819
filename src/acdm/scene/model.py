"""What a scene holds: the robot's shapes posed in the base frame, and the marks drawn
around them (sticks, joint bodies, axes, frames, labels, tool segments).

A :class:`RobotScene` is built by :func:`acdm.scene.robot.robot_scene` (serial robots
and trees) or :func:`acdm.scene.closed.closed_scene` (closed chains) and read by every
renderer: the matplotlib pictures draw its shapes as faces (:mod:`acdm.viz.faces`)
with its polygons and marks, the web page sends its shapes' poses and its marks as
JSON (:mod:`acdm.web.scene`). Lengths in the robot's length unit, base frame.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from acdm.kinematics.shapes import PlacedShape

__all__ = ["MESH_FACES", "RAIL_COLOUR", "RGB", "RobotScene", "SceneShape", "darker",
           "label_spot", "term_label"]

#: A colour: red, green, blue in 0–1.
RGB = tuple[float, float, float]

#: Most triangles a mesh is displayed with, by every renderer (its file may have many
#: more; :func:`acdm.catalog.meshes.display_mesh`).
MESH_FACES = 1500

#: The colour of a linear axis's rail.
RAIL_COLOUR: RGB = (0.3, 0.3, 0.3)


@dataclass(frozen=True, eq=False)
class SceneShape:
    """One visual shape of the robot where the scene puts it.

    Attributes:
        placed: The shape and what it belongs to (instance, body, link, attachment).
        pose: ``(4, 4)`` its pose in the base frame at the scene's ``q`` (length unit).
        colour: The picture's colour: its module type's, darker for what is fixed to a
            joint module's mount.
    """

    placed: PlacedShape
    pose: NDArray[np.float64]
    colour: RGB


@dataclass
class RobotScene:
    """Everything to draw, in the robot's length unit (base frame).

    Attributes:
        polygons: Faces ``(k, 3)`` with their RGB colour: a closed chain's plates, and
            the faces of the shapes and rails where a picture added them
            (:func:`acdm.viz.faces.scene_faces`).
        sticks: Polylines ``(k, 3)`` with colour (links of explicit-D-H instances).
        cylinders: Joint bodies: (centre, unit axis, radius, half length, colour, square).
        axes: Joint axis segments ``(2, 3)``.
        frames: Frames ``(4, 4)`` to draw as triads.
        labels: (position, text).
        tools: Tool segments ``(2, 3)`` from the last module output to the tool frame.
        scale: A length for sizes (the robot's extent).
        owners: The instance each stick, cylinder and label belongs to (``"sticks"``,
            ``"cylinders"``, ``"labels"``: one name per item, same order), for views
            that link a drawn part to its term.
        shapes: The visual shapes with their poses (expression order, as
            :meth:`acdm.kinematics.shapes.ShapeModel.visual`).
        rails: The rail of each linear axis of a built-in module, drawn beside its
            shapes: (box size ``(3,)``, pose ``(4, 4)`` of the box's centre).
        ends: Each end effector's tool frame ``(4, 4)`` by name (the compiled FK's
            tool pose).
    """

    polygons: list[tuple[NDArray[np.float64], RGB]]
    sticks: list[tuple[NDArray[np.float64], RGB]]
    cylinders: list[tuple[NDArray[np.float64], NDArray[np.float64], float, float, RGB, bool]]
    axes: list[NDArray[np.float64]]
    frames: list[NDArray[np.float64]]
    labels: list[tuple[NDArray[np.float64], str]]
    tools: list[NDArray[np.float64]]
    scale: float
    owners: dict[str, list[str]] = field(
        default_factory=lambda: {"sticks": [], "cylinders": [], "labels": []})
    shapes: list[SceneShape] = field(default_factory=list)
    rails: list[tuple[tuple[float, float, float], NDArray[np.float64]]] = field(
        default_factory=list)
    ends: dict[str, NDArray[np.float64]] = field(default_factory=dict)

    def points(self) -> NDArray[np.float64]:
        """All points of the scene's polygons, sticks, axes, frames and tools (for the
        view limits)."""
        parts = [p for p, _ in self.polygons] + [s for s, _ in self.sticks] + self.axes
        parts += [F[None, :3, 3] for F in self.frames] + self.tools
        return np.concatenate(parts) if parts else np.zeros((1, 3))

    def shape_poses(self) -> NDArray[np.float64]:
        """``(S, 4, 4)`` the poses of :attr:`shapes`."""
        return (np.array([s.pose for s in self.shapes]) if self.shapes
                else np.zeros((0, 4, 4)))


def darker(colour: RGB) -> RGB:
    """The colour of what is fixed to a joint module's mount (its housing)."""
    return (0.75 * colour[0], 0.75 * colour[1], 0.75 * colour[2])


def term_label(name: str, surface: int | None) -> str:
    """The label of a term in LaTeX: ``R1`` on surface 2 is ``$R^{1}_{2}$``."""
    kind, number = name[0], name[1:]
    sub = f"_{{{surface}}}" if surface is not None else ""
    return f"${kind}^{{{number}}}{sub}$" if number else f"${kind}{sub}$"


def label_spot(pos: NDArray[np.float64], scene: RobotScene) -> NDArray[np.float64]:
    """``pos`` moved up until no earlier label is closer than 5 % of the robot's size."""
    out = np.array(pos, dtype=np.float64)
    if not scene.labels:
        return out
    earlier = np.array([p for p, _ in scene.labels], dtype=np.float64)
    for _ in range(20):  # (all distances at once: a Stewart platform has some 40 labels)
        if np.all(np.linalg.norm(earlier - out, axis=1) >= 0.05 * scene.scale):
            break
        out[2] += 0.06 * scene.scale
    return out
