"""A reconfiguration plan as one picture per step, for the bench (``acdm diff --pictures
DIR``): ``step-00-before.png``, ``step-01.png`` … (the robot after each step, titled
with that step's numbered actions), ``step-NN-after.png`` (the wanted robot) and the
whole strip (``strip.png``, :mod:`acdm.viz.plan_strip`), all drawn by the strip's code
at q = 0 in one common box so that sizes compare.
"""

from __future__ import annotations

import textwrap
from pathlib import Path
from typing import TYPE_CHECKING

from acdm.viz.plan_strip import _common_bounds, _draw_panel, _scene, save_plan_strip

if TYPE_CHECKING:
    from acdm.description import RobotDescription
    from acdm.reconfig.api import Reconfiguration

__all__ = ["save_plan_pictures"]


def save_plan_pictures(plan: Reconfiguration, folder: str | Path, *, dpi: int = 110
                       ) -> list[Path]:
    """Write the pictures of ``plan`` into ``folder`` (created); return their paths."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    out = Path(folder)
    out.mkdir(parents=True, exist_ok=True)
    panels: list[tuple[str, str, RobotDescription | None]] = [
        ("step-00-before.png", f"before: {plan.source.name}", plan.source)]
    k = 0
    for n, step in enumerate(plan.steps, start=1):
        lines = []
        for op in step.operations:
            k += 1
            lines.append(f"{k}. {op.text}")
        panels.append((f"step-{n:02d}.png", "\n".join(lines), step.robot))
    panels.append((f"step-{len(plan.steps) + 1:02d}-after.png", f"after: {plan.target.name}",
                   plan.target))
    scenes = [_scene(d) for _, _, d in panels]
    bounds = _common_bounds(scenes)
    unit = plan.source.units.length
    paths = []
    for (name, title, d), scene in zip(panels, scenes, strict=True):
        fig = Figure(figsize=(5.0, 5.4), dpi=dpi)
        FigureCanvasAgg(fig)
        ax = fig.add_subplot(1, 1, 1, projection="3d")
        _draw_panel(ax, scene, d, unit, bounds)
        wrapped = "\n".join(w for line in title.split("\n") for w in textwrap.wrap(line, 60))
        ax.set_title(wrapped + ("" if d is None else f"\nrobot: {d.expression}"), fontsize=8)
        fig.subplots_adjust(left=0.02, right=0.98, bottom=0.03, top=0.85)
        fig.savefig(out / name, dpi=dpi)
        paths.append(out / name)
    paths.append(save_plan_strip(plan, out / "strip.png", dpi=dpi))
    return paths
