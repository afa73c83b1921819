"""What every command shares (issue 16): warnings said once, --strict, JSON errors,
subcommand usage, CLI option names in messages, one unit per quantity, progress bars
only on a terminal, and ``check`` for every file kind."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

import acdm

from .conftest import EXAMPLES, run_cli

PAPER = str(EXAMPLES / "paper-6dof.yaml")
TREE = str(EXAMPLES / "torso-two-arms.yaml")


def test_joint_values_outside_the_ranges_warn_once_or_fail_with_strict() -> None:
    run = run_cli("fk", PAPER, "--q", "0 0 0 0 0 100")
    assert run.code == 0 and "tool pose" in run.out
    assert run.err.count("acdm: warning:") == 1
    assert "R6 = 100 rad (range -6.28319 to 6.28319 rad)" in run.err
    assert "--strict" in run.err and "check_limits" not in run.err
    strict = run_cli("fk", PAPER, "--q", "0 0 0 0 0 100", "--strict")
    assert strict.code == 2 and strict.out == ""
    assert "JointLimitError" in strict.err and "R6 = 100 rad" in strict.err
    assert run_cli("fk", PAPER, "--q", "0 0 0 0 0 1").err == ""


def test_errors_and_warnings_are_json_with_format_json(tmp_path: Path) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: r\nexpression: R1 · R1\nmodules: {}\n", encoding="utf-8")
    run = run_cli("check", str(bad), "--format", "json")
    assert run.code == 2 and run.out == ""
    error = json.loads(run.err)["error"]
    assert error["type"] == "RobotFileError" and error["exit_code"] == 2
    assert error["line"] == 2 and error["key_path"] == ["expression"]
    warned = run_cli("fk", PAPER, "--q", "0 0 0 0 0 100", "--format", "json")
    assert json.loads(warned.out)["tool"]
    assert json.loads(warned.err)["warning"]["type"] == "JointLimitWarning"
    usage = run_cli("--format", "json", "fk", PAPER, "--q", "0", "--bogus")
    record = json.loads(usage.err)["error"]
    assert usage.code == 2 and record["type"] == "UsageError"
    assert record["usage"].startswith("usage: acdm fk")


def test_a_bad_option_prints_the_commands_usage() -> None:
    run = run_cli("fk", PAPER, "--q", "0 0 0 0 0 0", "--bogus")
    assert run.code == 2
    assert run.err.startswith("usage: acdm fk") and "unrecognized arguments: --bogus" in run.err


def test_messages_name_options_not_python_arguments() -> None:
    run = run_cli("dh", TREE)
    assert run.code == 2
    assert "name one with --ee R4" in run.err and "end_effector" not in run.err


def test_workspace_volume_has_one_unit() -> None:
    text = run_cli("workspace", PAPER, "--samples", "2000")
    data = json.loads(run_cli("workspace", PAPER, "--samples", "2000", "--format",
                              "json").out)
    assert data["volume"]["value_m3"] > 0
    shown = next(line for line in text.out.splitlines() if line.startswith("volume:"))
    assert f"{data['volume']['value_m3']:.4g} " in shown and shown.endswith("m³")


def test_failed_ik_prints_no_result_table_and_position_only_no_rotation() -> None:
    failed = run_cli("ik", PAPER, "--xyz", "0 -111 9394")
    assert failed.code == 1 and failed.out.startswith("IK FAILED")
    assert "joint  kind" not in failed.out
    solved = run_cli("ik", PAPER, "--xyz", "0 -111 1394")
    assert solved.code == 0 and "joint  kind" in solved.out
    assert "(position only)" in solved.out and "target pose" not in solved.out
    assert "err_rot" not in solved.out
    data = json.loads(run_cli("ik", PAPER, "--xyz", "0 -111 1394", "--format", "json").out)
    assert data["target"] is None and data["target_xyz"] == [0.0, -111.0, 1394.0]


def test_model_lists_dh_columns_in_the_papers_order() -> None:
    out = run_cli("model", PAPER).out
    header = next(line for line in out.splitlines() if line.startswith("i  joint"))
    assert header.split()[2:] == ["alpha_{i-1}", "(rad)", "a_{i-1}", "(mm)", "d_i", "(mm)",
                                  "theta_i", "(rad)"]


@pytest.mark.parametrize(("file", "kind"), [
    ("paper-6dof.yaml", "robot"), ("catalog-user.yaml", "catalog"),
    ("design-inventory.yaml", "inventory"), ("design-task.yaml", "task"),
])
def test_check_knows_every_file_kind(file: str, kind: str) -> None:
    run = run_cli("check", str(EXAMPLES / file), "--format", "json")
    assert run.code == 0, run.err
    assert json.loads(run.out)["kind"] == kind


def test_check_urdf_and_dh_tables(tmp_path: Path) -> None:
    urdf = tmp_path / "arm.urdf"
    urdf.write_text(acdm.load(EXAMPLES / "arm-6dof.yaml").to_urdf(), encoding="utf-8")
    assert json.loads(run_cli("check", str(urdf), "--format", "json").out)["dof"] == 6
    table = tmp_path / "t.csv"
    table.write_text("type,alpha,a,d,theta\nR,0,0,420,0\nR,pi/2,0,0,pi/2\n", encoding="utf-8")
    run = run_cli("check", str(table), "--convention", "modified")
    assert run.code == 0 and "2 joints" in run.out
    bad_inventory = tmp_path / "inv.yaml"
    bad_inventory.write_text("modules: {Type1: 2, Nope: 1}\ndof: 2\n", encoding="utf-8")
    run = run_cli("check", str(bad_inventory))
    assert run.code == 2 and "Nope" in run.err and "valid keys" not in run.err


def test_allow_path_option(tmp_path: Path) -> None:
    robot = tmp_path / "robot.yaml"
    robot.write_text(f"name: r\ncatalogs: ['{EXAMPLES / 'catalog-user.yaml'}']\n"
                     "expression: R1\nmodules: {R1: {type: Type4}}\n", encoding="utf-8")
    refused = run_cli("check", str(robot))
    assert refused.code == 2 and "--allow-path DIR" in refused.err
    assert "allow_paths" not in refused.err
    assert run_cli("check", str(robot), "--allow-path", str(EXAMPLES)).code == 0


@pytest.mark.parametrize("argv", [
    ["animate", PAPER, "--path", "0 0 0 0 0 0; 0.5 0 0 0 0 0", "--frames", "3"],
    ["workspace", PAPER, "--samples", "5000"],
])
def test_no_progress_bars_into_a_pipe(tmp_path: Path, argv: list[str]) -> None:
    if argv[0] == "animate":
        argv = [*argv, "-o", str(tmp_path / "m.gif")]
    done = subprocess.run([sys.executable, "-m", "acdm.cli.main", *argv],
                          capture_output=True, text=True, timeout=300,
                          env={**os.environ, "PYTHONWARNINGS": "ignore"})
    assert done.returncode == 0, done.stderr
    assert "\r" not in done.stderr and "it/s" not in done.stderr
