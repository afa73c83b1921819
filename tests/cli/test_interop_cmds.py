"""``acdm export``, ``import``, ``plot``, ``workspace`` and ``animate``."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import acdm
from tests.cli.conftest import EXAMPLES, run_cli

ARM = str(EXAMPLES / "arm-6dof.yaml")
PENDULUM = """<robot name="pendulum">
  <link name="base"/>
  <link name="arm"><inertial><mass value="1"/><origin xyz="0 0 -0.5"/>
    <inertia ixx="0.1" iyy="0.1" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="swing" type="revolute"><parent link="base"/><child link="arm"/>
    <origin xyz="0 0 1"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="10" velocity="2"/></joint>
</robot>
"""


def test_export_writes_urdf_and_mjcf(tmp_path: Path) -> None:
    urdf, mjcf = tmp_path / "a.urdf", tmp_path / "a.xml"
    result = run_cli("export", ARM, "--urdf", str(urdf), "--mjcf", str(mjcf), "--format", "json")
    assert result.code == 0, result.err
    data = json.loads(result.out)
    assert data["files"] == {"urdf": str(urdf), "mjcf": str(mjcf)}
    robot = acdm.load(ARM)
    assert urdf.read_text(encoding="utf-8") == robot.to_urdf()
    assert mjcf.read_text(encoding="utf-8") == robot.to_mjcf()


def test_export_to_stdout_and_usage_errors() -> None:
    result = run_cli("export", ARM, "--urdf", "-")
    assert result.code == 0 and result.out.startswith('<?xml version="1.0"')
    result = run_cli("export", ARM)
    assert result.code == 2 and "give --urdf OUT and/or --mjcf OUT" in result.err


def test_import_urdf_writes_robot_and_catalog(tmp_path: Path) -> None:
    source = tmp_path / "pendulum.urdf"
    source.write_text(PENDULUM, encoding="utf-8")
    result = run_cli("import", str(source), "-o", str(tmp_path / "out"), "--format", "json")
    assert result.code == 0, result.err
    data = json.loads(result.out)
    assert data["expression"] == "L⁰ · R¹" and data["instances"]["R1"]["urdf_joint"] == "swing"
    robot = acdm.load(data["files"]["robot"])
    np.testing.assert_allclose(robot.fkine([0.5])[:3, 3], [0.0, 0.0, 1.0])
    assert robot.limits[0].max_speed == 2.0 and robot.limits[0].peak_effort == 10.0


def test_import_bad_urdf_is_a_clear_error(tmp_path: Path) -> None:
    source = tmp_path / "bad.urdf"
    source.write_text(PENDULUM.replace('<child link="arm"/>', '<child link="hand"/>'),
                      encoding="utf-8")
    result = run_cli("import", str(source), "-o", str(tmp_path / "out"))
    assert result.code == 2
    assert "UrdfError" in result.err and "'hand', which is not defined" in result.err


def test_import_dh_table(tmp_path: Path) -> None:
    table = tmp_path / "t.csv"
    table.write_text("type,alpha,a,d,theta\nR,pi/2,0,400,0\nR,0,300,0,0\n", encoding="utf-8")
    out = tmp_path / "robot.yaml"
    result = run_cli("import", str(table), "--convention", "standard", "-o", str(out))
    assert result.code == 0, result.err
    robot = acdm.load(out)
    T = robot.fkine([0.0, 0.0])
    np.testing.assert_allclose(T[:3, 3], [300.0, 0.0, 400.0], atol=1e-9)
    missing = run_cli("import", str(table), "-o", str(out))
    assert missing.code == 2 and "--convention" in missing.err


def test_plot_png_and_svg(tmp_path: Path) -> None:
    png = tmp_path / "r.png"
    result = run_cli("plot", ARM, "--q", "0 0.3 -0.6 0 0.4 0", "-o", str(png), "--views",
                     "iso,front", "--no-frames")
    assert result.code == 0, result.err
    assert png.read_bytes()[:4] == b"\x89PNG"
    result = run_cli("plot", ARM, "-o", str(tmp_path / "r.svg"), "--views", "iso,back")
    assert result.code == 2 and "unknown view 'back'" in result.err


def test_workspace_json_and_picture(tmp_path: Path) -> None:
    png = tmp_path / "ws.png"
    result = run_cli("workspace", str(EXAMPLES / "scara-4dof.yaml"), "--samples", "20000",
                     "-o", str(png), "--format", "json", "--no-progress")
    assert result.code == 0, result.err
    data = json.loads(result.out)
    assert data["samples"] == 20000 and data["volume"]["value_m3"] > 0
    assert data["volume"]["uncertainty_m3"] > 0 and data["file"] == str(png)
    assert png.is_file()
    text = run_cli("workspace", str(EXAMPLES / "scara-4dof.yaml"), "--samples", "5000",
                   "--no-progress")
    assert text.code == 0 and "volume:" in text.out and "samples: 5,000" in text.out


def test_animate_writes_a_gif(tmp_path: Path) -> None:
    gif = tmp_path / "m.gif"
    ok = run_cli("animate", str(EXAMPLES / "scara-4dof.yaml"), "--path",
                 "0 0 0 0; 1 -1 100 0.5; 0 0 50 0", "-o", str(gif), "--frames", "6",
                 "--format", "json")
    assert ok.code == 0, ok.err
    assert json.loads(ok.out)["waypoints"] == 3 and gif.read_bytes()[:6] == b"GIF89a"


@pytest.mark.parametrize(("path", "message"), [
    ("0 0 0 0", "at least two joint vectors"),
    ("0 0 0 0; 1 2", "--q needs 4 joint values"),
])
def test_animate_bad_paths(tmp_path: Path, path: str, message: str) -> None:
    bad = run_cli("animate", str(EXAMPLES / "scara-4dof.yaml"), "--path", path, "-o",
                  str(tmp_path / "m.gif"))
    assert bad.code == 2 and message in bad.err
