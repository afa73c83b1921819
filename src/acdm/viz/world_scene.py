"""A robot among obstacles and goal poses, drawn in the world frame (matplotlib, Agg).

What is drawn (docs/pictures.md, docs/tasks.md "Seeing a solution"):

- the robot's shapes as its scene (:func:`acdm.scene.robot.robot_scene`) holds them (visual
  shapes or meshes, module boxes, sticks), moved to the world by the base pose;
- every obstacle's shape (box, cylinder, sphere, mesh; a mesh decimated to at most
  :data:`~acdm.scene.faces.MESH_FACES` triangles) in :data:`OBSTACLE_COLOUR`,
  translucent;
- each goal pose as a small triad (x red, y green, z blue) with its label;
- the tool's path as a thin grey line.

Robot and obstacle faces go into one polygon collection, so matplotlib's depth sort
orders them together (a robot inside a machine is drawn inside it). The view is the
box around the robot over the motion, the goals and the tool path, grown by
:data:`MARGIN`; an obstacle no larger than that box is drawn whole (the box grows to
hold it) when it is near (:data:`NEAR`), larger ones (a machine, a floor) are cut at the box
(:func:`acdm.viz.clip.clip_polygon`), so that they do not shrink the robot to a dot.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from acdm.description.obstacles import Obstacle
from acdm.errors import ModelError
from acdm.scene.model import RobotScene, SceneShape
from acdm.viz.clip import clip_polygon
from acdm.viz.faces import shape_faces
from acdm.viz.robot_plot import draw_scene, robot_scene

if TYPE_CHECKING:
    from acdm.robot import Robot

__all__ = ["GOAL_PATH_COLOUR", "MARGIN", "NEAR", "OBSTACLE_ALPHA", "OBSTACLE_COLOUR", "ViewBox",
           "World", "draw_world", "merged_goals", "obstacle_faces", "robot_in_world",
           "tool_paths", "view_box"]

Array = NDArray[np.float64]

#: Obstacle colour (RGB, 0–1) and opacity.
OBSTACLE_COLOUR = (0.56, 0.62, 0.70)
OBSTACLE_ALPHA = 0.5
#: Colour of the paths a tool should follow (RGB, 0–1).
GOAL_PATH_COLOUR = (0.62, 0.18, 0.62)
#: The view box grows by this share of its largest side on every side.
MARGIN = 0.15
#: An obstacle no larger than the view box is drawn whole when it is at most this share
#: of the box's size away from it.
NEAR = 0.5


def _rigid(T: ArrayLike, what: str) -> Array:
    M = np.asarray(T, dtype=np.float64)
    if M.shape != (4, 4) or not np.all(np.isfinite(M)):
        raise ModelError(f"{what} must be a finite 4×4 transform, got shape {M.shape}")
    return M


@dataclass(frozen=True)
class World:
    """What surrounds a robot in a picture, in the robot's base frame.

    Attributes:
        base: 4×4 world ← base, lengths in the robot's unit: where the picture puts the
            robot (the picture is drawn in the world frame; identity: the base frame).
        obstacles: Obstacles posed in the robot's base frame (as
            :class:`~acdm.description.obstacles.Obstacle` defines), any length unit.
        goals: ``(label, 4×4 pose)`` of each goal pose in the robot's base frame,
            lengths in the robot's unit, each drawn as a triad (``""``: no label).
        goal_paths: Polylines ``(k, 3)`` in the base frame, robot's unit: paths the tool
            should follow, drawn as lines.
    """

    base: Array = field(default_factory=lambda: np.eye(4))
    obstacles: tuple[Obstacle, ...] = ()
    goals: tuple[tuple[str, Array], ...] = ()
    goal_paths: tuple[Array, ...] = ()

    def goal_poses(self) -> list[tuple[str, Array]]:
        """``(label, 4×4)`` of each goal pose in the world frame."""
        base = _rigid(self.base, "the base pose")
        return [(label, base @ _rigid(T, f"goal {label!r}")) for label, T in self.goals]

    def goal_lines(self) -> list[Array]:
        """The goal paths ``(k, 3)`` in the world frame."""
        base = _rigid(self.base, "the base pose")
        lines = [np.asarray(p, dtype=np.float64).reshape(-1, 3) for p in self.goal_paths]
        return [np.asarray(p @ base[:3, :3].T + base[:3, 3], dtype=np.float64) for p in lines]


def robot_in_world(robot: Robot, q: ArrayLike, base: Array) -> RobotScene:
    """The robot's scene at ``q`` (:func:`~acdm.scene.robot.robot_scene`) with every
    point and shape moved by ``base`` (world ← base), joint axes and labels left out."""
    scene = robot_scene(robot, q)
    R, p = base[:3, :3], base[:3, 3]

    def move(points: Array) -> Array:
        return np.asarray(points @ R.T + p, dtype=np.float64)

    return RobotScene(
        polygons=[(move(face), colour) for face, colour in scene.polygons],
        sticks=[(move(line), colour) for line, colour in scene.sticks],
        cylinders=[(move(c[None, :])[0], R @ a, r, h, colour, sq)
                   for c, a, r, h, colour, sq in scene.cylinders],
        axes=[], frames=[], labels=[], tools=[move(s) for s in scene.tools],
        scale=scene.scale,
        shapes=[SceneShape(s.placed, base @ s.pose, s.colour) for s in scene.shapes])


def tool_paths(robot: Robot, q: ArrayLike, base: Array) -> list[Array]:
    """The tool point of every end effector over the joint values ``q`` ``(N, dof)``:
    one ``(N, 3)`` polyline per end effector, world frame, robot's length unit."""
    qa = np.atleast_2d(np.asarray(q, dtype=np.float64))
    out = []
    for b in range(len(robot.model.branches)):
        T = np.asarray(robot.fkine(qa, b, check_limits="ignore")).reshape(-1, 4, 4)
        out.append(np.asarray(T[:, :3, 3] @ base[:3, :3].T + base[:3, 3], dtype=np.float64))
    return out


def obstacle_faces(obstacles: Sequence[Obstacle], unit: str, base: Array
                   ) -> list[list[Array]]:
    """The faces ``(k, 3)`` of each obstacle, converted to length ``unit``, in the world
    frame (``base``: world ← base, in ``unit``); one list per obstacle."""
    out = []
    for ob in obstacles:
        shape = ob.in_length_unit(unit).shape
        out.append(shape_faces(shape, base @ shape.matrix()))
    return out


@dataclass(frozen=True)
class ViewBox:
    """The part of the world a picture shows (axis-aligned, world frame).

    Attributes:
        lo: ``(3,)`` lower corner, robot's length unit.
        hi: ``(3,)`` upper corner.
    """

    lo: Array
    hi: Array

    @property
    def size(self) -> float:
        """The largest side."""
        return float((self.hi - self.lo).max())

    def holds(self, points: Array) -> bool:
        """Whether every point ``(k, 3)`` lies inside."""
        return bool(np.all(points >= self.lo) and np.all(points <= self.hi))


def view_box(points: Array, obstacles: Sequence[Sequence[Array]]) -> ViewBox:
    """The box around ``points`` ``(k, 3)`` (robot over the motion, goals, tool path)
    grown by :data:`MARGIN`, then grown to hold each obstacle (faces per obstacle, as
    :func:`obstacle_faces`) that is no larger than the box and no farther from it than
    :data:`NEAR` times its size."""
    lo, hi = points.min(axis=0), points.max(axis=0)
    pad = MARGIN * max(float((hi - lo).max()), 1e-9)
    box = ViewBox(lo - pad, hi + pad)
    grown_lo, grown_hi = box.lo.copy(), box.hi.copy()
    for faces in obstacles:
        pts = np.concatenate(faces)
        o_lo, o_hi = pts.min(axis=0), pts.max(axis=0)
        reach = NEAR * box.size
        near = bool(np.all(o_hi >= box.lo - reach) and np.all(o_lo <= box.hi + reach))
        if near and float((o_hi - o_lo).max()) <= box.size:
            grown_lo, grown_hi = np.minimum(grown_lo, o_lo), np.maximum(grown_hi, o_hi)
    return ViewBox(grown_lo, grown_hi)


def merged_goals(goals: Sequence[tuple[str, Array]], tol: float
                 ) -> list[tuple[str, Array]]:
    """Goals at the same pose (translations within ``tol``, rotations within 1e-6) as
    one, their labels joined by commas, in first-appearance order.

    >>> import numpy as np
    >>> [label for label, _ in merged_goals([("1", np.eye(4)), ("2", np.eye(4))], 1e-9)]
    ['1, 2']
    """
    out: list[tuple[str, Array]] = []
    for label, T in goals:
        for k, (seen, S) in enumerate(out):
            if np.allclose(S[:3, 3], T[:3, 3], rtol=0.0, atol=tol) and np.allclose(
                    S[:3, :3], T[:3, :3], rtol=0.0, atol=1e-6):
                out[k] = (", ".join(x for x in (seen, label) if x), S)
                break
        else:
            out.append((label, T))
    return out


def _rgba(colour: tuple[float, ...], alpha: float) -> tuple[float, float, float, float]:
    return (colour[0], colour[1], colour[2], alpha)


def draw_world(ax: Any, robots: Sequence[tuple[RobotScene, float]],
               obstacles: Sequence[Sequence[Array]], goals: Sequence[tuple[str, Array]],
               paths: Sequence[Array], box: ViewBox, *, goal_lines: Sequence[Array] = (),
               unit: str = "m", view: str = "iso") -> None:
    """Draw on a 3D axes, world frame: the robot scenes (each with its opacity, e.g.
    ghosts), the obstacle faces cut to ``box``, the goal triads and goal paths
    (``goal_lines``), the tool paths (``paths``); the view limits are ``box``, the view
    one of :data:`~acdm.viz.robot_plot.VIEWS`."""
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    faces: list[Array] = []
    colours: list[tuple[float, float, float, float]] = []
    for scene, alpha in robots:
        faces += [face for face, _ in scene.polygons]
        colours += [_rgba(c, alpha) for _, c in scene.polygons]
    for per_obstacle in obstacles:
        for face in per_obstacle:
            cut = clip_polygon(face, box.lo, box.hi)
            if cut is not None:
                faces.append(cut)
                colours.append(_rgba(OBSTACLE_COLOUR, OBSTACLE_ALPHA))
    rest = RobotScene([], [], [], [], [], [], [], box.size)
    for scene, _ in robots:  # sticks and joint bodies of robots without shapes
        rest.sticks += scene.sticks
        rest.cylinders += scene.cylinders
        rest.tools += scene.tools
    draw_scene(ax, rest, frames=False, labels=False, unit=unit, view=view,
               bounds=np.stack([box.lo, box.hi]))
    if faces:
        edges = [(0.25 * r, 0.25 * g, 0.25 * b, min(1.0, 1.5 * a)) for r, g, b, a in colours]
        ax.add_collection3d(Poly3DCollection(faces, facecolors=colours, edgecolors=edges,
                                             linewidths=0.25), autolim=False)
    for path in paths:
        ax.plot(path[:, 0], path[:, 1], path[:, 2], color=(0.35, 0.35, 0.35),
                linewidth=0.9, linestyle=":")
    for line in goal_lines:
        ax.plot(line[:, 0], line[:, 1], line[:, 2], color=GOAL_PATH_COLOUR, linewidth=1.3)
    length = 0.06 * box.size
    for label, T in merged_goals(goals, 1e-6 * box.size):
        for i, c in enumerate(("tab:red", "tab:green", "tab:blue")):
            tip = T[:3, 3] + length * T[:3, i]
            ax.plot(*zip(T[:3, 3], tip, strict=True), color=c, linewidth=1.6)
        if not label:
            continue
        ax.text(*(T[:3, 3] + 0.3 * length), label, fontsize=7, zorder=20,
                bbox={"boxstyle": "round,pad=0.12", "fc": "white", "ec": "none",
                      "alpha": 0.75})
