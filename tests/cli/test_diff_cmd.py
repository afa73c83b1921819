"""``acdm diff``: text, JSON, the picture strip, costs; and ``acdm check`` on the robot
of every step written to a file."""

from __future__ import annotations

import json
from pathlib import Path

import acdm
from acdm.io.robot_writer import dump_yaml, robot_mapping
from tests.cli.conftest import EXAMPLES, run_cli

PAPER, WRIST = str(EXAMPLES / "paper-6dof.yaml"), str(EXAMPLES / "spherical-wrist-6dof.yaml")


def test_text_is_the_library_plan() -> None:
    r = run_cli("diff", PAPER, WRIST)
    assert r.code == 0, r.err
    assert r.out.strip() == acdm.reconfiguration(PAPER, WRIST).text()
    assert "8 operations (1 detach, 5 turn, 2 attach), cost 8" in r.out


def test_json_png_and_costs(tmp_path: Path) -> None:
    r = run_cli("diff", PAPER, WRIST, "--format", "json", "--cost", "turn=3")
    assert r.code == 0, r.err
    data = json.loads(r.out)
    assert data["costs"]["turn"] == 3 and data["operations"]["turn"] == 0
    png = tmp_path / "plan.png"  # a short plan: two turns, four pictures
    r = run_cli("diff", str(EXAMPLES / "arm-6dof.yaml"), WRIST, "--format", "json", "--png",
                str(png))
    data = json.loads(r.out)
    assert data["operations"]["turn"] == 2
    assert data["picture"] == str(png) and png.read_bytes()[:4] == b"\x89PNG"
    bad = run_cli("diff", PAPER, WRIST, "--cost", "turn")
    assert bad.code == 2 and "OP=VALUE" in bad.err


def test_acdm_check_accepts_every_step(tmp_path: Path) -> None:
    plan = acdm.reconfiguration(PAPER, WRIST)
    for k, step in enumerate(plan.steps, start=1):
        file = tmp_path / f"step-{k}.yaml"
        file.write_text(dump_yaml(robot_mapping(step.robot)), "utf-8")
        r = run_cli("check", str(file))
        assert r.code == 0, r.err
        assert str(step.robot.expression) in r.out


def test_missing_file_is_usage_error() -> None:
    r = run_cli("diff", PAPER, "no-such.yaml")
    assert r.code == 2 and "no-such.yaml" in r.err


def test_pictures_and_the_inventory(tmp_path: Path) -> None:
    a, b = tmp_path / "a.yaml", tmp_path / "b.yaml"
    a.write_text("name: a\nexpression: R1 * R2\nmodules: {R1: {type: Type2}, R2: {type: Type2}}\n")
    b.write_text("name: b\nexpression: R3 * R1 * R2\n"
                 "modules: {R1: {type: Type2}, R2: {type: Type2}, R3: {type: Type3}}\n")
    folder = tmp_path / "pics"
    r = run_cli("diff", str(a), str(b), "--format", "json", "--pictures", str(folder))
    assert r.code == 0, r.err
    data = json.loads(r.out)
    names = sorted(Path(p).name for p in data["pictures"])
    assert names == ["step-00-before.png", "step-01.png", "step-02.png", "step-03.png",
                     "step-04-after.png", "strip.png"]
    assert all((folder / n).read_bytes()[:4] == b"\x89PNG" for n in names)
    bench = run_cli("diff", str(a), str(b), "--bench-only")
    assert bench.code == 2 and "Type3" in bench.err
    inv = tmp_path / "inv.yaml"
    inv.write_text("name: spare\nunits: {length: mm}\nmodules: {Type3: 1}\n")
    r = run_cli("diff", str(a), str(b), "--inventory", str(inv))
    assert r.code == 0, r.err
    assert "from the inventory" in r.out
