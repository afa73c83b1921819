"""A reconfiguration plan as a strip of pictures: before, the robot after each step,
after (the wanted robot), all at q = 0 in one common box so that sizes compare.

Closed chains are not drawn by :mod:`acdm.viz.robot_plot`; their panels say so.
"""

from __future__ import annotations

import textwrap
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from acdm.errors import AcdmError, ModelError
from acdm.robots.serial import Robot
from acdm.scene.model import RobotScene
from acdm.viz.robot_plot import draw_scene, robot_scene

if TYPE_CHECKING:
    from numpy.typing import NDArray

    from acdm.description import RobotDescription
    from acdm.reconfig.api import Reconfiguration

__all__ = ["save_plan_strip"]


def _scene(description: RobotDescription | None) -> RobotScene | None:
    if description is None:  # nothing on the base
        return None
    try:
        return robot_scene(Robot(description))
    except AcdmError:  # a closed chain (or a model the picture cannot draw)
        return None


def _common_bounds(scenes: list[RobotScene | None]) -> NDArray[np.float64] | None:
    """The ``(2, 3)`` box (lower, upper corner) around every drawn scene, so that the
    panels of one plan compare in size; ``None`` when nothing is drawn."""
    drawn = [s for s in scenes if s is not None]
    if not drawn:
        return None
    pts = np.concatenate([s.points() for s in drawn])
    return np.stack([pts.min(axis=0), pts.max(axis=0)])


def _draw_panel(ax: Any, scene: RobotScene | None, description: RobotDescription | None,
                unit: str, bounds: NDArray[np.float64] | None) -> None:
    """Draw one panel of a plan: ``scene`` at q = 0 in the common ``bounds`` (``(2, 3)``,
    robot length ``unit``), or, without a scene, what stands there instead (nothing on
    the base when ``description`` is ``None``, else a closed chain, which is not drawn)."""
    if scene is None:
        ax.set_axis_off()
        ax.text2D(0.5, 0.5, "nothing on the base" if description is None else
                  "closed chain\n(not drawn)", ha="center", va="center",
                  transform=ax.transAxes)
    else:
        draw_scene(ax, scene, frames=False, labels=True, unit=unit, bounds=bounds)


def save_plan_strip(plan: Reconfiguration, path: str | Path, *, columns: int = 4,
                    dpi: int = 110) -> Path:
    """Write the strip of ``plan`` to ``path`` (PNG or SVG); return the path."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    target = Path(path)
    if target.suffix.lower() not in (".png", ".svg"):
        raise ModelError(f"picture file {str(target)!r} must end in .png or .svg")
    panels: list[tuple[str, RobotDescription | None]] = [
        ("before: " + plan.source.name, plan.source)]
    for k, step in enumerate(plan.steps, start=1):
        what = "; ".join(op.text for op in step.operations)
        panels.append((f"{k}. {what}", step.robot))
    panels.append(("after: " + plan.target.name, plan.target))
    scenes = [_scene(d) for _, d in panels]
    bounds = _common_bounds(scenes)
    cols = max(1, min(columns, len(panels)))
    rows = (len(panels) + cols - 1) // cols
    fig = Figure(figsize=(3.4 * cols, 3.9 * rows + 0.5), dpi=dpi)
    FigureCanvasAgg(fig)
    unit = plan.source.units.length
    for i, ((title, d), scene) in enumerate(zip(panels, scenes, strict=True)):
        ax = fig.add_subplot(rows, cols, i + 1, projection="3d")
        _draw_panel(ax, scene, d, unit, bounds)
        ax.set_title("\n".join(textwrap.wrap(title, 38)[:4])
                     + ("" if d is None else f"\n{d.expression}"), fontsize=7)
    counts = ", ".join(f"{n} {k}" for k, n in plan.counts().items() if n) or "no operation"
    fig.suptitle(f"{plan.source.name} → {plan.target.name}: {counts}, cost {plan.cost:g}",
                 fontsize=10)
    fig.subplots_adjust(left=0.02, right=0.98, bottom=0.03, top=0.9, wspace=0.1, hspace=0.45)
    target.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(target, dpi=dpi)
    return target
