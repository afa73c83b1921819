"""``acdm import`` / ``acdm export`` of a ROS package's URDF (issues 30 and 31)."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from tests.cli.conftest import run_cli

DATA = Path(__file__).resolve().parents[2] / "examples" / "ros"
URDF = DATA / "tiny_arm_description" / "urdf" / "tiny_arm.urdf"
NAMES = re.compile(r'<(link|joint) name="([^"]*)"')


def test_import_with_package_path_then_export_keeps_names_and_meshes(tmp_path: Path) -> None:
    mujoco = pytest.importorskip("mujoco")
    out = tmp_path / "robot"
    result = run_cli("import", str(URDF), "-o", str(out), "--package-path", str(DATA),
                     "--package-path", str(tmp_path), "--format", "json")
    assert result.code == 0, result.err
    data = json.loads(result.out)
    assert data["expression"] == "L⁰ · R¹ · R² · R³ · L⁴"
    assert data["frames"] == {"base": {"parent": "L0", "urdf_joint": "base_link-base"},
                              "flange": {"parent": "R3", "urdf_joint": "joint_a3-flange"}}
    assert len(data["meshes"]) == 4 and all(Path(m).is_file() for m in data["meshes"])
    assert {(d["urdf_link"], d["use"]) for d in data["dropped"]} == {
        ("link_2", "visual"), ("link_3", "collision")}
    robot_file = data["files"]["robot"]
    assert run_cli("fk", robot_file, "--q", "0.1 0.2 0.3").code == 0  # no --ee needed
    urdf, mjcf = tmp_path / "x" / "tiny.urdf", tmp_path / "x" / "tiny.xml"
    result = run_cli("export", robot_file, "--urdf", str(urdf), "--mjcf", str(mjcf))
    assert result.code == 0, result.err
    assert sorted(NAMES.findall(urdf.read_text(encoding="utf-8"))) == sorted(
        NAMES.findall(URDF.read_text(encoding="utf-8")))
    assert mujoco.MjModel.from_xml_path(str(mjcf)).ngeom == 6


def test_import_text_says_which_meshes_were_dropped_and_why(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("ROS_PACKAGE_PATH", raising=False)
    result = run_cli("import", str(URDF), "-o", str(tmp_path / "a"))
    assert result.code == 0, result.err
    assert "note: 4 shapes dropped (base_link: visual base.stl; base_link: collision " \
           "base.stl; link_1: visual link_1.stl; link_2: collision link_2.stl): package " \
           "'tiny_arm_description' was not found" in result.out
    assert "give --package-path DIR or set ROS_PACKAGE_PATH" in result.out
    assert "COLLADA (.dae) meshes are not supported" in result.out
    assert "copied 1 mesh file(s)" in result.out  # link_3's, by its relative path
    monkeypatch.setenv("ROS_PACKAGE_PATH", str(DATA))
    result = run_cli("import", str(URDF), "-o", str(tmp_path / "b"))
    assert "copied 4 mesh file(s)" in result.out
    assert "'flange', 'tool0'" in result.out and "frames, not end effectors" in result.out


def test_check_and_load_of_the_urdf_use_ros_package_path(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("ROS_PACKAGE_PATH", str(DATA))
    result = run_cli("check", str(URDF))
    assert result.code == 0, result.err
    assert "frames, not end effectors" in result.out
    assert "'missing_description' was not found" in result.out
    assert "'tiny_arm_description' was not found" not in result.out


def test_check_takes_package_paths_too(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("ROS_PACKAGE_PATH", raising=False)
    assert "'tiny_arm_description' was not found" in run_cli("check", str(URDF)).out
    result = run_cli("check", str(URDF), "--package-path", str(DATA))
    assert result.code == 0 and "'tiny_arm_description' was not found" not in result.out
    assert "3 joints, 5 links and 2 frame(s)" in result.out
