"""The hostile inputs found by fuzzing and by hand (issue 16), each refused with an
AcdmError that says where, in bounded time and memory."""

from __future__ import annotations

import time
import tracemalloc
import warnings
from pathlib import Path

import numpy as np
import pytest

import acdm
from acdm.algebra import MAX_TERMS, to_latex
from acdm.catalog import load_catalog
from acdm.documents import load_document
from acdm.errors import (
    AcdmWarning,
    CatalogError,
    FileError,
    JointLimitError,
    JointLimitWarning,
    ModelError,
    ParseError,
    RobotFileError,
    UrdfError,
)
from acdm.io.urdf_import import import_urdf

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
CATALOG = """units: {length: mm}
modules:
  T4:
    kind: R
    envelope: ENVELOPE
    layout: box
    joint: {axis: AXIS, range: [-3, 3], max_speed: 30 rpm, rated_torque: 10,
            peak_torque: 20}
    mass: 1
"""


def catalog(envelope: str = "[180, 180, 360]", axis: str = "[0, 0, 1]") -> str:
    return CATALOG.replace("ENVELOPE", envelope).replace("AXIS", axis)


# -- huge numbers ---------------------------------------------------------------------

@pytest.mark.parametrize(("envelope", "axis", "key"), [
    ("[1e308, 180, 360]", "[0, 0, 1]", "modules.T4.envelope"),
    ("[180, 180, 360]", "[1e308, 0, 1]", "modules.T4.joint.axis"),
])
def test_huge_catalog_numbers_are_located_errors(envelope: str, axis: str, key: str) -> None:
    with pytest.raises(CatalogError) as info:
        load_catalog(catalog(envelope, axis))
    assert info.value.dotted.startswith(key) and info.value.line is not None
    assert "too large" in info.value.message


def test_axis_warning_shows_short_numbers() -> None:
    with pytest.warns(AcdmWarning) as record:
        load_catalog(catalog(axis="[100000000000000000000000000001, 0, 1]"))
    message = str(record[0].message)
    assert "normalised" in message and len(message) < 300 and "1e+29" in message


def test_huge_dh_values_are_refused_and_large_ones_stay_finite() -> None:
    robot = {"name": "big", "expression": "R1 · R2",
             "modules": {"R1": {"dh": {"a": 1e308, "d": 1e308}},
                         "R2": {"dh": {"a": 1e308, "d": 1e308}}}}
    with pytest.raises(RobotFileError, match="too large") as info:
        acdm.load(robot)
    assert info.value.dotted == "modules.R1.dh.a"
    for dh in robot["modules"].values():  # type: ignore[attr-defined]
        dh["dh"] = {"a": 1e29, "d": 1e29}
    big = acdm.load(robot)
    assert np.isfinite(big.fkine([0.0, 0.0])).all()
    assert np.isfinite(big.dh_table().base).all()
    assert np.isfinite(big.ikine(np.eye(4)).err_pos)


# -- sizes ------------------------------------------------------------------------------

def hostile_yaml(kind: str, size: int = 10_000_000) -> str:
    if kind == "flow list":
        return "a: [" + ",".join(["1"] * (size // 2 - 4)) + "]\n"
    if kind == "block list":
        return "a:\n" + "  - 1\n" * (size // 6)
    if kind == "keys":
        return "".join(f"k{i}: 1\n" for i in range(size // 12))
    return '{"a": [' + ",".join(["1"] * (size // 2 - 6)) + "]}"


@pytest.mark.parametrize("kind", ["flow list", "block list", "keys", "json"])
def test_ten_megabyte_file_is_refused_while_read(tmp_path: Path, kind: str) -> None:
    file = tmp_path / ("big.json" if kind == "json" else "big.yaml")
    file.write_text(hostile_yaml(kind), encoding="utf-8")
    start = time.process_time()
    with pytest.raises(FileError, match="more than 100000 values") as info:
        load_document(file)
    # about 0.5 s on an idle 2-core machine (it took minutes and gigabytes before)
    assert time.process_time() - start < 3.0
    assert info.value.line is not None


def test_reading_a_hostile_file_stays_small(tmp_path: Path) -> None:
    file = tmp_path / "big.yaml"
    file.write_text(hostile_yaml("flow list"), encoding="utf-8")
    tracemalloc.start()
    try:
        with pytest.raises(FileError):
            load_document(file)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak < 100e6  # the text (10 MB) and at most 100,000 values


def test_too_large_file_is_refused_before_reading(tmp_path: Path) -> None:
    file = tmp_path / "huge.yaml"
    file.write_bytes(b"a: " + b"x" * (11 * 2**20))
    with pytest.raises(FileError, match="larger than"):
        load_document(file)


def test_twenty_thousand_chained_definitions_parse_in_linear_time() -> None:
    n = 20_000
    text = "\n".join(f"n{i} = n{i + 1} · R{i}" for i in range(n)) + f"\nn{n} = R{n}\nn0"
    start = time.process_time()
    expr = acdm.parse(text)
    assert time.process_time() - start < 4.0  # about 1 s (quadratic before: minutes)
    assert expr.dof == n + 1


def test_too_many_terms_fail_fast() -> None:
    start = time.process_time()
    with pytest.raises(ParseError, match=f"more than {MAX_TERMS} module terms") as info:
        acdm.parse("R1 · " * 200_000)
    assert time.process_time() - start < 4.0  # 21 s before
    assert len(str(info.value)) < 600  # the excerpt is a line's worth, not 1 MB


# -- deep trees --------------------------------------------------------------------------

def chain_urdf(n: int, effort: str = "10") -> str:
    links = "".join(f'<link name="l{i}"><inertial><mass value="1"/>'
                    f'<inertia ixx="0.1" iyy="0.1" izz="0.1"/></inertial></link>'
                    for i in range(n))
    joints = "".join(f'<joint name="j{i}" type="revolute"><parent link="l{i}"/>'
                     f'<child link="l{i + 1}"/><origin xyz="0 0 0.1"/><axis xyz="0 0 1"/>'
                     f'<limit lower="-1" upper="1" effort="{effort}" velocity="1"/></joint>'
                     for i in range(n - 1))
    return f'<robot name="chain">{links}{joints}</robot>'


def test_a_urdf_chain_of_1500_links() -> None:
    robot = acdm.Robot(import_urdf("chain.urdf", text=chain_urdf(1500)).description)
    assert robot.dof == 1499
    assert robot.fkine(np.zeros(1499))[2, 3] == pytest.approx(149.9)
    assert robot.to_mjcf().count("<body ") == 1500


@pytest.mark.parametrize("value", ["-3", "-0.5"])
def test_negative_effort_is_an_error(value: str) -> None:
    with pytest.raises(UrdfError, match="negative") as info:
        import_urdf("neg.urdf", text=chain_urdf(3, value))
    assert info.value.line is not None


def test_a_long_attribute_is_not_echoed_whole() -> None:
    text = chain_urdf(2).replace('xyz="0 0 0.1"', f'xyz="{"9" * 200_000} 0 0.1"')
    with pytest.raises(UrdfError) as info:
        import_urdf("long.urdf", text=text)
    assert len(str(info.value)) < 400


# -- files named by a robot file -----------------------------------------------------------

@pytest.mark.parametrize("name", ["/etc/passwd", "../../etc/passwd", "/proc/self/environ"])
def test_catalogs_outside_the_folder_are_not_read(tmp_path: Path, name: str) -> None:
    robot = tmp_path / "robot.yaml"
    robot.write_text(f"name: r\ncatalogs: ['{name}']\nexpression: R1\n"
                     "modules: {R1: {type: Type1}}\n", encoding="utf-8")
    with pytest.raises(RobotFileError, match="outside the folder") as info:
        acdm.load(robot)
    assert info.value.dotted == "catalogs.0" and info.value.line == 2
    assert "root:" not in str(info.value)


def test_a_file_that_is_not_a_catalog_is_not_echoed(tmp_path: Path) -> None:
    (tmp_path / "secret.txt").write_text("password: hunter2\nroot:x:0:0\n", encoding="utf-8")
    robot = tmp_path / "robot.yaml"
    robot.write_text("name: r\ncatalogs: [secret.txt]\nexpression: R1\n"
                     "modules: {R1: {type: Type1}}\n", encoding="utf-8")
    with pytest.raises(RobotFileError, match="not a catalog file") as info:
        acdm.load(robot)
    assert "hunter2" not in str(info.value) and "root:x" not in str(info.value)
    with pytest.raises(RobotFileError, match="not a catalog file"):
        acdm.load(robot, allow_paths=["/"])


def test_an_allowed_folder_is_read(tmp_path: Path) -> None:
    robot = tmp_path / "robot.yaml"
    robot.write_text(f"name: r\ncatalogs: ['{EXAMPLES / 'catalog-user.yaml'}']\n"
                     "expression: R1\nmodules: {R1: {type: Type4}}\n", encoding="utf-8")
    with pytest.raises(RobotFileError, match="outside"):
        acdm.load(robot)
    assert acdm.load(robot, allow_paths=[EXAMPLES]).dof == 1


# -- joint ranges ------------------------------------------------------------------------------

def test_fk_outside_the_ranges_warns_or_refuses() -> None:
    robot = acdm.load(EXAMPLES / "paper-6dof.yaml")
    q = [0, 0, 0, 0, 0, 100]
    with pytest.warns(JointLimitWarning, match="R6 = 100 rad"):
        robot.fkine(q)
    with pytest.warns(JointLimitWarning, match="in 2 of 3 joint vectors"):
        robot.gravload(np.array([q, [0.0] * 6, q]))
    with pytest.raises(JointLimitError, match="R6"):
        robot.jacob0(q, check_limits="error")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        robot.fkine(q, check_limits="ignore")
        robot.fkine(np.zeros(6))
    with pytest.raises(ModelError, match="too large"):
        robot.fkine([0, 0, 0, 0, 0, 1e300], check_limits="ignore")


def test_latex_re_parses() -> None:
    expr = acdm.parse("R1_2 · (R2 × R3) · L4 + D5 · N6")
    assert acdm.parse(to_latex(expr)) == expr
