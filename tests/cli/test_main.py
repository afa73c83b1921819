"""The command line: exit codes, formats, errors without tracebacks."""

from __future__ import annotations

import io
import json

import pytest

from tests.cli.conftest import EXAMPLES, run_cli


def test_help_exits_zero() -> None:
    result = run_cli("--help")
    assert result.code == 0
    assert "parse" in result.out and "check" in result.out


def test_usage_error_is_exit_2() -> None:
    assert run_cli().code == 2
    assert run_cli("frobnicate").code == 2
    assert run_cli("parse", "R1", "--format", "xml").code == 2


def test_parse_readme_example() -> None:
    result = run_cli("parse", "R1·(R2×R3)·L4 + D5")
    assert result.code == 0, result.err
    assert "DOF:       4" in result.out
    assert "R¹ · (R² × R³) · L⁴ + D⁵" in result.out or "D⁵ + R¹" in result.out


def test_parse_json_roundtrips_canonical_form() -> None:
    result = run_cli("parse", "R1 . (R2 x R3) . L4_2", "--format", "json")
    assert result.code == 0, result.err
    data = json.loads(result.out)
    assert data["dof"] == 3
    assert [i["name"] for i in data["instances"]] == ["R1", "R2", "R3", "L4"]
    assert data["instances"][3]["surface"] == 2
    again = json.loads(run_cli("parse", data["canonical"], "--format", "json").out)
    assert again["canonical"] == data["canonical"]
    again = json.loads(run_cli("parse", data["ascii"], "--format", "json").out)
    assert again["canonical"] == data["canonical"]


def test_format_before_the_command() -> None:
    result = run_cli("--format", "json", "parse", "R1")
    assert json.loads(result.out)["dof"] == 1


def test_parse_error_is_exit_2_with_caret_and_no_traceback() -> None:
    result = run_cli("parse", "R1 · · R2")
    assert result.code == 2
    assert result.out == ""
    assert "1:6" in result.err and "^" in result.err
    assert "Traceback" not in result.err


def test_parse_reads_stdin() -> None:
    result = run_cli("parse", "-", stdin="wrist = R5 × R6\nR1 · R2 · wrist\n")
    assert result.code == 0, result.err
    assert "DOF:       4" in result.out


def test_check_paper_robot() -> None:
    result = run_cli("check", str(EXAMPLES / "paper-6dof.yaml"))
    assert result.code == 0, result.err
    assert "6 DOF" in result.out
    data = json.loads(run_cli("check", str(EXAMPLES / "paper-6dof.yaml"),
                              "--format", "json").out)
    assert data["kind"] == "robot" and data["dof"] == 6


def test_check_every_example_robot() -> None:
    files = sorted(f for f in EXAMPLES.glob("*.yaml")
                   if "expression:" in f.read_text(encoding="utf-8")
                   or f.name.startswith("catalog"))
    assert len([f for f in files if not f.name.startswith("catalog")]) >= 5
    for file in files:
        result = run_cli("check", str(file))
        assert result.code == 0, (file, result.err)


def test_check_bad_file_reports_key_path_and_line(tmp_path) -> None:  # type: ignore[no-untyped-def]
    file = tmp_path / "r.yaml"
    file.write_text("name: t\nexpression: R1 · D2\nmodules:\n  R1: {type: Type1}\n"
                    "  D2: {type: Type1}\n", encoding="utf-8")
    result = run_cli("check", str(file))
    assert result.code == 2
    assert f"{file}:5" in result.err and "modules.D2.type" in result.err
    assert "Traceback" not in result.err


def test_check_missing_file_is_exit_2() -> None:
    result = run_cli("check", "/nonexistent/robot.yaml")
    assert result.code == 2
    assert "Traceback" not in result.err


def test_check_user_catalog() -> None:
    result = run_cli("check", str(EXAMPLES / "catalog-user.yaml"))
    assert result.code == 0, result.err
    assert "user module type" in result.out


def test_catalog_lists_builtin_types() -> None:
    result = run_cli("catalog")
    assert result.code == 0, result.err
    for name in ("Type1", "Type2", "Type3", "Link100"):
        assert name in result.out
    data = json.loads(run_cli("catalog", "--format", "json").out)
    by_name = {t["name"]: t for t in data["types"]}
    assert by_name["Type1"]["rated_torque_Nm"] == 580
    assert by_name["Type2"]["peak_torque_Nm"] == 750
    assert by_name["Type3"]["mass_kg"] == 5.5


def test_catalog_with_user_file() -> None:
    result = run_cli("catalog", "--catalog", str(EXAMPLES / "catalog-user.yaml"),
                     "--format", "json")
    assert result.code == 0, result.err
    names = {t["name"] for t in json.loads(result.out)["types"]}
    assert {"Type1", "Link100"} <= names and len(names) > 6


def test_every_command_module_registers_its_command() -> None:
    import argparse

    from acdm.cli.main import COMMAND_SUMMARIES, build_parser

    parser = build_parser()  # every command in full
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    assert set(sub.choices) == set(COMMAND_SUMMARIES)


def test_help_imports_no_command_module() -> None:
    import subprocess
    import sys

    code = ("import io, sys, contextlib\nfrom acdm.cli.main import main\n"
            "main(['--help'], stdout=io.StringIO())\n"
            "print(sorted(m for m in sys.modules if m.endswith('_cmd') or m == 'pydantic'))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True, timeout=120).stdout
    assert out.strip() == "[]"


def test_a_lost_cluster_is_a_failed_computation_not_bad_input(
        monkeypatch: pytest.MonkeyPatch) -> None:
    from distributed.comm.core import CommClosedError

    import acdm.cli.parse_cmd as parse_cmd

    def lost(*_: object) -> int:
        raise CommClosedError("in <TCP (closed)>: Stream is closed")

    monkeypatch.setattr(parse_cmd, "run", lost)
    from acdm.cli.main import main

    err = io.StringIO()
    assert main(["parse", "R1 * R2"], stdout=io.StringIO(), stderr=err) == 1
    assert "Stream is closed" in err.getvalue()
    missing = io.StringIO()
    assert main(["check", "no-such-file.yaml"], stdout=io.StringIO(), stderr=missing) == 2
