"""Text rendering of matrices and tables for the command line."""

from __future__ import annotations

import re
from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

_TRIG = re.compile(r"\b(cos|sin)\(theta_(\d+)\)")
_TRIG_SUM = re.compile(r"\b(cos|sin)\(((?:theta_\d+ \+ )+theta_\d+)\)")
_THETA = re.compile(r"\btheta_(\d+)")


def symbolic_text(expr: Any, notation: str = "paper") -> str:
    """A sympy expression as compact text: ``cos(theta_1)`` → ``cθ1`` (``paper``) or
    ``c1`` (``short``), ``sin(theta_2 + theta_3)`` → ``sθ23`` or ``s23``, ``theta_2`` →
    ``θ2``; ``sympy``: as sympy writes it (:data:`acdm.symbolic.latex.NOTATIONS`)."""
    if notation == "sympy":
        return str(expr)
    mark = "θ" if notation == "paper" else ""
    text = _TRIG_SUM.sub(lambda m: f"{m.group(1)[0]}{mark}"
                         + "".join(_THETA.findall(m.group(2))), str(expr))
    text = _TRIG.sub(lambda m: f"{m.group(1)[0]}{mark}{m.group(2)}", text)
    return _THETA.sub(r"θ\1", text)


def grid(rows: Sequence[Sequence[str]], indent: str = "  ") -> str:
    """Right-aligned columns in brackets, one matrix row per line."""
    widths = [max(len(r[j]) for r in rows) for j in range(len(rows[0]))]
    return "\n".join(indent + "[" + "  ".join(c.rjust(w) for c, w in zip(r, widths, strict=True))
                     + "]" for r in rows)


def symbolic_matrix_text(M: Any, indent: str = "  ", notation: str = "paper") -> str:
    """A sympy matrix in brackets, entries in compact text (:func:`symbolic_text`)."""
    return grid([[symbolic_text(M[i, j], notation) for j in range(M.cols)]
                 for i in range(M.rows)], indent)


def numeric(v: float, digits: int = 6) -> str:
    """A float rounded for reading (no ``-0``)."""
    r = round(float(v), digits)
    return f"{r + 0.0:.{digits}g}" if abs(r) >= 1e-3 or r == 0 else f"{float(v):.3e}"


def pose_text(T: ArrayLike, indent: str = "  ") -> str:
    """A 4×4 pose, six significant digits."""
    M = np.asarray(T)
    return grid([[numeric(M[i, j]) for j in range(4)] for i in range(4)], indent)


def table(head: Sequence[str], rows: Sequence[Sequence[str]]) -> str:
    """A left-aligned text table with a rule under the head."""
    all_rows = [list(head), *map(list, rows)]
    widths = [max(len(r[i]) for r in all_rows) for i in range(len(head))]
    lines = ["  ".join(c.ljust(w) for c, w in zip(r, widths, strict=True)).rstrip()
             for r in all_rows]
    lines.insert(1, "  ".join("-" * w for w in widths))
    return "\n".join(lines)
