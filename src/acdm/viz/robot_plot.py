"""A 3D picture of a robot at a pose (matplotlib, Agg): module boxes, joint axes, frames.

What is drawn (docs/pictures.md):

- Each module with shapes (its type's visual geometry, :mod:`acdm.kinematics.shapes`)
  is drawn as those shapes where the model puts them: boxes, cylinders and spheres as
  polygons, meshes as triangles (decimated to at most :data:`MESH_FACES` for the
  picture); coloured by module type, what is fixed to a joint module's mount darker.
  The built-in modules are the boxes of their envelopes (housing and moving head; a
  displacement joint also gets a thin rail of its stroke, as in
  :mod:`acdm.catalog.boxes`).
- Instances without shapes (no module type, or a type whose shapes are unknown, e.g.
  imported from URDF) are drawn as sticks between consecutive frame origins plus a
  cylinder along each joint axis (a square prism for a displacement joint).
- Every joint axis as a dash-dotted line; optionally the frames (x red, y green, z blue)
  of the base, every instance's output and the tools; labels with the ACDM names
  (``R¹₂`` is written ``$R^{1}_{2}$``).
- Several views (``iso``, ``front`` (looking along +y), ``side`` (along −x), ``top``) as
  subplots, orthographic, equal aspect.
"""

from __future__ import annotations

import functools
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, cast

import numpy as np
from numpy.typing import ArrayLike, NDArray

from acdm.catalog.boxes import (
    KIND_COLOURS,
    box_corners,
    box_faces,
    has_box_layout,
    module_parts,
    type_colours,
)
from acdm.catalog.meshes import display_mesh
from acdm.catalog.parts import Shape
from acdm.errors import ModelError
from acdm.kinematics.chain import fk_all
from acdm.kinematics.shapes import PlacedShape
from acdm.kinematics.steps import MDH, Prismatic, Revolute, joint_kind
from acdm.viz.animation import GIF_DPI, GIF_SIZE_IN, gif_axes
from acdm.viz.labels import fit_axis_titles

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from acdm.robot import Robot
    from acdm.robots.base import RobotBase

__all__ = ["MESH_FACES", "VIEWS", "RobotScene", "draw_labels", "draw_scene", "file_metadata",
           "label_spot",
           "plot_robot", "robot_scene", "save_robot_gif", "save_robot_plot", "shape_faces",
           "term_label"]

#: Most triangles a mesh is drawn with (its file may have many more).
MESH_FACES = 1500

#: View name → (elevation, azimuth) in degrees.
VIEWS = {"iso": (24.0, -52.0), "front": (0.0, -90.0), "side": (0.0, 0.0), "top": (90.0, -90.0)}


@dataclass
class RobotScene:
    """Everything to draw, in the robot's length unit (base frame).

    Attributes:
        polygons: Faces ``(k, 3)`` of the module shapes with their RGB colour.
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
    """

    polygons: list[tuple[NDArray[np.float64], tuple[float, float, float]]]
    sticks: list[tuple[NDArray[np.float64], tuple[float, float, float]]]
    cylinders: list[tuple[NDArray[np.float64], NDArray[np.float64], float, float,
                          tuple[float, float, float], bool]]
    axes: list[NDArray[np.float64]]
    frames: list[NDArray[np.float64]]
    labels: list[tuple[NDArray[np.float64], str]]
    tools: list[NDArray[np.float64]]
    scale: float
    owners: dict[str, list[str]] = field(
        default_factory=lambda: {"sticks": [], "cylinders": [], "labels": []})

    def points(self) -> NDArray[np.float64]:
        """All points of the scene (for the view limits)."""
        parts = [p for p, _ in self.polygons] + [s for s, _ in self.sticks] + self.axes
        parts += [F[None, :3, 3] for F in self.frames] + self.tools
        return np.concatenate(parts) if parts else np.zeros((1, 3))


def term_label(name: str, surface: int | None) -> str:
    """The label of a term in LaTeX: ``R1`` on surface 2 is ``$R^{1}_{2}$``."""
    kind, number = name[0], name[1:]
    sub = f"_{{{surface}}}" if surface is not None else ""
    return f"${kind}^{{{number}}}{sub}$" if number else f"${kind}{sub}$"


def robot_scene(robot: Robot, q: ArrayLike | None = None, *, faces: bool = True
                ) -> RobotScene:
    """The scene of ``robot`` at joint values ``q`` (default: zeros). ``faces=False``
    leaves out the module shapes' polygons (a view that draws the shapes themselves,
    the web page); everything else, the labels' places too, is the same."""
    qa = np.zeros(robot.dof) if q is None else np.asarray(q, dtype=np.float64)
    if qa.shape != (robot.dof,) or not np.all(np.isfinite(qa)):
        raise ModelError(f"a picture needs {robot.dof} finite joint values, got shape {qa.shape}")
    model = robot.model
    by_name = {inst.name: inst for inst in robot.instances}
    unit = robot.units.length
    names = [i.module_type.name for i in robot.instances if i.module_type is not None]
    colours = type_colours(names)
    frames_of: dict[int, tuple[NDArray[np.float64], int]] = {}
    chains = []
    for b, branch in enumerate(model.branches):
        F = fk_all(model.chain(b), qa[list(model.joints(b))])
        chains.append(F)
        k = len(model.base)
        for index in branch.segments:
            frames_of.setdefault(index, (F, k))
            k += len(model.segments[index].steps)
    origins = np.concatenate([F[:, :3, 3] for F in chains])
    scale = max(float(np.ptp(origins, axis=0).max()), 1e-9)
    scene = RobotScene([], [], [], [], [chains[0][0]], [], [], scale)
    visual: dict[int, list[PlacedShape]] = {}
    for placed in robot.shape_model.visual():
        visual.setdefault(placed.segment, []).append(placed)
    centres: dict[str, list[NDArray[np.float64]]] = {}
    for index, seg in enumerate(model.segments):
        F, k = frames_of[index]
        inst = by_name[seg.instance]
        mt = inst.module_type
        colour = colours[mt.name] if mt is not None else KIND_COLOURS[inst.kind.value]
        mount, end = F[k + seg.lead], F[k + len(seg.steps)]
        scene.frames.append(end)
        jq = 0.0 if seg.joint is None else float(qa[seg.joint])
        drawn = visual.get(index, [])
        for placed in drawn:
            T = chains[placed.branch][placed.frame] @ placed.shape.matrix()
            shade = colour if placed.moving or not inst.is_joint else _darker(colour)
            if faces or placed.shape.kind != "mesh":
                polygons = shape_faces(placed.shape, T)
                centre = np.concatenate(polygons).mean(axis=0)
                if faces:
                    scene.polygons += [(face, shade) for face in polygons]
            else:  # the same point: the mean of the corners, moved with the shape
                centre = T[:3, :3] @ _mesh_centre(placed.shape) + T[:3, 3]
            centres.setdefault(seg.instance, []).append(centre)
        if faces and drawn and mt is not None and inst.dh is None and mt.kind.value == "D" \
                and has_box_layout(mt):
            for part in module_parts(mt, unit, jq):  # the rail of a linear axis
                if part.role == "rail":
                    corners = box_corners(part.size, mount, part.centre)
                    scene.polygons += [(face, (0.3, 0.3, 0.3)) for face in box_faces(corners)]
        if not drawn:
            path = [F[k][:3, 3]] + [F[k + s + 1][:3, 3] for s in range(len(seg.steps))]
            scene.sticks.append((np.array(path), colour))
            scene.owners["sticks"].append(seg.instance)
            centres.setdefault(seg.instance, []).append((path[0] + path[-1]) / 2)
        for s, step in enumerate(seg.steps):
            if joint_kind(step) is None:
                continue
            before, after = F[k + s], F[k + s + 1]
            point, axis = _axis_in_world(step, before, after)
            half = 0.045 * scale
            scene.axes.append(np.array([point - 2.2 * half * axis, point + 2.2 * half * axis]))
            if not drawn:
                scene.cylinders.append((point, axis, 0.022 * scale, half, colour,
                                        joint_kind(step) == "D"))
                scene.owners["cylinders"].append(seg.instance)
                centres[seg.instance][-1] = point
        if seg.part <= 1:
            where = np.mean(centres[seg.instance], axis=0)
            scene.labels.append((label_spot(where, scene),
                                 term_label(seg.instance, inst.term.surface)))
            scene.owners["labels"].append(seg.instance)
    for b, branch in enumerate(model.branches):
        F = chains[b]
        last = len(model.base) + sum(len(model.segments[i].steps) for i in branch.segments)
        scene.tools.append(np.array([F[last][:3, 3], F[-1][:3, 3]]))
        scene.frames.append(F[-1])
    return scene


def _darker(colour: tuple[float, float, float]) -> tuple[float, float, float]:
    return (0.75 * colour[0], 0.75 * colour[1], 0.75 * colour[2])


def _mesh_centre(shape: Shape) -> NDArray[np.float64]:
    """The mean of a mesh shape's triangle corners (as :func:`shape_faces` draws them)
    in the shape's own frame."""
    assert shape.mesh is not None
    return _corner_mean(shape.mesh, tuple(float(v) for v in shape.dims))


@functools.lru_cache(maxsize=256)
def _corner_mean(mesh_file: str, dims: tuple[float, ...]) -> NDArray[np.float64]:
    mesh = display_mesh(mesh_file, MESH_FACES)
    mean: NDArray[np.float64] = (mesh.vertices[mesh.faces] * np.array(dims)).reshape(
        -1, 3).mean(axis=0)
    return mean


def shape_faces(shape: Shape, T: NDArray[np.float64]) -> list[NDArray[np.float64]]:
    """The faces (each ``(k, 3)``, in the frame ``T`` is given in) of a shape posed at
    ``T``: a box's six, a cylinder's sides and caps, a sphere's quads, a mesh's
    triangles (simplified to at most :data:`MESH_FACES`,
    :func:`acdm.catalog.meshes.display_mesh`)."""
    d = shape.dims
    if shape.kind == "box":
        return box_faces(box_corners((d[0], d[1], d[2]), T, (0.0, 0.0, 0.0)))
    if shape.kind == "cylinder":
        a = np.linspace(0.0, 2 * np.pi, 17)
        ring = np.stack([d[0] * np.cos(a), d[0] * np.sin(a), np.zeros_like(a)], axis=1)
        lift = np.array([0.0, 0.0, d[1] / 2])
        bottom, top = ring - lift, ring + lift
        local = [np.array([bottom[i], bottom[i + 1], top[i + 1], top[i]]) for i in range(16)]
        local += [bottom[:-1], top[:-1]]
    elif shape.kind == "sphere":
        lat, lon = np.linspace(0, np.pi, 7), np.linspace(0, 2 * np.pi, 13)
        p = d[0] * np.stack([np.sin(lat)[:, None] * np.cos(lon), np.sin(lat)[:, None]
                             * np.sin(lon), np.cos(lat)[:, None] * np.ones_like(lon)], axis=-1)
        local = [np.array([p[i, j], p[i, j + 1], p[i + 1, j + 1], p[i + 1, j]])
                 for i in range(6) for j in range(12)]
    else:
        assert shape.mesh is not None
        mesh = display_mesh(shape.mesh, MESH_FACES)
        tris = mesh.vertices[mesh.faces] * np.array(d)
        return list(tris @ T[:3, :3].T + T[:3, 3])
    return [face @ T[:3, :3].T + T[:3, 3] for face in local]


def label_spot(pos: NDArray[np.float64], scene: RobotScene) -> NDArray[np.float64]:
    """``pos`` moved up until no earlier label is closer than 5 % of the robot's size."""
    out = np.array(pos, dtype=np.float64)
    for _ in range(20):
        if all(np.linalg.norm(out - p) >= 0.05 * scene.scale for p, _ in scene.labels):
            break
        out[2] += 0.06 * scene.scale
    return out


def _axis_in_world(step: Any, before: NDArray[np.float64], after: NDArray[np.float64]
                   ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """A point of the joint axis and its unit direction, in the base frame."""
    if isinstance(step, Revolute):
        p = np.array([float(v) for v in step.point])
        a = np.array([float(v) for v in step.axis])
        return before[:3, :3] @ p + before[:3, 3], before[:3, :3] @ (a / np.linalg.norm(a))
    if isinstance(step, Prismatic):
        a = np.array([float(v) for v in step.axis])
        return after[:3, 3], before[:3, :3] @ (a / np.linalg.norm(a))
    assert isinstance(step, MDH)
    return after[:3, 3], after[:3, 2]


def _cylinder(ax: Any, centre: NDArray[np.float64], axis: NDArray[np.float64], radius: float,
              half: float, colour: tuple[float, float, float], square: bool) -> None:
    helper = np.array([1.0, 0.0, 0.0]) if abs(axis[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    u = np.cross(axis, helper)
    u /= np.linalg.norm(u)
    v = np.cross(axis, u)
    angles = np.linspace(0, 2 * np.pi, 5 if square else 17) + (np.pi / 4 if square else 0)
    ring = np.cos(angles)[:, None] * u + np.sin(angles)[:, None] * v
    rim = radius * (np.sqrt(2) if square else 1.0) * ring
    bottom, top = centre - half * axis + rim, centre + half * axis + rim
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    sides = [np.array([bottom[i], bottom[i + 1], top[i + 1], top[i]])
             for i in range(len(angles) - 1)]
    ax.add_collection3d(Poly3DCollection([*sides, bottom, top], facecolors=colour,
                                         edgecolors=(0.15, 0.15, 0.15), linewidths=0.3,
                                         alpha=0.95), autolim=False)


#: The zoom of a 3D axes' box (matplotlib's ``set_box_aspect``).
ZOOM = 0.95


def draw_scene(ax: Any, scene: RobotScene, *, frames: bool = True, labels: bool = True,
               unit: str = "mm", view: str = "iso",
               bounds: NDArray[np.float64] | None = None) -> None:
    """Draw ``scene`` on a 3D axes with view ``view`` (one of :data:`VIEWS`); ``bounds``
    (``(2, 3)`` lower and upper corner) fixes the limits, e.g. for the frames of a GIF."""
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    if scene.polygons:  # the limits are set below (no autoscaling over ragged faces)
        ax.add_collection3d(Poly3DCollection(
            [p for p, _ in scene.polygons], facecolors=[c for _, c in scene.polygons],
            edgecolors=(0.1, 0.1, 0.1), linewidths=0.35, alpha=0.92), autolim=False)
    for line, colour in scene.sticks:
        ax.plot(line[:, 0], line[:, 1], line[:, 2], color=colour, linewidth=3.0,
                solid_capstyle="round")
    for cyl in scene.cylinders:
        _cylinder(ax, *cyl)
    for seg in scene.axes:
        ax.plot(seg[:, 0], seg[:, 1], seg[:, 2], color="k", linewidth=0.8, linestyle="-.")
    for seg in scene.tools:
        ax.plot(seg[:, 0], seg[:, 1], seg[:, 2], color=(0.2, 0.2, 0.2), linewidth=1.5)
        ax.scatter(*seg[1], color="k", s=8, depthshade=False)
    if frames:
        length = 0.07 * scene.scale
        for F in scene.frames:
            for i, c in enumerate(("tab:red", "tab:green", "tab:blue")):
                tip = F[:3, 3] + length * F[:3, i]
                ax.plot(*zip(F[:3, 3], tip, strict=True), color=c, linewidth=1.0)
    pts = scene.points() if bounds is None else np.asarray(bounds)
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    pad = 0.06 * scene.scale
    lo, hi = lo - pad, hi + pad
    least = 0.35 * float((hi - lo).max())  # keep slender robots readable
    mid, half = (lo + hi) / 2, np.maximum((hi - lo) / 2, least / 2)
    lo, hi = mid - half, mid + half
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_zlim(lo[2], hi[2])
    ax.set_box_aspect(tuple(float(v) for v in (hi - lo)), zoom=ZOOM)
    elev, azim = VIEWS[view]
    ax.view_init(elev=elev, azim=azim)
    ax.set_proj_type("ortho")
    for name, axis in (("x", ax.xaxis), ("y", ax.yaxis), ("z", ax.zaxis)):
        axis.set_label_text(f"{name} [{unit}]", fontsize=7)
    ax.tick_params(labelsize=6, pad=0)
    if view == "top":
        ax.set_zticks([])
        ax.set_zlabel("")
    elif view == "front":
        ax.set_yticks([])
        ax.set_ylabel("")
    elif view == "side":
        ax.set_xticks([])
        ax.set_xlabel("")
    ax.set_title(view, fontsize=9)
    if labels:
        draw_labels(ax, scene)


def draw_labels(ax: Any, scene: RobotScene) -> None:
    """The scene's labels on its 3D axes (limits and view already set), placed in the
    picture so that none covers another (:func:`acdm.viz.labels.place_labels`)."""
    from acdm.viz.labels import place_labels, projected

    if scene.labels:
        place_labels(ax, projected(ax, [p for p, _ in scene.labels]),
                     [t for _, t in scene.labels], fontsize=8, gid="module-label")


def plot_robot(robot: Robot | RobotBase, q: ArrayLike | None = None, *,
               views: Sequence[str] = ("iso",), frames: bool = True, labels: bool = True,
               title: str | None = None, size_in: float = 4.5, dpi: int = 150,
               scene: RobotScene | None = None) -> Figure:
    """A figure of ``robot`` at ``q`` with one 3D subplot per view (``scene``: draw
    this scene instead of :func:`robot_scene`'s, e.g. a closed chain's)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    bad = [v for v in views if v not in VIEWS]
    if bad or not views:
        raise ModelError(f"unknown view {bad[0] if bad else '(none)'!r}; views: "
                         f"{', '.join(VIEWS)}")
    if scene is None:
        scene = robot_scene(cast("Robot", robot), q)
    n = len(views)
    cols = n if n < 4 else 2
    rows = (n + cols - 1) // cols
    fig = Figure(figsize=(size_in * cols, size_in * rows + 0.4), dpi=dpi)
    FigureCanvasAgg(fig)
    for i, view in enumerate(views):
        ax = fig.add_subplot(rows, cols, i + 1, projection="3d")
        draw_scene(ax, scene, frames=frames, labels=False, unit=robot.units.length, view=view)
    fig.suptitle(title if title is not None else f"{robot.name}:  {robot.expression}",
                 fontsize=10)
    fig.subplots_adjust(left=0.02, right=0.97, bottom=0.07, top=0.9, wspace=0.08, hspace=0.12)
    fit_axis_titles(fig, zoom=ZOOM)
    if labels:  # once the axes are final, where the labels land is known
        for ax in fig.axes:
            draw_labels(ax, scene)
    return fig


def save_robot_plot(robot: Robot, path: str | Path, q: ArrayLike | None = None, *,
                    views: Sequence[str] = ("iso",), frames: bool = True, labels: bool = True,
                    title: str | None = None, dpi: int = 150) -> Path:
    """Write the picture to ``path`` (``.png`` or ``.svg``; the format from the suffix)."""
    target = Path(path)
    if target.suffix.lower() not in (".png", ".svg", ".pdf"):
        raise ModelError(f"picture file {str(target)!r} must end in .png, .svg or .pdf")
    fig = plot_robot(robot, q, views=views, frames=frames, labels=labels, title=title, dpi=dpi)
    target.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(target, dpi=dpi, metadata=file_metadata(target))
    return target


def file_metadata(target: Path) -> dict[str, Any]:
    """Metadata without dates, so that the same picture gives the same bytes."""
    suffix = target.suffix.lower()
    if suffix == ".svg":
        return {"Date": None}
    if suffix == ".pdf":
        return {"CreationDate": None, "ModDate": None}
    return {"Software": None}


def save_robot_gif(robot: Robot, t: ArrayLike, q: ArrayLike, path: str | Path, *,
                   max_frames: int = 60, view: str = "iso", size_in: float = GIF_SIZE_IN,
                   dpi: int = GIF_DPI, labels: bool = False, progress: bool | None = False
                   ) -> Path:
    """An animated GIF of the robot (module boxes, as :func:`plot_robot`) moving through
    joint values ``q`` ``(N, dof)`` at times ``t`` ``(N,)`` s; at most ``max_frames``
    evenly spread frames, played at about real time; fixed limits over the motion.
    ``size_in · dpi`` pixels square (640 by default), ticks at a readable size
    (:func:`gif_axes`)."""
    from matplotlib.animation import PillowWriter
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from tqdm import tqdm

    from acdm.viz.animation import frame_indices

    times = np.asarray(t, dtype=np.float64)
    qa = np.atleast_2d(np.asarray(q, dtype=np.float64))
    if qa.shape[0] == 0 or times.shape != (qa.shape[0],):
        raise ModelError(f"need one time per sample and at least one sample, got {times.shape} "
                         f"times and {qa.shape[0]} samples")
    target = Path(path)
    if target.suffix.lower() != ".gif":
        raise ModelError(f"animation file {str(target)!r} must end in .gif")
    picks = frame_indices(qa.shape[0], max_frames)
    scenes = [robot_scene(robot, qa[k]) for k in picks]
    every = np.concatenate([sc.points() for sc in scenes])
    bounds = np.stack([every.min(axis=0), every.max(axis=0)])
    for sc in scenes:
        sc.scale = scenes[0].scale
    fig = Figure(figsize=(size_in, size_in), dpi=dpi)
    FigureCanvasAgg(fig)
    ax = fig.add_subplot(projection="3d")
    duration = float(times[-1] - times[0])
    fps = round(float(np.clip(len(picks) / duration, 2, 25))) if duration > 0 else 2
    target.parent.mkdir(parents=True, exist_ok=True)
    writer = PillowWriter(fps=fps)
    with writer.saving(fig, str(target), dpi):
        for sc, k in tqdm(list(zip(scenes, picks, strict=True)), desc="GIF", unit="frame",
                          leave=False, disable=None if progress is None else not progress):
            ax.cla()
            draw_scene(ax, sc, frames=False, labels=labels, unit=robot.units.length, view=view,
                       bounds=bounds)
            gif_axes(ax)
            ax.set_title(f"{robot.name}   t = {times[k]:.2f} s", fontsize=11)
            writer.grab_frame()
    return target
