"""Robot files: loading, exact values, and every documented error."""

from __future__ import annotations

from fractions import Fraction
from pathlib import Path

import pytest

from acdm.algebra.ast import Kind
from acdm.errors import AcdmError, RobotFileError
from acdm.exact import Real
from acdm.io.robot_file import load_description

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"

PAPER_TABLE_2 = [  # alpha_{i-1} (units of pi), a_{i-1} mm, d_i mm, theta_i (units of pi)
    (0, 0, 420, 0),
    (Fraction(1, 2), 0, 0, Fraction(1, 2)),
    (1, 254, 0, Fraction(1, 2)),
    (Fraction(1, 2), 0, 469, 0),
    (Fraction(1, 2), 0, 111, 0),
    (Fraction(-1, 2), 0, 251, 0),
]


def _robot(**overrides: object) -> dict[str, object]:
    data: dict[str, object] = {
        "name": "t",
        "expression": "R1 · R2",
        "modules": {"R1": {"type": "Type1"}, "R2": {"type": "Type2"}},
    }
    data.update(overrides)
    return data


@pytest.mark.parametrize("file", ["paper-6dof.yaml", "paper-6dof-formula1.yaml"])
def test_paper_robot_loads_table_2_exactly(file: str) -> None:
    robot = load_description(EXAMPLES / file)
    assert robot.dof == 6
    assert robot.units.length == "mm"
    assert [i.kind for i in robot.instances] == [Kind.R] * 6
    assert [i.module_type.name for i in robot.instances if i.module_type] == [
        "Type1", "Type1", "Type2", "Type2", "Type3", "Type3"]
    for inst, (alpha, a, d, theta) in zip(robot.instances, PAPER_TABLE_2, strict=True):
        assert inst.dh is not None
        assert inst.dh.alpha == Real(pi=Fraction(alpha))
        assert inst.dh.a == Real(Fraction(a))
        assert inst.dh.d == Real(Fraction(d))
        assert inst.dh.theta == Real(pi=Fraction(theta))


def test_mapping_and_defaults() -> None:
    robot = load_description(_robot())
    assert robot.units.length == "mm" and robot.units.angle == "rad"
    assert robot.joint_names == ("R1", "R2")
    assert robot.base is None and robot.tool is None


def test_degrees_as_default_angle_unit() -> None:
    robot = load_description(_robot(
        units={"length": "mm", "angle": "deg"},
        modules={"R1": {"dh": {"alpha": 90, "theta": "pi/2"}}, "R2": {"type": "Type2"}}))
    dh = robot.instances[0].dh
    assert dh is not None
    assert dh.alpha == Real(pi=Fraction(1, 2))  # 90 read in degrees
    assert dh.theta == Real(pi=Fraction(1, 2))  # an explicit pi stays radians


def test_base_and_tool_poses() -> None:
    robot = load_description(_robot(base={"xyz": [0, 0, 100]},
                                    tool={"xyz": [0, 0, 50], "rpy": [0, "pi/2", 0]}))
    assert robot.base is not None and robot.tool is not None
    assert robot.base.xyz[2] == Real(Fraction(100))
    assert robot.tool.rpy[1] == Real(pi=Fraction(1, 2))


def _error(data: object, tmp_path: Path | None = None) -> RobotFileError:
    with pytest.raises(RobotFileError) as info:
        load_description(data)  # type: ignore[arg-type]
    return info.value


def test_unbound_instance() -> None:
    err = _error(_robot(modules={"R1": {"type": "Type1"}}))
    assert "R2" in err.message and "no binding" in err.message
    assert err.key_path == ("modules",)


def test_unused_binding() -> None:
    err = _error(_robot(modules={"R1": {"type": "Type1"}, "R2": {"type": "Type1"},
                                 "R3": {"type": "Type1"}}))
    assert err.key_path == ("modules", "R3") and "not an instance" in err.message


def test_displacement_instance_bound_to_rotary_type() -> None:
    err = _error(_robot(expression="R1 · D2",
                        modules={"R1": {"type": "Type1"}, "D2": {"type": "Type1"}}))
    assert err.key_path == ("modules", "D2", "type")
    assert "displacement joint" in err.message and "rotary joint" in err.message


def test_unknown_type_lists_valid_names() -> None:
    err = _error(_robot(modules={"R1": {"type": "Type9"}, "R2": {"type": "Type2"}}))
    assert err.key_path == ("modules", "R1", "type")
    assert "Type1" in err.message


def test_generic_instance_needs_kind_without_type() -> None:
    err = _error(_robot(expression="N1 · R2",
                        modules={"N1": {"dh": {"d": 10}}, "R2": {"type": "Type2"}}))
    assert err.key_path == ("modules", "N1") and "kind" in err.message
    robot = load_description(_robot(expression="N1 · R2", modules={
        "N1": {"dh": {"d": 10}, "kind": "D"}, "R2": {"type": "Type2"}}))
    assert robot.instances[0].kind is Kind.D


def test_instance_needs_type_or_dh() -> None:
    err = _error(_robot(modules={"R1": {}, "R2": {"type": "Type2"}}))
    assert "type" in err.message and "dh" in err.message


def test_surface_code_with_dh_is_an_error() -> None:
    err = _error(_robot(expression="R1_2 · R2",
                        modules={"R1": {"dh": {"d": 1}}, "R2": {"type": "Type2"}}))
    assert "surface code 2" in err.message


def test_unknown_surface_code() -> None:
    err = _error(_robot(expression="R1_9 · R2"))
    assert "9" in err.message and err.key_path == ("expression",)


def test_link_in_multi_dof_joint_via_generic_term() -> None:
    err = _error(_robot(expression="R1 × N2", modules={"R1": {"type": "Type1"},
                                                       "N2": {"type": "Link100"}}))
    assert "link" in err.message and err.key_path == ("modules", "N2")


def test_unknown_key_and_bad_values_name_their_path() -> None:
    err = _error(_robot(colour="red"))
    assert "colour" in str(err)
    err = _error(_robot(modules={"R1": {"type": "Type1", "dh": {"alpha": "cos(1)"}},
                                 "R2": {"type": "Type2"}}))
    assert err.key_path == ("modules", "R1", "dh", "alpha")
    err = _error(_robot(units={"length": "furlong"}))
    assert "units" in str(err) and "mm" in str(err)


def test_bad_expression_is_reported_with_its_key(tmp_path: Path) -> None:
    file = tmp_path / "bad.yaml"
    file.write_text("name: t\nexpression: 'R1 · · R2'\nmodules: {R1: {type: Type1}}\n",
                    encoding="utf-8")
    with pytest.raises(RobotFileError) as info:
        load_description(file)
    assert info.value.key_path == ("expression",)
    assert info.value.line == 2
    assert "bad.yaml:2" in str(info.value)


def test_yaml_line_numbers_in_binding_errors(tmp_path: Path) -> None:
    file = tmp_path / "robot.yaml"
    file.write_text(
        "name: t\n"
        "expression: R1 · D2\n"
        "modules:\n"
        "  R1: {type: Type1}\n"
        "  D2: {type: Type2}\n", encoding="utf-8")
    with pytest.raises(RobotFileError) as info:
        load_description(file)
    assert info.value.line == 5
    assert f"{file}:5" in str(info.value)


def test_user_catalog_relative_to_the_robot_file(tmp_path: Path) -> None:
    (tmp_path / "cat.yaml").write_text(
        "modules:\n  Big:\n    kind: R\n    envelope: [200, 200, 400]\n    layout: box\n"
        "    joint: {axis: [0, 0, 1], range: [-pi, pi], max_speed: 20 rpm,\n"
        "            rated_torque: 900, peak_torque: 2000}\n    mass: 20\n",
        encoding="utf-8")
    (tmp_path / "robot.yaml").write_text(
        "name: t\ncatalogs: [cat.yaml]\nexpression: R1 · R2\n"
        "modules: {R1: {type: Big}, R2: {type: Type1}}\n", encoding="utf-8")
    robot = load_description(tmp_path / "robot.yaml")
    assert robot.instances[0].module_type is not None
    assert robot.instances[0].module_type.name == "Big"
    (tmp_path / "robot2.yaml").write_text(
        "name: t\ncatalogs: [missing.yaml]\nexpression: R1\nmodules: {R1: {type: Type1}}\n",
        encoding="utf-8")
    with pytest.raises(RobotFileError) as info:
        load_description(tmp_path / "robot2.yaml")
    assert info.value.key_path == ("catalogs", 0)


def test_not_a_robot_file() -> None:
    with pytest.raises(AcdmError):
        load_description({"modules": {}})
