"""The paper's 6-DOF robot (Table 2, Equations (3)-(8)) from tests/data/paper_robot.json."""

from __future__ import annotations

import json
import re
from functools import cache
from pathlib import Path
from typing import Any

import sympy

from acdm.exact import Real, parse_real
from acdm.kinematics import MDH, Chain

DATA = Path(__file__).resolve().parents[1] / "data" / "paper_robot.json"
THETA = sympy.symbols("theta1:7")
_ENTRY = re.compile(r"^(-?)(cos|sin)\(theta([1-6])\)$")


@cache
def data() -> dict[str, Any]:
    """The JSON document."""
    doc: dict[str, Any] = json.loads(DATA.read_text(encoding="utf-8"))
    return doc


def table2() -> list[tuple[Real, Real, Real, Real]]:
    """Rows ``(alpha_{i-1}, a_{i-1}, theta_offset_i, d_i)`` of Table 2, exact."""
    return [(parse_real(str(r["alpha_prev"]), angle=True), Real.of(r["a_prev"]),
             parse_real(str(r["theta_offset"]), angle=True), Real.of(r["d"]))
            for r in data()["dh_table"]]


def chain() -> Chain:
    """Table 2 as a chain of MDH steps (all revolute)."""
    return Chain(tuple(MDH(al, a, th, d, joint="R") for al, a, th, d in table2()))


def _entry(text: str) -> sympy.Expr:
    text = text.strip()
    m = _ENTRY.match(text)
    if m:
        f = sympy.cos if m.group(2) == "cos" else sympy.sin
        value = f(THETA[int(m.group(3)) - 1])
        return -value if m.group(1) else value
    return sympy.Integer(int(text))  # anything else must be an integer literal


def equation(i: int) -> sympy.Matrix:
    """``A_i`` of Equations (3)-(8), in theta_i, parsed without evaluating code."""
    text = data()["equations_3_to_8"][f"A{i}"]
    rows = text.strip()[2:-2].split("], [")
    return sympy.Matrix([[_entry(e) for e in row.split(",")] for row in rows])
