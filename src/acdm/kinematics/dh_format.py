"""Printers for :class:`acdm.kinematics.dh.MDHTable`: text, Markdown, CSV, LaTeX, JSON.

Angles are in rad. The human formats (text, Markdown, LaTeX) print 0, ±π/2 and ±π as
``0``, ``pi/2``, ``-pi/2``, ``pi`` (``\\frac{\\pi}{2}`` in LaTeX) and other numbers with
10 significant digits; CSV and JSON keep full float precision.
"""

from __future__ import annotations

import json
import math
from collections.abc import Sequence
from typing import Any, Protocol

import numpy as np
from numpy.typing import NDArray

__all__ = ["MDHTable", "to_csv", "to_dict", "to_json", "to_latex", "to_markdown", "to_text"]


class MDHTable(Protocol):
    """What the formats read of a table (:class:`acdm.kinematics.dh_table.MDHTable`)."""

    @property
    def rows(self) -> Sequence[Any]: ...

    @property
    def base(self) -> NDArray[np.float64]: ...

    @property
    def tool(self) -> NDArray[np.float64]: ...

    @property
    def length_unit(self) -> str: ...

    @property
    def notes(self) -> tuple[str, ...]: ...

CONVENTION = ("modified (Craig) D-H: A_i = RotX(alpha_{i-1}) TransX(a_{i-1}) RotZ(theta_i) "
              "TransZ(d_i); q_i adds to theta_i (R) or d_i (D); T = base A_1 ... A_n tool")

_PI_NAMES = {0.0: ("0", "0"), math.pi / 2: ("pi/2", r"\frac{\pi}{2}"),
             -math.pi / 2: ("-pi/2", r"-\frac{\pi}{2}"), math.pi: ("pi", r"\pi"),
             -math.pi: ("-pi", r"-\pi")}


def _num(v: float) -> str:
    text = f"{v:.10g}"
    return "0" if text == "-0" else text


def _angle(v: float, latex: bool = False) -> str:
    if v in _PI_NAMES:
        return _PI_NAMES[v][1 if latex else 0]
    return _num(v)


def _header(table: MDHTable) -> list[str]:
    u = table.length_unit
    return ["i", "joint", "alpha_{i-1} (rad)", f"a_{{i-1}} ({u})", f"d_i ({u})", "theta_i (rad)"]


def _cells(table: MDHTable, latex: bool = False) -> list[list[str]]:
    return [[str(i), r.kind, _angle(r.alpha, latex), _num(r.a), _num(r.d), _angle(r.theta, latex)]
            for i, r in enumerate(table.rows, start=1)]


def _matrix_lines(name: str, M: np.ndarray[Any, Any], what: str) -> list[str]:
    if np.array_equal(M, np.eye(4)):
        return [f"{name} ({what}): identity"]
    cells = [[_num(float(v)) for v in row] for row in M]
    width = max(len(c) for row in cells for c in row)
    return [f"{name} ({what}):"] + ["  [" + " ".join(c.rjust(width) for c in row) + "]"
                                    for row in cells]


def _extras(table: MDHTable) -> list[str]:
    return (_matrix_lines("base", table.base, "frame 0 in the base frame")
            + _matrix_lines("tool", table.tool, "tool frame in frame n"))


def to_text(table: MDHTable) -> str:
    """Aligned columns, then ``base`` and ``tool``."""
    rows = [_header(table), *_cells(table)]
    widths = [max(len(r[k]) for r in rows) for k in range(len(rows[0]))]
    lines = ["  ".join(c.ljust(w) for c, w in zip(r, widths, strict=True)).rstrip() for r in rows]
    notes = [f"note: {n}" for n in table.notes]
    return "\n".join([*lines, *_extras(table), *notes]) + "\n"


def to_markdown(table: MDHTable) -> str:
    """A Markdown table, then ``base`` and ``tool`` in a code block."""
    rows = [_header(table), *_cells(table)]
    lines = ["| " + " | ".join(r) + " |" for r in rows]
    lines.insert(1, "|" + "---|" * len(rows[0]))
    return "\n".join([*lines, "", "```", *_extras(table), "```"]) + "\n"


def to_csv(table: MDHTable) -> str:
    """One line per row: ``i,joint,alpha_prev_rad,a_prev_<unit>,d_<unit>,theta_rad`` (the
    paper's order of Table 2: alpha, a, d, theta)."""
    u = table.length_unit
    lines = [f"i,joint,alpha_prev_rad,a_prev_{u},d_{u},theta_rad"]
    lines += [f"{i},{r.kind},{r.alpha!r},{r.a!r},{r.d!r},{r.theta!r}"
              for i, r in enumerate(table.rows, start=1)]
    return "\n".join(lines) + "\n"


def to_latex(table: MDHTable) -> str:
    r"""A ``tabular`` with columns :math:`i`, joint, :math:`\alpha_{i-1}`, ..."""
    u = table.length_unit
    head = (rf"$i$ & joint & $\alpha_{{i-1}}$ (rad) & $a_{{i-1}}$ ({u}) & "
            rf"$d_i$ ({u}) & $\theta_i$ (rad) \\")
    body = [" & ".join(f"${c}$" if k >= 2 else c for k, c in enumerate(cells)) + r" \\"
            for cells in _cells(table, latex=True)]
    return "\n".join([r"\begin{tabular}{clrrrr}", r"\hline", head, r"\hline", *body,
                      r"\hline", r"\end{tabular}"]) + "\n"


def to_dict(table: MDHTable) -> dict[str, Any]:
    """Convention, units, rows (``alpha``, ``a``, ``d``, ``theta``, ``joint``), base, tool
    (and ``notes``, when the table has any)."""
    out = {
        "convention": CONVENTION,
        "length_unit": table.length_unit,
        "angle_unit": "rad",
        "rows": [{"i": i, "joint": r.kind, "alpha": r.alpha, "a": r.a, "d": r.d,
                  "theta": r.theta} for i, r in enumerate(table.rows, start=1)],
        "base": table.base.tolist(),
        "tool": table.tool.tolist(),
    }
    if table.notes:  # only when something was snapped (acdm.kinematics.dh_snap)
        out["notes"] = list(table.notes)
    return out


def to_json(table: MDHTable) -> str:
    """:func:`to_dict` as indented JSON."""
    return json.dumps(to_dict(table), indent=2) + "\n"
