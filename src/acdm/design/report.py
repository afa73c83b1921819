"""What a design search hands back: the ranked table, the Pareto plot, robot files.

The robot files are ordinary robot files (``acdm model FILE`` reads them): the
candidate's expression, one module type per instance, the inventory's units, user
catalogs (paths relative to the file) and tool.
"""

from __future__ import annotations

import json
import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from acdm.design.evaluate import Evaluation
from acdm.design.keys import split_key
from acdm.design.space import from_key
from acdm.design.task import OBJECTIVES
from acdm.io.robot_writer import dump_yaml

__all__ = ["UNITS", "plot_pareto", "ranked_rows", "ranked_table", "template_json",
           "write_robots"]

#: Display unit of each objective.
UNITS = {"modules": "", "dof": "", "mass": "kg", "manipulability": "", "torque_margin": "",
         "changes": "", "cycle_time": "s", "energy": "J"}

Ranked = Sequence[tuple[int, Evaluation]]


def _fmt(name: str, value: float | None) -> str:
    if value is None:
        return "-"
    if name in ("modules", "dof"):
        return str(int(value))
    if name == "changes":
        return f"{value:g}"
    if name == "torque_margin":
        return f"{value:.1%}"
    if name in ("mass", "cycle_time"):
        return f"{value:.2f}"
    return f"{value:.4g}"


def ranked_rows(ranked: Ranked, objectives: Sequence[str], top: int | None = None
                ) -> list[dict[str, Any]]:
    """The best ``top`` designs as plain data (JSON-ready)."""
    rows = []
    for r, (layer, e) in enumerate(ranked[:top] if top else ranked, start=1):
        rows.append({"rank": r, "pareto_layer": layer, "on_front": layer == 0,
                     "expression": e.expression, "types": list(e.types), "key": e.key,
                     "objectives": {n: e.objective(n) for n in objectives},
                     "solutions": [list(q) for q in e.solutions]})
    return rows


def ranked_table(ranked: Ranked, objectives: Sequence[str], top: int | None = 10) -> str:
    """An aligned text table of the best ``top`` designs (``*`` marks the front)."""
    if not ranked:
        return "no feasible configuration"
    heads = ["rank", "front", *(f"{n} ({OBJECTIVES[n]}{', ' + UNITS[n] if UNITS[n] else ''})"
                                for n in objectives), "configuration"]
    rows = []
    for r, (layer, e) in enumerate(ranked[:top] if top else ranked, start=1):
        types = ", ".join(f"{n}={t}" for n, t in zip(
            from_key(e.key).names, e.types, strict=True))
        tail = split_key(e.key)[2]  # a tree's arms: on which surfaces
        attach = tail.removeprefix("attach ") if tail.startswith("attach ") else ""
        rows.append([str(r), "*" if layer == 0 else str(layer),
                     *(_fmt(n, e.objective(n)) for n in objectives),
                     f"{e.expression}   [{types}]" + (f"  attach {attach}" if attach else "")])
    widths = [max(len(h), *(len(row[i]) for row in rows)) for i, h in enumerate(heads)]
    lines = ["  ".join(h.ljust(w) for h, w in zip(heads, widths, strict=True)).rstrip()]
    lines += ["  ".join(c.ljust(w) for c, w in zip(row, widths, strict=True)).rstrip()
              for row in rows]
    return "\n".join(lines)


def plot_pareto(ranked: Ranked, objectives: Sequence[str], path: str | os.PathLike[str],
                *, title: str = "", labels: int = 30) -> Path:
    """A PNG of the feasible designs over each pair of objectives: the Pareto front in
    colour, each front design labelled with its rank (up to ``labels`` of them), the
    others grey. With one objective, the values by rank.

    Returns:
        The path written.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from matplotlib.ticker import MaxNLocator

    names = list(objectives)
    pairs = [(a, b) for i, a in enumerate(names) for b in names[i + 1:]] or [(names[0], "")]
    cols = min(3, len(pairs))
    rows = (len(pairs) + cols - 1) // cols
    fig = Figure(figsize=(5.0 * cols, 4.2 * rows), dpi=100)
    FigureCanvasAgg(fig)
    ranks = {id(e): r for r, (_, e) in enumerate(ranked, start=1)}
    front = [e for layer, e in ranked if layer == 0]
    rest = [e for layer, e in ranked if layer != 0]
    for k, (a, b) in enumerate(pairs):
        ax = fig.add_subplot(rows, cols, k + 1)

        def xy(items: list[Evaluation], a: str = a, b: str = b) -> tuple[list[float],
                                                                           list[float]]:
            if not b:
                return [float(ranks[id(e)]) for e in items], [
                    float(e.objective(a) or 0.0) for e in items]
            return [float(e.objective(a) or 0.0) for e in items], [
                float(e.objective(b) or 0.0) for e in items]

        if rest:
            ax.scatter(*xy(rest), s=14, c="0.75", label="feasible", zorder=1)
        fx, fy = xy(front)
        ax.scatter(fx, fy, s=36, c="tab:red", edgecolors="k", linewidths=0.5,
                   label="Pareto front", zorder=2)
        for e, x, y in sorted(zip(front, fx, fy, strict=True),
                              key=lambda t: ranks[id(t[0])])[:labels]:
            ax.annotate(str(ranks[id(e)]), (x, y), textcoords="offset points", xytext=(4, 4),
                        fontsize=8)
        ax.set_xlabel("rank" if not b else f"{a} ({OBJECTIVES[a]})")
        ax.set_ylabel(f"{a} ({OBJECTIVES[a]})" if not b else f"{b} ({OBJECTIVES[b]})")
        for axis, name in ((ax.xaxis, a if b else "modules"), (ax.yaxis, b or a)):
            if name in ("modules", "dof"):
                axis.set_major_locator(MaxNLocator(integer=True))
        ax.ticklabel_format(axis="both", style="sci", scilimits=(-3, 4), useOffset=False)
        ax.grid(True, alpha=0.3)
        if k == 0:
            ax.legend(fontsize=8, loc="best")
    fig.suptitle(title or f"design search: {len(front)} on the Pareto front, "
                 f"{len(ranked)} feasible (numbers: rank)")
    fig.tight_layout()
    out = Path(path)
    fig.savefig(out, format="png")
    return out


def write_robots(ranked: Ranked, folder: str | os.PathLike[str], count: int,
                 template: Mapping[str, Any], objectives: Sequence[str]) -> list[Path]:
    """Write the best ``count`` designs as robot files ``design-01.yaml``, … in ``folder``.

    Args:
        ranked: The ranking (:func:`acdm.design.pareto.rank`).
        folder: Output folder (created).
        count: How many.
        template: ``length_unit``, ``tool`` and ``catalogs`` (absolute paths) of the
            search's inventory.
        objectives: Objective names, for the header comment.
    """
    out_dir = Path(folder)
    out_dir.mkdir(parents=True, exist_ok=True)
    catalogs = []
    for c in template.get("catalogs", []):
        try:
            catalogs.append(os.path.relpath(c, out_dir.resolve()))
        except ValueError:  # another drive (Windows)
            catalogs.append(str(c))
    written = []
    for r, (layer, e) in enumerate(ranked[:count], start=1):
        values = ", ".join(f"{n} = {_fmt(n, e.objective(n))}" for n in objectives)
        where = "Pareto front" if layer == 0 else f"Pareto layer {layer}"
        data = from_key(e.key, e.index).robot_mapping(
            str(template.get("length_unit", "mm")), tool=template.get("tool"),
            catalogs=tuple(catalogs), name=f"design-{r:02d}",
            description=f"acdm design rank {r} ({where}): {values}")
        header = [f"Written by acdm design: rank {r} of {len(ranked)} feasible.",
                  f"{values}", "Load it with: acdm model THIS_FILE"]
        path = out_dir / f"design-{r:02d}.yaml"
        path.write_text(dump_yaml(data, header), "utf-8")
        written.append(path)
    return written


def template_json(length_unit: str, tool: Mapping[str, Any] | None,
                  catalogs: Sequence[str]) -> str:
    """The robot-file template stored with the results (see :func:`write_robots`)."""
    return json.dumps({"length_unit": length_unit, "tool": dict(tool) if tool else None,
                       "catalogs": list(catalogs)})
