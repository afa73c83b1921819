"""``acdm check TASK [--solution SOLUTION]``: text, --format json, exit codes."""

from __future__ import annotations

import json
from pathlib import Path

from tests.cli.conftest import run_cli
from tests.sets import IMPROV
from tests.tasks.conftest import DATA, verdicts


def _case(name: str) -> tuple[str, str]:
    case = next(c for c in verdicts() if c["case"] == name)
    return str(DATA / case["task"]), str(DATA / case["solution"])


def test_a_valid_solution_exits_0() -> None:
    task, solution = _case("ptp3_valid")
    cost = next(c for c in verdicts() if c["case"] == "ptp3_valid")["cost"]
    run = run_cli("check", task, "--solution", solution)
    assert run.code == 0, run.err
    assert run.out.startswith("valid: solution") and f"cost {cost:.10g}" in run.out


def test_an_invalid_solution_exits_1_with_exactly_the_json_verdict() -> None:
    task, solution = _case("ptp1_tau_limit")
    run = run_cli("check", task, "--solution", solution, "--format", "json")
    assert run.code == 1, run.err
    data = json.loads(run.out)
    assert list(data) == ["valid", "cost", "failures"]
    assert data["valid"] is False
    assert data["failures"][0] == {"kind": "tau", "goal": None, "t_s": 0.02}
    assert all(list(f) == ["kind", "goal", "t_s"] for f in data["failures"])
    text = run_cli("check", task, "--solution", solution)
    assert text.code == 1 and "NOT valid" in text.out and "tau (t = 0.02 s)" in text.out


def test_the_task_alone_is_validated() -> None:
    run = run_cli("check", str(DATA / "simple" / "PTP_3.json"), "--format", "json")
    assert run.code == 0, run.err
    data = json.loads(run.out)
    assert data["kind"] == "cobra-task" and data["id"] == "simple/PTP_3"
    assert [g["type"] for g in data["goals"]] == ["Reach"] * 3


def test_bad_input_exits_2(tmp_path: Path) -> None:
    task, solution = _case("ptp3_valid")
    other, _ = _case("empty_valid")
    run = run_cli("check", other, "--solution", solution)
    assert run.code == 2 and "taskID" in run.err
    bad = tmp_path / "bad.json"
    data = json.loads(Path(task).read_text())
    data["goals"][0]["type"] = "cover"
    bad.write_text(json.dumps(data))
    run = run_cli("check", str(bad))
    assert run.code == 2 and "goals.0.type" in run.err
    sol = json.loads(Path(solution).read_text())
    sol["moduleSet"] = "Unknown"
    wrong = tmp_path / "s.json"
    wrong.write_text(json.dumps(sol))
    run = run_cli("check", task, "--solution", str(wrong))
    assert run.code == 2 and "--modules" in run.err
    improv = str(IMPROV)
    run = run_cli("check", task, "--solution", str(wrong), "--modules", improv)
    assert run.code == 0, run.err
    sol["moduleOrder"][3] = "999"
    wrong.write_text(json.dumps(sol))
    run = run_cli("check", task, "--solution", str(wrong), "--modules", improv)
    assert run.code == 2 and "module '999'" in run.err and "moduleOrder.3" in run.err


def test_modules_takes_a_portable_name_and_a_missing_file_is_a_clear_error(
        tmp_path: Path) -> None:
    """``--modules acdm:improv`` is the shipped IMPROV set; an unknown portable name and
    a file that does not exist are one-line errors naming --modules and the valid
    sets, not tracebacks."""
    task, solution = _case("ptp3_valid")
    sol = json.loads(Path(solution).read_text())
    sol["moduleSet"] = "Unknown"  # so the database must come from --modules
    wrong = tmp_path / "s.json"
    wrong.write_text(json.dumps(sol))
    run = run_cli("check", task, "--solution", str(wrong), "--modules", "acdm:improv")
    assert run.code == 0, run.err
    for bad, says in (("acdm:nope", "not a module set that ships"),
                      (str(tmp_path / "none.json"), "no such file")):
        run = run_cli("check", task, "--solution", str(wrong), "--modules", bad)
        assert run.code == 2 and says in run.err and "--modules" in run.err, run.err
        assert "acdm:improv" in run.err and "Traceback" not in run.err
