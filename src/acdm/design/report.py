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
from typing import TYPE_CHECKING, Any

from acdm.catalog.portable import portable_name
from acdm.design.evaluate import Evaluation
from acdm.design.keys import split_key
from acdm.design.space import from_key
from acdm.design.task import OBJECTIVES
from acdm.io.robot_writer import dump_yaml

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = ["UNITS", "pareto_figure", "plot_pareto", "ranked_rows", "ranked_table", "template_json",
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
    """A PNG of :func:`pareto_figure`.

    Returns:
        The path written.
    """
    fig = pareto_figure(ranked, objectives, title=title, labels=labels)
    out = Path(path)
    fig.savefig(out, format="png")
    return out


def pareto_figure(ranked: Ranked, objectives: Sequence[str], *, title: str = "",
                  labels: int = 30) -> Figure:
    """The feasible designs over each pair of objectives: the Pareto front in colour,
    each front design labelled with its rank (up to ``labels`` of them; designs at the
    same point share one label, ``4–7``; labels never overlap, :mod:`acdm.viz.labels`),
    the others grey. With one objective, the values by rank."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from matplotlib.ticker import MaxNLocator

    from acdm.viz.labels import place_labels

    names = list(objectives)
    pairs = [(a, b) for i, a in enumerate(names) for b in names[i + 1:]] or [(names[0], "")]
    cols = min(3, len(pairs))
    rows = (len(pairs) + cols - 1) // cols
    fig = Figure(figsize=(5.0 * cols, 4.2 * rows), dpi=100)
    FigureCanvasAgg(fig)
    ranks = {id(e): r for r, (_, e) in enumerate(ranked, start=1)}
    front = [e for layer, e in ranked if layer == 0]
    rest = [e for layer, e in ranked if layer != 0]
    placed: list[tuple[Any, list[float], list[float], list[Evaluation]]] = []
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
        placed.append((ax, fx, fy, front))
        ax.set_xlabel("rank" if not b else _axis_label(a))
        ax.set_ylabel(_axis_label(a) if not b else _axis_label(b))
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
    for ax, fx, fy, items in placed:  # once the layout is final, so the boxes are
        spots: dict[tuple[float, float], list[int]] = {}
        for e, x, y in sorted(zip(items, fx, fy, strict=True),
                              key=lambda t: ranks[id(t[0])])[:labels]:
            spots.setdefault((x, y), []).append(ranks[id(e)])
        place_labels(ax, list(spots), [_ranks_text(r) for r in spots.values()], gid="rank")
    return fig


def _axis_label(name: str) -> str:
    """``mass [kg] (min)``: the objective, its unit and its sense."""
    unit = f" [{UNITS[name]}]" if UNITS.get(name) else ""
    return f"{name}{unit} ({OBJECTIVES[name]})"


def _ranks_text(ranks: Sequence[int]) -> str:
    """``4–7`` for a run of ranks, else ``1, 3``.

    >>> _ranks_text([4, 5, 6, 7]), _ranks_text([1, 3]), _ranks_text([2])
    ('4–7', '1, 3', '2')
    """
    r = sorted(ranks)
    if len(r) > 2 and r[-1] - r[0] == len(r) - 1:
        return f"{r[0]}–{r[-1]}"
    return ", ".join(str(v) for v in r)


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
        if (portable := portable_name(c)) is not None:  # a shipped set opens anywhere
            catalogs.append(portable)
            continue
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
