"""Pictures of a robot moving among obstacles towards goal poses: an animated GIF of
the whole motion, and one still of the robot at chosen times (ghosted) with text beside.

The inputs are plain: a robot, times ``t`` (s) and joint values ``q`` ``(N, dof)`` (rad,
the robot's length unit for displacement joints), and a :class:`~acdm.viz.world_scene.World`
(base pose, obstacles, goal poses). What is drawn: :mod:`acdm.viz.world_scene`.
``acdm animate TASK --solution S.json`` feeds them from a CoBRA task and solution.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from acdm.errors import ModelError
from acdm.scene.model import RobotScene
from acdm.viz.robot_plot import file_metadata
from acdm.viz.world_scene import (
    ViewBox,
    World,
    draw_world,
    obstacle_faces,
    robot_in_world,
    tool_paths,
    view_box,
)

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from acdm.robot import Robot

__all__ = ["GHOST_ALPHA", "q_at", "save_solution_gif", "save_solution_still"]

Array = NDArray[np.float64]

#: Opacity of the robots in a still (several overlap).
GHOST_ALPHA = 0.35
#: Opacity of the robot in a GIF frame.
ROBOT_ALPHA = 0.92
#: Pictures are laid out at this resolution (pixels per inch).
DPI = 100


def _motion(robot: Robot, t: ArrayLike, q: ArrayLike) -> tuple[Array, Array]:
    times = np.asarray(t, dtype=np.float64).reshape(-1)
    qa = np.atleast_2d(np.asarray(q, dtype=np.float64))
    if qa.shape[0] == 0 or times.shape != (qa.shape[0],) or qa.shape[1] != robot.dof:
        raise ModelError(f"need one time per sample and {robot.dof} joint values per sample, "
                         f"got {times.shape[0]} times and q of shape {qa.shape}")
    if not (np.all(np.isfinite(times)) and np.all(np.isfinite(qa))):
        raise ModelError("times and joint values must be finite")
    if times.shape[0] > 1 and not np.all(np.diff(times) > 0):
        raise ModelError("times must increase strictly")
    return times, qa


def q_at(t: Array, q: Array, times: ArrayLike) -> Array:
    """Joint values at ``times`` (s), linear between the samples ``(t, q)`` and held at
    the ends: ``(len(times), dof)``.

    >>> q_at(np.array([0.0, 1.0]), np.array([[0.0], [2.0]]), [0.25, 3.0]).tolist()
    [[0.5], [2.0]]
    """
    at = np.asarray(times, dtype=np.float64).reshape(-1)
    return np.stack([np.interp(at, t, q[:, j]) for j in range(q.shape[1])], axis=1)


@dataclass(frozen=True)
class _Layout:
    """What every picture of a motion draws, in the world frame: the robot's scenes at
    the times drawn, the obstacle faces, goal poses and paths, the tool paths, and the
    view box that holds them."""

    scenes: list[RobotScene]
    obstacles: list[list[Array]]
    goals: list[tuple[str, Array]]
    goal_lines: list[Array]
    tool_paths: list[Array]
    box: ViewBox
    unit: str

    @classmethod
    def of(cls, robot: Robot, t: Array, q: Array, at: ArrayLike, world: World) -> _Layout:
        base = np.asarray(world.base, dtype=np.float64)
        scenes = [robot_in_world(robot, qk, base) for qk in q_at(t, q, at)]
        goals, lines, paths = world.goal_poses(), world.goal_lines(), tool_paths(robot, q, base)
        unit = robot.units.length
        obstacles = obstacle_faces(world.obstacles, unit, base)
        box = view_box(np.concatenate([sc.points() for sc in scenes] + paths + lines
                                      + [T[None, :3, 3] for _, T in goals]), obstacles)
        return cls(scenes, obstacles, goals, lines, paths, box, unit)

    def draw(self, ax: Any, robots: Sequence[tuple[RobotScene, float]], view: str) -> None:
        draw_world(ax, robots, self.obstacles, self.goals, self.tool_paths, self.box,
                   goal_lines=self.goal_lines, unit=self.unit, view=view)


def _figure(size_px: tuple[int, int]) -> Figure:
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    width, height = size_px
    if width < 100 or height < 100:
        raise ModelError(f"a picture needs at least 100×100 pixels, got {width}×{height}")
    fig = Figure(figsize=(width / DPI, height / DPI), dpi=DPI)
    FigureCanvasAgg(fig)
    return fig


def _suffix(path: str | Path, allowed: tuple[str, ...], what: str) -> Path:
    target = Path(path)
    if target.suffix.lower() not in allowed:
        raise ModelError(f"{what} {str(target)!r} must end in {' or '.join(allowed)}")
    target.parent.mkdir(parents=True, exist_ok=True)
    return target


def save_solution_gif(robot: Robot, t: ArrayLike, q: ArrayLike, path: str | Path, *,
                      world: World | None = None, title: str = "", frames: int = 60,
                      size_px: tuple[int, int] = (640, 640), view: str = "iso",
                      progress: bool | None = False) -> Path:
    """An animated GIF of ``robot`` following ``(t, q)`` among ``world``'s obstacles and
    goals.

    Args:
        robot: The robot (shapes as its scene, :func:`~acdm.scene.robot.robot_scene`, holds them).
        t: ``(N,)`` times, s, strictly increasing.
        q: ``(N, dof)`` joint values (rad; the robot's length unit for D joints).
        path: The ``.gif`` to write.
        world: Base pose, obstacles and goals (default: none, base frame).
        title: The first title line; each frame adds ``t = … s of … s``.
        frames: Exactly this many frames, at evenly spaced times from ``t[0]`` to
            ``t[-1]`` (joint values interpolated linearly), played in about real time.
        size_px: ``(width, height)`` of the GIF, pixels.
        view: One of :data:`~acdm.viz.robot_plot.VIEWS`.
        progress: A progress bar on standard error (``None``: when it is a terminal).

    Returns:
        The file written.
    """
    from matplotlib.animation import PillowWriter
    from tqdm import tqdm

    from acdm.viz.animation import gif_axes

    times, qa = _motion(robot, t, q)
    if frames < 2:
        raise ModelError(f"an animation needs at least 2 frames, got {frames}")
    target = _suffix(path, (".gif",), "animation file")
    at = np.linspace(times[0], times[-1], frames)
    lay = _Layout.of(robot, times, qa, at, world or World())
    fig = _figure(size_px)
    ax = fig.add_axes((0.0, 0.0, 1.0, 0.9), projection="3d")
    duration = float(times[-1] - times[0])
    fps = round(float(np.clip(frames / duration, 1, 25))) if duration > 0 else 2
    writer = PillowWriter(fps=fps)
    with writer.saving(fig, str(target), DPI):
        for scene, tk in tqdm(list(zip(lay.scenes, at, strict=True)), desc="GIF",
                              unit="frame", leave=False,
                              disable=None if progress is None else not progress):
            ax.cla()
            lay.draw(ax, [(scene, ROBOT_ALPHA)], view)
            gif_axes(ax)
            ax.set_title("")
            fig.suptitle(f"{title}\nt = {tk:.2f} s of {times[-1]:.2f} s".lstrip("\n"),
                         fontsize=10, y=0.98)
            writer.grab_frame()
    return target


def save_solution_still(robot: Robot, t: ArrayLike, q: ArrayLike, path: str | Path, *,
                        at: Sequence[float] = (), world: World | None = None,
                        title: str = "", text: Sequence[str] = (),
                        size_px: tuple[int, int] = (1000, 620), view: str = "iso") -> Path:
    """One picture: ``robot`` at each time of ``at`` (ghosted, joint values interpolated
    in ``(t, q)``), the tool's whole path, ``world``'s obstacles and goals, and
    ``text`` beside the view.

    Args:
        robot: The robot.
        t: ``(N,)`` times, s, strictly increasing.
        q: ``(N, dof)`` joint values.
        path: ``.png``, ``.svg`` or ``.pdf``.
        at: Times (s) to draw the robot at (none: the first and the last sample).
        world: Base pose, obstacles and goals.
        title: The picture's title.
        text: Text beside the view (one entry a line).
        size_px: ``(width, height)``, pixels (at 100 dpi for ``.svg``/``.pdf``).
        view: One of :data:`~acdm.viz.robot_plot.VIEWS`.

    Returns:
        The file written.
    """
    times, qa = _motion(robot, t, q)
    target = _suffix(path, (".png", ".svg", ".pdf"), "picture file")
    when = list(at) if len(at) else [float(times[0]), float(times[-1])]
    lay = _Layout.of(robot, times, qa, when, world or World())
    fig = _figure(size_px)
    ax = fig.add_axes((0.0, 0.0, 0.66, 0.92), projection="3d")
    lay.draw(ax, [(sc, GHOST_ALPHA) for sc in lay.scenes], view)
    ax.set_title("")
    fig.suptitle(title, fontsize=10, y=0.98)
    fig.text(0.67, 0.88, "\n".join(text), va="top", ha="left", fontsize=8.5,
             family="monospace", linespacing=1.4)
    fig.savefig(target, dpi=DPI, metadata=file_metadata(target))
    return target

