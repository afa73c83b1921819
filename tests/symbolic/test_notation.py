"""The paper's compact notation for the symbolic output (issue 30, point 8):
``sθ1``/``cθ1`` (paper), ``s1``/``c1`` (short) or sympy's ``\\sin{\\left(θ_1\\right)}``,
in the LaTeX and the text of the matrices (acdm model --notation)."""

from __future__ import annotations

from pathlib import Path

import pytest
import sympy

import acdm
from acdm.errors import ModelError
from acdm.report.formatting import symbolic_text
from acdm.report.model_report import model_report
from acdm.symbolic.latex import expr_latex, matrix_latex
from tests.cli.conftest import run_cli

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
t1, t2, t3 = sympy.symbols("theta_1 theta_2 theta_3")
E = sympy.cos(t1) * sympy.sin(t2 + t3) - 420 * sympy.sin(t1)


def test_the_three_notations() -> None:
    assert expr_latex(E, "paper") == r"c\theta_{1} s\theta_{23} - 420 s\theta_{1}"
    assert expr_latex(E, "short") == r"c_{1} s_{23} - 420 s_{1}"
    assert expr_latex(E, "sympy") == sympy.latex(E)
    assert symbolic_text(E, "paper") == "-420*sθ1 + sθ23*cθ1"
    assert symbolic_text(E, "short") == "-420*s1 + s23*c1"
    assert symbolic_text(E, "sympy") == str(E)
    # an angle with an offset or a difference stays as sympy writes it
    odd = sympy.cos(t1 - t2) + sympy.sin(t1 + sympy.pi / 7)
    assert expr_latex(odd, "short") == sympy.latex(odd)
    assert matrix_latex(sympy.Matrix([[sympy.sin(t3)]]), notation="short") == \
        r"\begin{bmatrix}s_{3}\end{bmatrix}"
    with pytest.raises(ModelError, match="notation must be one of paper, short, sympy"):
        expr_latex(E, "craig")


def test_the_model_report_writes_t_in_the_notation_asked_for() -> None:
    robot = acdm.load(EXAMPLES / "scara-4dof.yaml")
    paper = model_report(robot, "latex")
    short = model_report(robot, "latex", notation="short")
    plain = model_report(robot, "latex", notation="sympy")
    assert r"\sin{\left(\theta_{1} \right)}" not in paper
    assert r"s\theta_{1}" in paper and r"s_{1}" in short
    assert r"\sin{\left(\theta_{1} \right)}" in plain
    text = model_report(robot, "text", notation="short")
    assert " s1 " in text or "*s1" in text or "-s1" in text


def test_cli_option(tmp_path: Path) -> None:
    out = tmp_path / "m.tex"
    r = run_cli("model", str(EXAMPLES / "scara-4dof.yaml"), "--notation", "short",
                "--latex", str(out))
    assert r.code == 0, r.err
    assert "c1" in r.out and "cθ1" not in r.out
    assert r"c_{1}" in out.read_text("utf-8")
    bad = run_cli("model", str(EXAMPLES / "scara-4dof.yaml"), "--notation", "x")
    assert bad.code == 2
