"""The model built from expressions: the paper reproduced, geometry, trees, units."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import sympy

from acdm.errors import NotSupportedError, RobotFileError
from acdm.io.robot_file import load_description
from acdm.kinematics.chain import fk
from acdm.kinematics.model import build_model
from acdm.kinematics.transforms import is_rotation
from acdm.robot import Robot
from tests.kinematics.robots import robot

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "examples"
REFERENCE = json.loads((ROOT / "tests" / "data" / "paper_robot.json").read_text("utf-8"))
SERIAL_EXAMPLES = ["paper-6dof", "paper-6dof-formula1", "arm-6dof", "spherical-wrist-6dof",
                   "scara-4dof", "cylindrical-5dof"]


def load(name: str) -> Robot:
    return Robot(load_description(EXAMPLES / f"{name}.yaml"))


def test_paper_fk_matches_reference_cases() -> None:
    paper = load("paper-6dof")
    for case in REFERENCE["fk_cases"]:
        T = paper.fkine(case["q_rad"])
        # reference values are printed to 9 decimals: 5e-10 is their rounding.
        assert np.abs(T - np.array(case["T_mm"])).max() <= 1e-9


def test_paper_home_pose() -> None:
    home = load("paper-6dof").home()
    assert np.allclose(home, [[1, 0, 0, 0], [0, 1, 0, -111], [0, 0, 1, 1394], [0, 0, 0, 1]],
                       atol=1e-12, rtol=0)


def _reference_matrix(text: str, i: int, theta: sympy.Symbol) -> sympy.Matrix:
    # Test data of our own (the paper's Equations 3-8 as text): trusted, not user input.
    local = {f"theta{i}": theta, "cos": sympy.cos, "sin": sympy.sin}
    return sympy.Matrix(sympy.parse_expr(text, local_dict=local))


@pytest.mark.parametrize("name", ["paper-6dof", "paper-6dof-formula1"])
def test_symbolic_matrices_are_equations_3_to_8_exactly(name: str) -> None:
    sym = load(name).symbolic()
    assert len(sym.A) == 6
    for i, matrix in enumerate(sym.A, start=1):
        theta = sym.symbols[i - 1]
        expected = _reference_matrix(REFERENCE["equations_3_to_8"][f"A{i}"], i, theta)
        assert matrix == expected  # structural equality: exact entries, no floats
        assert not matrix.atoms(sympy.Float)


def test_symbolic_T_is_equation_9_and_matches_numeric_fk() -> None:
    paper = load("paper-6dof")
    sym = paper.symbolic()
    product = sympy.eye(4)
    for A in sym.A:
        product = product * A
    assert (sym.T - product).applyfunc(lambda e: sympy.simplify(e)) == sympy.zeros(4, 4)
    assert not sym.T.atoms(sympy.Float)
    for case in REFERENCE["fk_cases"][:4]:
        T = np.array(sym.substitute(case["q_rad"]).evalf(20), dtype=float)
        assert np.abs(T - np.array(case["T_mm"])).max() <= 1e-9


def test_paper_dh_table_is_table_2() -> None:
    table = load("paper-6dof").dh_table()
    expected = [(row["alpha_prev"], row["a_prev"], row["d"], row["theta_offset"])
                for row in REFERENCE["dh_table"]]
    for row, (alpha, a, d, theta) in zip(table.rows, expected, strict=True):
        assert row.kind == "R"
        assert row.alpha == pytest.approx(float(sympy.pi * sympy.Rational(_pi_coeff(alpha))),
                                          abs=1e-15)
        assert row.theta == pytest.approx(float(sympy.pi * sympy.Rational(_pi_coeff(theta))),
                                          abs=1e-15)
        assert (row.a, row.d) == (a, d)
    assert np.array_equal(table.base, np.eye(4)) and np.array_equal(table.tool, np.eye(4))


def _pi_coeff(text: str) -> str:
    return {"0": "0", "pi/2": "1/2", "pi": "1", "-pi/2": "-1/2"}[text]


@pytest.mark.parametrize("name", [*SERIAL_EXAMPLES, "torso-two-arms"])
def test_generated_fk_equals_generic_fk(name: str) -> None:
    r = load(name)
    q = np.random.default_rng(1).uniform(-3, 3, (200, r.dof))
    for ee in range(len(r.end_effectors)):
        key = ee if len(r.end_effectors) > 1 else None
        fast = r.fk_function(key)
        joints = list(r.model.joints(key))
        ref = r.fkine(q, key)
        scale = max(1.0, float(np.abs(ref[..., :3, 3]).max()))
        assert np.abs(fast(q[:, joints]) - ref).max() <= 1e-12 * scale


@pytest.mark.parametrize("name", SERIAL_EXAMPLES)
def test_derived_dh_table_reproduces_geometry(name: str) -> None:
    r = load(name)
    chain = r.dh_table().to_chain()
    q = np.random.default_rng(2).uniform(-3, 3, (500, r.dof))
    assert np.abs(fk(chain, q) - r.fkine(q)).max() <= 1e-9


@pytest.mark.parametrize("name", SERIAL_EXAMPLES)
def test_batched_fk_equals_single_and_rotations_orthonormal(name: str) -> None:
    r = load(name)
    q = np.random.default_rng(3).uniform(-6, 6, (50, r.dof))
    batch = r.fkine(q)
    assert batch.shape == (50, 4, 4)
    for k in range(0, 50, 7):
        assert np.array_equal(batch[k], r.fkine(q[k]))
    assert all(is_rotation(T, tol=1e-12) for T in batch)
    assert np.isfinite(batch).all()


def test_fkine_all_ends_at_the_tool_flange() -> None:
    r = load("arm-6dof")
    q = np.random.default_rng(4).uniform(-3, 3, r.dof)
    frames = r.fkine_all(q)
    assert frames.shape == (len(r.instances) + 1, 4, 4)
    tool = np.eye(4)
    tool[2, 3] = 50.0
    assert np.allclose(frames[-1] @ tool, r.fkine(q), atol=1e-9, rtol=0)


def test_tree_has_two_end_effectors_consistent_with_frames() -> None:
    r = load("torso-two-arms")
    assert r.end_effectors == ("R4", "R7")
    q = np.random.default_rng(5).uniform(-3, 3, r.dof)
    frames = r.fkine_all(q)
    names = [i.name for i in r.instances]
    for ee in r.end_effectors:
        assert np.allclose(frames[names.index(ee) + 1], r.fkine(q, ee), atol=1e-9, rtol=0)
    # moving a joint of one arm leaves the other arm where it was
    q2 = q.copy()
    q2[r.joint_names.index("R6")] += 0.5
    assert np.array_equal(r.fkine(q2, "R4"), r.fkine(q, "R4"))
    assert not np.allclose(r.fkine(q2, "R7"), r.fkine(q, "R7"))
    with pytest.raises(NotSupportedError, match="end effectors R4, R7"):
        r.fkine(q)


def test_tree_branches_mount_on_their_attach_surfaces() -> None:
    r = load("torso-two-arms")
    frames = r.fkine_all(np.zeros(r.dof))
    names = [i.name for i in r.instances]
    y_r2 = frames[names.index("R2") + 1][1, 3]
    y_r5 = frames[names.index("R5") + 1][1, 3]
    assert y_r2 > 0 > y_r5  # surface 3 is +y, surface 5 is -y of the neck link


def test_attach_must_name_a_branch() -> None:
    data = {"name": "t", "expression": "R1 · (R2 + R3)", "attach": {"R1": 2},
            "modules": {"R1": {"type": "Type1"}, "R2": {"type": "Type2"},
                        "R3": {"type": "Type2"}}}
    with pytest.raises(RobotFileError, match="does not start a branch"):
        load_description(data)
    data["attach"] = {"R2": 9}
    with pytest.raises(RobotFileError, match="no surface 9"):
        load_description(data)


def test_a_closed_chain_is_not_a_serial_model() -> None:
    """Robot refuses a closed chain at construction (acdm.load makes it a ParallelRobot);
    the serial model builder refuses one too."""
    mapping = {"name": "t", "expression": "R1 · (R2 + R3) · L4", "modules": {
        "R1": {"type": "Type1"}, "R2": {"type": "Type2"}, "R3": {"type": "Type2"},
        "L4": {"type": "Link100"}}}
    with pytest.raises(NotSupportedError, match=r"t is a closed chain .*acdm\.load"):
        robot(mapping)
    with pytest.raises(NotSupportedError, match="closes kinematic loops"):
        build_model(load_description(mapping))


def test_length_unit_scales_lengths_not_angles() -> None:
    data = {"name": "t", "expression": "R1_2 · D2 · R3", "modules": {
        "R1": {"type": "Type1"}, "D2": {"type": "Linear300"}, "R3": {"type": "Type3"}}}
    mm = robot(data)
    metres = robot({**data, "units": {"length": "m"}})
    q_mm = np.array([0.3, 120.0, -0.7])
    q_m = np.array([0.3, 0.120, -0.7])
    T_mm, T_m = mm.fkine(q_mm), metres.fkine(q_m)
    assert np.allclose(T_mm[:3, :3], T_m[:3, :3], atol=1e-12)
    assert np.allclose(T_mm[:3, 3], 1000 * T_m[:3, 3], atol=1e-9)
    assert metres.qlim[1, 1] == pytest.approx(0.3)
    assert mm.qlim[1, 1] == pytest.approx(300.0)


def test_prismatic_joint_is_not_wrapped() -> None:
    r = robot({"name": "t", "expression": "D1", "modules": {"D1": {"type": "Linear300"}}})
    a, b = r.fkine([10.0]), r.fkine([10.0 + 2 * np.pi])
    assert b[2, 3] - a[2, 3] == pytest.approx(2 * np.pi)


def test_cross_makes_axes_intersect() -> None:
    r = load("spherical-wrist-6dof")
    table = r.dh_table()
    # the three wrist axes meet in one point: a_4 = a_5 = 0 and d_5 = 0 or d_6 = 0
    rows = table.rows
    assert rows[4].a == 0 and rows[5].a == 0
    frames = r.fkine_all(np.zeros(r.dof))
    names = [i.name for i in r.instances]
    # R5's and R6's mount points (frames after R4 and R5) coincide: one wrist centre
    assert np.allclose(frames[names.index("R4") + 1][:3, 3], frames[names.index("R5") + 1][:3, 3])


def test_cylindrical_joint_axes_coincide() -> None:
    r = load("cylindrical-5dof")
    row = r.dh_table().rows[1]
    assert row.kind == "D" and row.alpha == 0 and row.a == 0
