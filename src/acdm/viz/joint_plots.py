"""A picture of a simulated motion: every joint's angle, speed and torque against its
limits (PNG, matplotlib's Agg backend, no display needed).

One column per joint, three rows: joint value with its range, joint speed with its
speed limit, torque (force for D) with the rated (dashed) and peak (dotted) values.
Limits are drawn as dashed lines; samples that fail a check of that row are marked
with red crosses; the time of an IK failure is a red vertical line.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from acdm.motion.simulate import SimulationResult

__all__ = ["plot_joints"]

_LIMIT: dict[str, Any] = {"color": "0.35", "linestyle": "--", "linewidth": 1.0}
_PEAK: dict[str, Any] = {"color": "0.55", "linestyle": ":", "linewidth": 1.0}
_FAIL: dict[str, Any] = {"color": "red", "marker": "x", "linestyle": "none", "markersize": 5}


def _units(kind: str, length: str) -> tuple[str, str, str]:
    if kind == "R":
        return "rad", "rad/s", "N·m"
    return length, f"{length}/s", "N"


def _hlines(ax: Any, values: list[float], style: dict[str, Any]) -> None:
    for v in values:
        if np.isfinite(v):
            ax.axhline(v, **style)


def plot_joints(result: SimulationResult, path: str | Path, *, title: str = "",
                dpi: int = 100) -> Path:
    """Draw ``result`` into a PNG at ``path`` (parent directories created); return it.

    Args:
        result: A simulated motion.
        path: Output file (``.png``).
        title: Figure title (default: the profile and the verdict).
        dpi: Resolution.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from matplotlib.lines import Line2D

    tr = result.trajectory
    n = len(result.names)
    cols = max(n, 1)
    fig = Figure(figsize=(2.9 * cols + 0.6, 7.6), dpi=dpi, layout="constrained")
    FigureCanvasAgg(fig)  # render with Agg, whatever pyplot's backend is
    axes = fig.subplots(3, cols, squeeze=False, sharex=True)
    fails = (result.out_of_range, result.over_speed, result.over_torque)
    data = (tr.q, tr.qd, result.tau)
    for j, name in enumerate(result.names):
        units = _units(result.kinds[j], result.length_unit)
        limits = ([result.lower[j], result.upper[j]], [-result.max_speed[j], result.max_speed[j]],
                  [-result.rated[j], result.rated[j]])
        for row, (label, values) in enumerate(zip(("q", "q̇", "τ" if result.kinds[j] == "R"
                                                   else "F"), data, strict=True)):
            ax = axes[row, j]
            ax.plot(tr.t, values[:, j], color="C0", linewidth=1.5)
            _hlines(ax, limits[row], _LIMIT)
            if row == 2:
                _hlines(ax, [-result.peak[j], result.peak[j]], _PEAK)
                ratio = result.torque_ratio[:, j]
                if ratio.size and not np.all(np.isnan(ratio)):
                    ax.set_title(f"peak {np.nanmax(ratio):.0%} of rated", fontsize=8,
                                 loc="right")
                else:
                    ax.set_title("ratings unknown", fontsize=8, loc="right")
            bad = fails[row][:, j]
            if bad.any():
                ax.plot(tr.t[bad], values[bad, j], **_FAIL)
            if result.ik_time is not None:
                ax.axvline(result.ik_time, color="red", linewidth=1.2)
            ax.set_ylabel(f"{label} [{units[row]}]")
            ax.grid(True, alpha=0.3)
            if row == 0:
                ax.set_title(name, fontweight="bold", loc="left")
            if row == 2:
                ax.set_xlabel("t [s]")
    verdict = "OK" if result.ok else "FAIL"
    fig.suptitle(title or f"{tr.profile} motion, {result.trajectory.duration:.3g} s — "
                 f"{verdict} (torque vs {result.torque_limit})", fontsize=12)
    handles = [Line2D([], [], color="C0", linewidth=1.5, label="value"),
               Line2D([], [], **_LIMIT, label="limit (range, speed, rated)"),
               Line2D([], [], **_PEAK, label="peak torque / force"),
               Line2D([], [], **_FAIL, label="failing sample")]
    if result.ik_time is not None:
        handles.append(Line2D([], [], color="red", linewidth=1.2, label="IK failed"))
    fig.legend(handles=handles, loc="outside lower center", ncol=len(handles), fontsize=9)
    target = Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(target, format="png")
    return target
