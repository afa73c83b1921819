"""D-H table import: standard and modified conventions give the same tool pose."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import acdm
from acdm.errors import TableError
from acdm.io.dh_import import import_dh_table
from acdm.robot import Robot
from tests.io.interop import EXAMPLES


def _rz(t: float) -> np.ndarray:
    c, s = np.cos(t), np.sin(t)
    return np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]])


def _rx(t: float) -> np.ndarray:
    c, s = np.cos(t), np.sin(t)
    return np.array([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1.0]])


def _t(x: float, z: float) -> np.ndarray:
    T = np.eye(4)
    T[0, 3], T[2, 3] = x, z
    return T


def _standard_fk(rows: list[tuple[str, float, float, float, float]], q: np.ndarray) -> np.ndarray:
    """An independent standard D-H product: RotZ(θ)·TransZ(d)·TransX(a)·RotX(α)."""
    T = np.eye(4)
    for (kind, alpha, a, d, theta), qi in zip(rows, q, strict=True):
        th, dd = (theta + qi, d) if kind == "R" else (theta, d + qi)
        T = T @ _rz(th) @ _t(0, dd) @ _t(a, 0) @ _rx(alpha)
    return T


PUMA = [("R", np.pi / 2, 0.0, 672.0, 0.0), ("R", 0.0, 431.8, 0.0, 0.0),
        ("R", -np.pi / 2, 20.3, 150.05, 0.0), ("R", np.pi / 2, 0.0, 431.8, 0.0),
        ("R", -np.pi / 2, 0.0, 0.0, 0.0), ("R", 0.0, 0.0, 56.25, 0.0)]


def _csv(rows: list[tuple[str, float, float, float, float]]) -> str:
    lines = ["# a table", "type, alpha, a, d, theta"]
    lines += [f"{k}, {al!r}, {a!r}, {d!r}, {th!r}" for k, al, a, d, th in rows]
    return "\n".join(lines) + "\n"


def test_standard_table_gives_the_standard_tool_pose() -> None:
    robot = Robot(import_dh_table("puma.csv", convention="standard", text=_csv(PUMA)))
    for q in np.random.default_rng(0).uniform(-3, 3, (200, 6)):
        np.testing.assert_allclose(robot.fkine(q), _standard_fk(PUMA, q), atol=1e-9)


_VALUE = st.integers(-3_000_000, 3_000_000).map(lambda i: i / 1_000_000)


@settings(max_examples=40, deadline=None)
@given(st.lists(st.tuples(st.sampled_from("RD"), *[_VALUE] * 4), min_size=1,
                max_size=6), st.integers(0, 2**32 - 1))
def test_any_standard_table_converts_exactly(rows, seed) -> None:  # type: ignore[no-untyped-def]
    robot = Robot(import_dh_table("t.csv", convention="standard", text=_csv(rows)))
    q = np.random.default_rng(seed).uniform(-2, 2, len(rows))
    np.testing.assert_allclose(robot.fkine(q), _standard_fk(rows, q), atol=1e-12)
    for inst in robot.instances:                       # converted: explicit modified D-H
        assert inst.dh is not None


def test_modified_table_of_the_paper_robot_equals_the_example() -> None:
    table = """type,alpha,a,d,theta,module
R,0,0,420,0,Type1
R,pi/2,0,0,pi/2,Type1
R,pi,254,0,pi/2,Type2
R,pi/2,0,469,0,Type2
R,pi/2,0,111,0,Type3
R,-pi/2,0,251,0,Type3
"""
    robot = Robot(import_dh_table("paper.csv", convention="modified", text=table))
    paper = acdm.load(EXAMPLES / "paper-6dof.yaml")
    assert robot.description.instances == paper.description.instances
    assert robot.symbolic().T == paper.symbolic().T         # exact: same symbolic model


def test_yaml_table_names_its_convention_and_units() -> None:
    text = """convention: standard
units: {length: mm, angle: deg}
joints:
  - {type: R, alpha: 90, a: 0, d: 672, theta: 0}
  - {type: D, alpha: 0, a: 100, d: 0, theta: 0}
"""
    robot = Robot(import_dh_table("t.yaml", text=text))
    q = np.array([0.3, 50.0])
    rows = [("R", np.pi / 2, 0.0, 672.0, 0.0), ("D", 0.0, 100.0, 0.0, 0.0)]
    np.testing.assert_allclose(robot.fkine(q), _standard_fk(rows, q), atol=1e-9)
    with pytest.raises(TableError, match="says convention 'standard' but 'modified'"):
        import_dh_table("t.yaml", text=text, convention="modified")


@pytest.mark.parametrize(("text", "pattern"), [
    ("type,alpha,a,d,theta\nR,0,0,x,0\n", r"joints\.0\.d"),
    ("type,alpha,a,d,theta\nQ,0,0,0,0\n", "must be R or D"),
    ("type,beta\nR,0\n", "unknown column 'beta'"),
    ("type,alpha,a,d,theta\nR,0,0\n", "row has 3 cells"),
    ("", "empty"),
])
def test_bad_tables_give_clear_errors(text: str, pattern: str) -> None:
    with pytest.raises(TableError, match=pattern):
        import_dh_table("t.csv", convention="modified", text=text)


def test_convention_is_required() -> None:
    with pytest.raises(TableError, match="standard or modified"):
        import_dh_table("t.csv", text="type,alpha,a,d,theta\nR,0,0,0,0\n")
