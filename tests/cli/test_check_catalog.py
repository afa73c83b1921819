"""``acdm check`` and ``acdm catalog`` on CoBRA module databases (issue #26): told by
content, reported with modules, joints, connectors and warnings; ``--strict`` refuses
physically inconsistent data (IMPROV's L5) with exit 2."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np

from tests.cli.conftest import run_cli
from tests.sets import IMPROV, PRIMITIVES

L5_NUMBERS = "Izz 0.000743 > Ixx + Iyy = 0.000328 + 0.000328 = 0.000656 kg·m²"


def test_check_reads_the_database_the_docs_name() -> None:
    # Before: "not a file acdm reads".
    res = run_cli("check", str(IMPROV))
    assert res.code == 0, res.err
    assert "ok: CoBRA module database" in res.out
    assert "16 modules, 8 joints, 32 connectors" in res.out
    assert "multi-joint (4): PB21, PB22, PB23, PB24" in res.out
    (warning,) = [line for line in res.out.splitlines() if "warning:" in line]
    assert "L5" in warning and L5_NUMBERS in warning and "modules.14.bodies.0.inertia" in warning


def test_check_takes_a_shipped_sets_name() -> None:
    # Before: "<string>:1:1: the top level must be a mapping" (the name read as YAML text).
    named = run_cli("check", "acdm:improv", "--format", "json")
    by_path = run_cli("check", str(IMPROV), "--format", "json")
    assert named.code == 0, named.err
    assert json.loads(named.out) == json.loads(by_path.out)
    wrong = run_cli("check", "acdm:nope")
    assert wrong.code == 2 and "acdm:geometric-primitives, acdm:improv" in wrong.err


def test_check_as_json_lists_every_module() -> None:
    res = run_cli("check", str(IMPROV), "--format", "json")
    assert res.code == 0, res.err
    data = json.loads(res.out)
    assert (data["valid"], data["kind"], data["format"]) == (True, "catalog", "cobra")
    assert len(data["modules"]) == 16 and data["joints"] == 8 and data["connectors"] == 32
    pb = next(m for m in data["modules"] if m["name"] == "PB21")
    assert pb["kind"] == "N" and pb["joints"] == ["21_joint_1", "21_joint_2"]
    assert [c["id"] for c in pb["connectors"]] == ["21_proximal_connector",
                                                   "21_distal_connector"]
    assert list(data["warnings"]) == ["L5"] and "triangle inequality" in data["warnings"]["L5"]


def test_strict_check_exits_2_at_l5s_inertia() -> None:
    for argv in (("check", str(IMPROV), "--strict"), ("--strict", "check", str(IMPROV)),
                 ("catalog", "--catalog", str(IMPROV), "--strict")):
        res = run_cli(*argv)
        assert res.code == 2, argv
        assert "modules.14.bodies.0.inertia" in res.err and "'L5'" in res.err
        assert "0.000656" in res.err


def test_primitives_have_no_warnings_and_names_with_spaces() -> None:
    res = run_cli("check", str(PRIMITIVES), "--strict")
    assert res.code == 0, res.err
    assert "warning" not in res.out
    assert "I shaped link 0.08-0.08-30" in res.out and "revolute (1): Revolute Joint" in res.out
    show = run_cli("catalog", "--catalog", str(PRIMITIVES), "--show", "L shaped link 0.1-0.08-15")
    assert show.code == 0, show.err
    assert show.out.startswith("L shaped link 0.1-0.08-15: kind L")


def test_catalog_marks_l5_and_explains_it() -> None:
    res = run_cli("catalog", "--catalog", str(IMPROV))
    assert res.code == 0, res.err
    assert any(line.startswith("L5 (!)") for line in res.out.splitlines())
    assert "(!) L5: " in res.out and L5_NUMBERS in res.out
    show = run_cli("catalog", "--catalog", str(IMPROV), "--show", "L5")
    assert "warning:" in show.out and "used as given" in show.out


def test_a_broken_database_is_a_located_error(tmp_path: Path) -> None:
    folder = tmp_path / "db"
    shutil.copytree(PRIMITIVES.parent, folder)
    data = json.loads(PRIMITIVES.read_text())
    pose = np.array(data["modules"][3]["bodies"][0]["connectors"][0]["pose"])
    pose[:3, :3] *= 1.5
    data["modules"][3]["bodies"][0]["connectors"][0]["pose"] = pose.tolist()
    (folder / "modules.json").write_text(json.dumps(data, indent=1))
    res = run_cli("check", str(folder / "modules.json"))
    assert res.code == 2
    assert "modules.3.bodies.0.connectors.0.pose" in res.err
    assert "a rotation scaled by 1.5" in res.err and "internal error" not in res.err


def test_a_robot_with_l5_warns_and_strict_refuses(tmp_path: Path) -> None:
    robot = tmp_path / "with-l5.yaml"
    robot.write_text(
        f"name: with-l5\ncatalogs: [{json.dumps(str(IMPROV))}]\n"
        "expression: L1 · N2 · L3 · N4 · L5 · N6\n"
        "modules: {L1: {type: base}, N2: {type: PB21}, L3: {type: L1}, N4: {type: PB22},"
        " L5: {type: L5}, N6: {type: PB23}}\n")
    allow = ("--allow-path", str(IMPROV.parent))
    res = run_cli("fk", str(robot), "--q", "0 1 0 1 0 0", *allow)
    assert res.code == 0, res.err
    assert "tool pose of N6" in res.out
    assert "warning" in res.err and "'L5'" in res.err and L5_NUMBERS in res.err
    assert res.err.count("triangle inequality") == 1  # said once
    strict = run_cli("fk", str(robot), "--q", "0 1 0 1 0 0", "--strict", *allow)
    assert strict.code == 2
    assert "modules.L5.type" in strict.err and "(strict)" in strict.err


def test_each_module_with_inconsistent_data_is_said_once(tmp_path: Path) -> None:
    folder = tmp_path / "db"
    shutil.copytree(PRIMITIVES.parent, folder)
    data = json.loads(PRIMITIVES.read_text())
    for m in data["modules"]:
        if m["header"]["name"] in ("I shaped link 0.08-0.08-15", "I shaped link 0.08-0.08-30"):
            m["bodies"][0]["inertia"] = [[1e-4, 0, 0], [0, 1e-4, 0], [0, 0, 5e-4]]
    (folder / "modules.json").write_text(json.dumps(data, indent=1))
    (folder / "arm.yaml").write_text(
        "name: arm\ncatalogs: [modules.json]\nexpression: L1 · R2 · L3 · L4 · L5 · L6\n"
        "modules: {L1: {type: Base}, R2: {type: Revolute Joint},"
        " L3: {type: I shaped link 0.08-0.08-15}, L4: {type: I shaped link 0.08-0.08-15},"
        " L5: {type: I shaped link 0.08-0.08-30}, L6: {type: Demo EEF}}\n")
    res = run_cli("fk", str(folder / "arm.yaml"), "--q", "0.3")
    assert res.code == 0, res.err
    said = [line for line in res.err.splitlines() if "triangle inequality" in line]
    assert len(said) == 2
    assert "'I shaped link 0.08-0.08-15'" in said[0]
    assert "'I shaped link 0.08-0.08-30'" in said[1]
    assert "(1 more ModuleDataWarning of I shaped link 0.08-0.08-15 in this run)" in res.err


def test_catalog_takes_a_portable_name_and_names_a_missing_file(tmp_path: Path) -> None:
    """``--catalog acdm:improv`` is the shipped set (as its path is); a file that does not
    exist is a one-line error naming --catalog, the file and the shipped sets."""
    by_name = run_cli("catalog", "--catalog", "acdm:improv", "--format", "json")
    by_path = run_cli("catalog", "--catalog", str(IMPROV), "--format", "json")
    assert by_name.code == 0 and by_path.code == 0
    a, b = json.loads(by_name.out)["types"], json.loads(by_path.out)["types"]
    assert [t["name"] for t in a] == [t["name"] for t in b] and "L5" in {t["name"] for t in a}
    missing = str(tmp_path / "none.yaml")
    res = run_cli("catalog", "--catalog", missing)
    assert res.code == 2 and "--catalog" in res.err and "none.yaml" in res.err
    assert "no such file" in res.err and "acdm:improv" in res.err
    assert "Traceback" not in res.err
    # a long path keeps its end, the file's own name (its start is cut)
    deep = tmp_path / ("d" * 150) / "lost.yaml"
    res = run_cli("catalog", "--catalog", str(deep))
    assert res.code == 2 and "lost.yaml'" in res.err and "…" in res.err
