"""``acdm design`` (run and show) on a small search, in one process."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
import yaml

from tests.cli.conftest import run_cli

INVENTORY = {"name": "tiny", "modules": {"Type2": 1, "Type3": 2}, "dof": 3,
             "surfaces": [1, 2], "tool": {"xyz": [0, 0, 20]}}
TASK = {"name": "one-point", "targets": [{"xyz": [417.5, 129.1, 166]}], "payload": {"mass": 1},
        "ik": {"restarts": 4}}


@pytest.fixture(scope="module")
def search(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, dict]:
    folder = tmp_path_factory.mktemp("design")
    inv, task = folder / "inv.yaml", folder / "task.yaml"
    inv.write_text(yaml.safe_dump(INVENTORY, sort_keys=False))
    task.write_text(yaml.safe_dump(TASK, sort_keys=False))
    db = folder / "r.db"
    r = run_cli("design", str(inv), str(task), "-o", str(db), "--single-process",
                "--no-progress", "--format", "json")
    assert r.code == 0, r.err
    assert "acdm design: design space:" in r.err and "distinct mechanisms:" in r.err
    return db, json.loads(r.out)


def test_run_reports_the_space_and_the_ranking(search: tuple[Path, dict]) -> None:
    _, data = search
    space = data["space"]
    assert space["raw"] >= space["enumerated"] >= space["distinct"] > 0
    assert data["complete"] and data["evaluated"] == space["distinct"]
    assert data["feasible"] == len(data["ranked"]) or len(data["ranked"]) == 10
    assert data["feasible"] > 0 and data["ranked"][0]["rank"] == 1
    assert data["ranked"][0]["on_front"] and set(data["ranked"][0]["objectives"]) == {
        "modules", "mass_kg", "manipulability", "torque_margin"}
    assert sum(data["stages"].values()) == data["evaluated"]
    assert data["run"]["phases"]["evaluate"]["candidates"] == data["evaluated"]


def test_show_writes_plot_and_robot_files(search: tuple[Path, dict], tmp_path: Path) -> None:
    db, _ = search
    r = run_cli("design", "show", str(db), "--top", "3", "--pareto", str(tmp_path / "f.png"),
                "--robots", str(tmp_path / "best"), "--best", "2")
    assert r.code == 0, r.err
    lines = r.out.splitlines()
    assert lines[0].startswith("search 'tiny' × 'one-point':")
    table = [line for line in lines if line[:1].isdigit()]
    assert [line.split()[0] for line in table] == ["1", "2", "3"][:len(table)]
    assert (tmp_path / "f.png").read_bytes()[:4] == b"\x89PNG"
    files = sorted((tmp_path / "best").iterdir())
    assert [f.name for f in files] == ["design-01.yaml", "design-02.yaml"][:len(files)]
    model = run_cli("model", str(files[0]))
    assert model.code == 0, model.err


def test_explicit_run_word_and_no_feasible_exit_code(tmp_path: Path) -> None:
    inv, task = tmp_path / "inv.yaml", tmp_path / "task.yaml"
    inv.write_text(yaml.safe_dump(INVENTORY, sort_keys=False))
    task.write_text(yaml.safe_dump({"targets": [{"xyz": [5000, 0, 0]}]}))
    r = run_cli("design", "run", str(inv), str(task), "-o", str(tmp_path / "r.db"),
                "--single-process", "--no-progress")
    assert r.code == 1 and "no feasible configuration" in r.out
    assert "reach" in r.out


@pytest.mark.parametrize(("argv", "words"), [
    (["design", "a.yaml"], "'run' takes an INVENTORY and a TASK"),
    (["design", "a.yaml", "b.yaml"], "-o RESULTS.db"),
    (["design", "show"], "'show' takes one results file"),
    (["design", "show", "r.db", "--top", "-1"], "must be ≥ 0"),
    (["design", "a.yaml", "b.yaml", "-o", "x.db", "--workers", "0"], "--workers"),
])
def test_usage_errors(argv: list[str], words: str) -> None:
    r = run_cli(*argv)
    assert r.code == 2 and words in r.err and "usage: acdm design" in r.err


def test_bad_files(tmp_path: Path) -> None:
    r = run_cli("design", "show", str(tmp_path / "missing.db"))
    assert r.code == 2 and "results file not found" in r.err
    junk = tmp_path / "junk.db"
    junk.write_text("not sqlite at all, " * 100)
    r = run_cli("design", "show", str(junk))
    assert r.code == 2 and "not a results file" in r.err
    bad = tmp_path / "inv.yaml"
    bad.write_text("modules:\n  Tpye1: 2\n")
    r = run_cli("design", str(bad), str(bad), "-o", str(tmp_path / "r.db"))
    assert r.code == 2 and "inv.yaml:2:3: modules.Tpye1: unknown module type" in r.err
    assert "Traceback" not in r.err


def test_a_used_results_file_needs_resume_or_overwrite_and_no_wal_is_left(
        search: tuple[Path, dict], tmp_path: Path) -> None:
    """A run closes its SQLite file out of WAL mode (no ``-wal``/``-shm`` beside it); a
    second run into the same file is refused naming --resume and --overwrite, and
    --overwrite replaces it."""
    db, first = search
    folder = db.parent
    assert not (folder / "r.db-wal").exists() and not (folder / "r.db-shm").exists()
    shown = run_cli("design", "show", str(db))  # a reader leaves nothing behind either
    assert shown.code == 0 and not (folder / "r.db-shm").exists()
    target = tmp_path / "again.db"
    target.write_bytes(db.read_bytes())
    argv = ["design", str(folder / "inv.yaml"), str(folder / "task.yaml"), "-o", str(target),
            "--single-process", "--no-progress"]
    refused = run_cli(*argv)
    assert refused.code == 2 and "--resume" in refused.err and "--overwrite" in refused.err
    again = run_cli(*argv, "--overwrite", "--format", "json")
    assert again.code == 0, again.err
    assert json.loads(again.out)["evaluated"] == first["evaluated"]
    both = run_cli(*argv, "--overwrite", "--resume")
    assert both.code == 2 and "give one of them" in both.err
