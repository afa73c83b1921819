"""A 3D picture of a robot at a pose (matplotlib, Agg): module boxes, joint axes, frames.

What is drawn (docs/pictures.md) is the robot's scene (:func:`acdm.scene.robot.robot_scene`,
the one the web page shows too): each module's shapes as polygons (meshes as triangles,
at most :data:`MESH_FACES`), coloured by module type, what is fixed to a joint module's
mount darker, a linear axis's rail; sticks and joint bodies for instances without shapes;
every joint axis as a dash-dotted line; optionally the frames (x red, y green, z blue) of
the base, every instance's output and the tools; labels with the ACDM names (``R¹₂`` is
written ``$R^{1}_{2}$``). Several views (``iso``, ``front`` (looking along +y), ``side``
(along −x), ``top``) as subplots, orthographic, equal aspect.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any, cast

import numpy as np
from numpy.typing import ArrayLike, NDArray

from acdm.errors import ModelError
from acdm.scene.model import MESH_FACES, RobotScene, label_spot, term_label
from acdm.scene.robot import robot_scene as posed_scene
from acdm.viz.animation import GIF_DPI, GIF_SIZE_IN, gif_axes
from acdm.viz.faces import scene_faces, shape_faces
from acdm.viz.labels import fit_axis_titles

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from acdm.robot import Robot
    from acdm.robots.base import RobotBase

__all__ = ["MESH_FACES", "VIEWS", "RobotScene", "draw_labels", "draw_scene", "file_metadata",
           "label_spot", "plot_robot", "robot_scene", "save_robot_gif", "save_robot_plot",
           "shape_faces", "term_label"]

def robot_scene(robot: Robot, q: ArrayLike | None = None, *, faces: bool = True
                ) -> RobotScene:
    """The robot's scene at ``q`` (:func:`acdm.scene.robot.robot_scene`, the page's
    too) with its shapes' and rails' faces as polygons, what the picture draws
    (``faces=False``: without them).

    Raises:
        ModelError: ``q`` is not ``robot.dof`` finite values.
    """
    scene = posed_scene(robot, q)
    if faces:
        scene.polygons += scene_faces(scene)
    return scene


#: View name → (elevation, azimuth) in degrees.
VIEWS = {"iso": (24.0, -52.0), "front": (0.0, -90.0), "side": (0.0, 0.0), "top": (90.0, -90.0)}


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
