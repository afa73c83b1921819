"""An animated stick figure of the robot moving (GIF, matplotlib + Pillow, Agg).

Each frame draws the output frame origins of every module instance (and between the
joints of a module with several; :func:`~acdm.kinematics.forward.fkine_segments`)
joined to the frame they are mounted on, the
tool point of every end effector, and the whole tool path as a faint line. At most
``max_frames`` samples are drawn (evenly spread), played back in about real time.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from tqdm import tqdm

from acdm.errors import ModelError
from acdm.kinematics.forward import fkine_segments
from acdm.robots.closed import ParallelRobot

if TYPE_CHECKING:
    from acdm.robot import Robot

__all__ = ["GIF_DPI", "GIF_SIZE_IN", "MAX_FRAMES", "animate", "frame_indices", "gif_axes"]

#: Default (and recommended) largest number of frames.
MAX_FRAMES = 60


def frame_indices(samples: int, max_frames: int = MAX_FRAMES) -> list[int]:
    """Evenly spread sample indices, first and last included, at most ``max_frames``.

    >>> frame_indices(5, 3), frame_indices(2, 60)
    ([0, 2, 4], [0, 1])
    """
    if max_frames < 1:
        raise ModelError(f"max_frames must be at least 1, got {max_frames}")
    if samples <= max_frames:
        return list(range(samples))
    return sorted({round(float(v)) for v in np.linspace(0, samples - 1, max_frames)})


def _skeleton(robot: Robot | ParallelRobot, qa: NDArray[np.float64], picks: list[int]
              ) -> tuple[NDArray[np.float64], NDArray[np.float64], list[tuple[int, int]],
                         list[int]]:
    """Joint points of the picked samples ``(F, n + 1, 3)``, tool points of every sample
    ``(N, b, 3)``, the point pairs to join and each tool's point. A closed chain draws its
    spanning tree and a line closing each loop it cuts."""
    if isinstance(robot, ParallelRobot):
        from acdm.parallel.spanning import spanning_tree

        mech = robot.mechanism
        names = [i.name for i in robot.instances]
        origins = np.stack([mech.fkine_all(qa[k])[:, :3, 3] for k in picks])
        tools = np.stack([np.stack([T[:3, 3] for T in mech.poses(mech.assembly(q))[1].values()])
                          for q in qa])
        tree = spanning_tree(robot.model)
        segs = tree.model.segments
        pairs = [(0 if g.parent is None else names.index(segs[g.parent].instance) + 1,
                  names.index(g.instance) + 1) for g in segs]
        pairs += [(names.index(segs[w.end].instance) + 1,
                   names.index(robot.model.platforms[w.platform]) + 1) for w in tree.welds]
        lasts = [names.index(ee) + 1 for ee in robot.end_effectors]
        return origins, tools, pairs, lasts
    origins = fkine_segments(robot.model, qa[picks])[..., :3, 3]  # (F, segments + 1, 3)
    tools = np.stack([robot.fkine(qa, ee)[..., :3, 3] for ee in range(len(robot.end_effectors))],
                     axis=1) if not robot.model.is_serial else robot.fkine(qa)[:, None, :3, 3]
    pairs = [(0 if s.parent is None else s.parent + 1, i + 1)
             for i, s in enumerate(robot.model.segments)]
    lasts = [b.segments[-1] + 1 for b in robot.model.branches]
    return origins, tools, pairs, lasts


#: A GIF's size (inches) and resolution: 6.4 in at 100 dpi is 640 pixels square.
GIF_SIZE_IN = 6.4
GIF_DPI = 100


def gif_axes(ax: Any) -> None:
    """Ticks and axis titles of an animation's 3D axes at a size that a GIF of
    :data:`GIF_SIZE_IN` inches still shows readably: 8 pt (11 px at 100 dpi), at most
    four ticks per axis so their numbers do not crowd."""
    from matplotlib.ticker import MaxNLocator

    for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
        if axis.get_ticklocs().size:  # a view's hidden axis keeps no ticks
            axis.set_major_locator(MaxNLocator(4))
        axis.label.set_fontsize(9)
    ax.tick_params(labelsize=8, pad=1)


def animate(robot: Robot | ParallelRobot, t: ArrayLike, q: ArrayLike, path: str | Path, *,
            max_frames: int = MAX_FRAMES, size_in: float = GIF_SIZE_IN, dpi: int = GIF_DPI,
            progress: bool = False, title: str = "") -> Path:
    """Write a GIF of the robot at joint values ``q`` ``(N, dof)`` at times ``t`` ``(N,)``.

    Args:
        robot: The robot.
        t: Sample times, s.
        q: Joint values per sample.
        path: Output file (``.gif``); parent directories are created.
        max_frames: Most frames drawn.
        size_in: Figure size (inches, square).
        dpi: Resolution (the GIF is ``size_in·dpi`` pixels square, 640 by default).
        progress: Show a progress bar (stderr).
        title: Title above the time stamp (default: the robot's name).
    """
    from matplotlib.animation import PillowWriter
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    times = np.asarray(t, dtype=np.float64)
    qa = np.atleast_2d(np.asarray(q, dtype=np.float64))
    if qa.shape[0] == 0 or times.shape != (qa.shape[0],):
        raise ModelError(f"need one time per sample and at least one sample, got {times.shape} "
                         f"times and {qa.shape[0]} samples")
    picks = frame_indices(qa.shape[0], max_frames)
    origins, tools, parents, lasts = _skeleton(robot, qa, picks)
    everything = np.concatenate([origins.reshape(-1, 3), tools.reshape(-1, 3)])
    centre = (everything.max(0) + everything.min(0)) / 2
    half = max(float((everything.max(0) - everything.min(0)).max()) / 2, 1e-9) * 1.1

    fig = Figure(figsize=(size_in, size_in), dpi=dpi)
    FigureCanvasAgg(fig)
    ax = fig.add_subplot(projection="3d")
    duration = float(times[-1] - times[0])
    fps = round(float(np.clip(len(picks) / duration, 2, 25))) if duration > 0 else 2
    target = Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    writer = PillowWriter(fps=fps)
    unit = robot.units.length
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_zlim(centre[2] - half, centre[2] + half)
    ax.set_box_aspect((1, 1, 1))
    for axis, name in zip("xyz", ("set_xlabel", "set_ylabel", "set_zlabel"), strict=True):
        getattr(ax, name)(f"{axis} [{unit}]")
    gif_axes(ax)
    for b in range(tools.shape[1]):  # the whole tool path, faint
        ax.plot(tools[:, b, 0], tools[:, b, 1], tools[:, b, 2], color="C1", linewidth=0.8,
                alpha=0.4)
    links = [ax.plot([], [], [], color="C0", linewidth=3)[0] for _ in parents]
    tips = [ax.plot([], [], [], color="C1", linewidth=2)[0] for _ in lasts]
    joints = ax.plot([], [], [], color="k", marker="o", markersize=3, linestyle="none")[0]
    with writer.saving(fig, str(target), dpi):
        for f, k in enumerate(tqdm(picks, desc="GIF", disable=not progress, leave=False,
                                   unit="frame")):
            pts = origins[f]
            for line, (p, i) in zip(links, parents, strict=True):
                seg = np.stack([pts[p], pts[i]])
                line.set_data_3d(seg[:, 0], seg[:, 1], seg[:, 2])
            for line, (b, last) in zip(tips, enumerate(lasts), strict=True):
                tip = np.stack([pts[last], tools[k, b]])
                line.set_data_3d(tip[:, 0], tip[:, 1], tip[:, 2])
            joints.set_data_3d(pts[:, 0], pts[:, 1], pts[:, 2])
            ax.set_title(f"{title or robot.name}   t = {times[k]:.2f} s", fontsize=11)
            writer.grab_frame()
    return target
