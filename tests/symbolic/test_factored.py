"""The factored symbolic ``T`` equals the numeric FK at every size (issue 21).

Every example robot that is serial or a tree (each end effector) and chains of 6, 12
and 24 joints of five families (tests/symbolic/chains.py: side and top surfaces,
linear axes in a planar run and turning against the joints, a mixed cycle) at 1,000
random ``q``, to 1e-12 (rotation entries absolute, translations relative to the
largest |p| of the batch, lengths in mm).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import sympy
from hypothesis import given, settings

from acdm import load
from acdm.errors import ModelError
from acdm.robot import Robot
from tests.kinematics.robots import robot_mappings
from tests.symbolic.chains import FAMILIES, chain
from tests.symbolic.numeric import TOL, product_values, symbol_values, worst_error

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
OPEN_EXAMPLES = ["paper-6dof", "paper-6dof-formula1", "arm-6dof", "cylindrical-5dof",
                 "redundant-7dof", "scara-4dof", "spherical-wrist-6dof", "torso-two-arms"]
N = 1000


def _keys(robot: Robot) -> list[int | None]:
    return list(range(len(robot.end_effectors))) if len(robot.end_effectors) > 1 else [None]


def _check(robot: Robot, q: np.ndarray, *, expanded: bool) -> None:
    for key in _keys(robot):
        sym = robot.symbolic(end_effector=key)
        values = symbol_values(robot, sym, key, q)
        ref = robot.fkine(q, key)
        assert worst_error(product_values(sym.factors, sym, values), ref) <= TOL
        assert worst_error(product_values(sym.factored(max_terms=0), sym, values), ref) <= TOL
        if expanded:
            (one,) = sym.factored(max_terms=None)
            assert one.matrix == sym.T
            assert worst_error(product_values([one], sym, values), ref) <= TOL


def test_every_example_robot() -> None:
    rng = np.random.default_rng(21)
    for name in OPEN_EXAMPLES:
        robot = load(EXAMPLES / f"{name}.yaml")
        assert isinstance(robot, Robot)
        _check(robot, rng.uniform(-np.pi, np.pi, (N, robot.dof)), expanded=True)


@pytest.mark.parametrize("family", FAMILIES)
@pytest.mark.parametrize("n", [6, 12, 24])
def test_long_chains(family: str, n: int) -> None:
    robot = chain(family, n)
    q = np.random.default_rng(n).uniform(robot.qlim[0], robot.qlim[1], (N, robot.dof))
    _check(robot, q, expanded=n == 6)


@settings(max_examples=25, deadline=None)
@given(robot_mappings(max_modules=8))
def test_random_robots(mapping: dict[str, object]) -> None:
    robot = load(mapping)
    assert isinstance(robot, Robot)
    q = np.random.default_rng(0).uniform(-3.0, 3.0, (50, robot.dof))
    _check(robot, q, expanded=False)


def test_factors_cover_every_instance_once_in_order() -> None:
    sym = chain("mixed", 12).symbolic()
    for factors in (sym.factors, sym.factored(max_terms=0), sym.factored(max_terms=None)):
        covered = [i for f in factors for i in range(f.first, f.last + 1)]
        assert covered == list(range(1, len(sym.A) + 1))
    assert len(sym.factored(max_terms=None)) == 1


def test_runs_are_the_parallel_axes() -> None:
    paper = load(EXAMPLES / "paper-6dof.yaml").symbolic()
    assert [(f.first, f.last) for f in paper.factored(max_terms=0)] == [
        (1, 1), (2, 3), (4, 4), (5, 5), (6, 6)]  # θ2 ∥ θ3 (alpha_2 = π)
    assert len(chain("top", 24).symbolic().factored(max_terms=0)) == 1
    assert len(chain("side", 24).symbolic().factored(max_terms=0)) == 24


def test_a_planar_run_of_24_joints_is_one_sum_angle() -> None:
    sym = chain("top", 24).symbolic()
    (only,) = sym.factors
    total = sympy.Add(*sym.symbols)
    assert only.matrix[0, 0] == sympy.cos(total) and only.matrix[1, 0] == sympy.sin(total)
    assert only.matrix[2, 3] == 24 * 181


def test_big_T_in_one_matrix_is_refused_with_the_way_out() -> None:
    sym = chain("side", 24).symbolic()
    with pytest.raises(ModelError, match=r"about [\d,]+ terms.*factors"):
        sym.T  # noqa: B018
    assert len(sym.factors) > 1


def test_the_model_is_lazy(monkeypatch: pytest.MonkeyPatch) -> None:
    from acdm.symbolic import model as model_module

    def refuse(*args: object, **kwargs: object) -> object:
        raise AssertionError("T was computed")

    monkeypatch.setattr(model_module, "factor_product", refuse)
    sym = chain("side", 32).symbolic()
    assert len(sym.A) == 32 and len(sym.symbols) == 32
    with pytest.raises(AssertionError, match="T was computed"):
        sym.T  # noqa: B018


def test_the_robot_keeps_its_symbolic_models() -> None:
    robot = chain("side", 6)
    sym = robot.symbolic()
    assert robot.symbolic() is sym and robot.symbolic().T is sym.T
    assert robot.symbolic(simplify=False) is not sym


def test_substitute_multiplies_the_substituted_factors() -> None:
    robot = chain("side", 12)
    sym = robot.symbolic()
    q = [0.1 * (j + 1) for j in range(12)]
    T = np.array(sym.substitute(q).evalf(), dtype=float)
    assert np.abs(T - robot.fkine(q)).max() <= 1e-12 * max(1.0, np.abs(T[:3, 3]).max())


def test_base_and_tool_turning_about_the_end_axes_give_sum_angles() -> None:
    robot = load({"name": "tilted", "expression": "R1 · R2_2 · R3",
                  "base": {"xyz": [0, 0, 100], "rpy": [0, 0, "pi/6"]},
                  "tool": {"rpy": [0, 0, "pi/3"]},
                  "modules": {f"R{i}": {"type": "Type3"} for i in (1, 2, 3)}})
    assert isinstance(robot, Robot)
    sym = robot.symbolic()
    t1, t2, t3 = sym.symbols
    assert [f.text for f in sym.factored(max_terms=0)] == ["base · A_1 · A_2", "A_3 · tool"]
    assert sym.T[0, 0] == -sympy.sin(t3 + sympy.pi / 3) * sympy.sin(t1 + t2 + sympy.pi / 6)
    _check(robot, np.random.default_rng(5).uniform(-np.pi, np.pi, (N, 3)), expanded=True)
