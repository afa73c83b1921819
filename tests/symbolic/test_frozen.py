"""The simplified ``T`` is the one of before issue 21, entry by entry (exact).

tests/data/symbolic_T.json was written by tests/data/freeze_symbolic_T.py on main at
commit 30b81d5, where ``T`` was the whole product expanded and then contracted by
``fu.TR10i``. The paper's robot must keep it exactly (Equations 3–9, ``cos(θ2 - θ3)``);
so do all the other example robots and the 6-joint chains, except the top-surface chain,
where the old contraction stopped half-way and the planar run now gives the one sum
angle of all six joints (checked equal to the old form at random ``q``).
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import sympy

from acdm import load
from acdm.robot import Robot
from tests.symbolic.chains import chain

ROOT = Path(__file__).resolve().parents[2]
FROZEN = json.loads((ROOT / "tests" / "data" / "symbolic_T.json").read_text(encoding="utf-8"))
IMPROVED = {"top-6"}


def _robot(name: str) -> Robot:
    if name in FROZEN["chains"]:
        family, n = name.rsplit("-", 1)
        return chain(family, int(n))
    robot = load(ROOT / "examples" / f"{name}.yaml")
    assert isinstance(robot, Robot)
    return robot


def _frozen(entry: dict[str, Any], symbols: tuple[Any, ...]) -> sympy.Matrix:
    # Test data of our own, written by the script above: trusted text, not user input.
    local: dict[str, Any] = {str(s): s for s in symbols}
    local.update(cos=sympy.cos, sin=sympy.sin, sqrt=sympy.sqrt)
    assert entry["symbols"] == [str(s) for s in symbols]
    return sympy.Matrix([[sympy.parse_expr(text, local_dict=local) for text in row]
                         for row in entry["T"]])


NAMES = sorted(FROZEN["robots"]) + sorted(FROZEN["chains"])


@pytest.mark.parametrize("name", NAMES)
def test_T_is_the_frozen_one(name: str) -> None:
    robot = _robot(name)
    entries = {**FROZEN["robots"], **FROZEN["chains"]}[name]
    for k, entry in enumerate(entries):
        sym = robot.symbolic(end_effector=k if len(entries) > 1 else None)
        assert entry["end_effector"] == robot.end_effectors[k]
        old = _frozen(entry, sym.symbols)
        if name in IMPROVED:
            continue
        for r in range(4):
            for c in range(4):
                assert sym.T[r, c] == old[r, c], (name, r + 1, c + 1)
        assert len(sym.factors) == 1 and sym.factors[0].matrix == sym.T


def test_the_paper_robot_keeps_equation_9_form() -> None:
    sym = _robot("paper-6dof").symbolic()
    t2, t3 = sym.symbols[1], sym.symbols[2]
    assert sym.T[2, 2] == (-sympy.sin(sym.symbols[4]) * sympy.sin(t2 - t3)
                           * sympy.cos(sym.symbols[3])
                           + sympy.cos(sym.symbols[4]) * sympy.cos(t2 - t3))
    assert not sym.T.atoms(sympy.Float)


def test_the_top_chain_is_now_one_sum_angle_and_equal_to_the_old_form() -> None:
    sym = _robot("top-6").symbolic()
    old = _frozen(FROZEN["chains"]["top-6"][0], sym.symbols)
    total = sympy.Add(*sym.symbols)
    assert sym.T[:3, :3] == sympy.Matrix([[sympy.cos(total), -sympy.sin(total), 0],
                                          [sympy.sin(total), sympy.cos(total), 0], [0, 0, 1]])
    fn_new = sympy.lambdify(sym.symbols, sym.T, "numpy")
    fn_old = sympy.lambdify(sym.symbols, old, "numpy")
    for q in np.random.default_rng(6).uniform(-np.pi, np.pi, (50, 6)):
        assert np.abs(np.array(fn_new(*q)) - np.array(fn_old(*q))).max() <= 1e-12
