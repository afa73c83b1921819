"""``acdm fk``, ``ik``, ``model`` and ``check`` on every closed-chain example and the tree."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from tests.cli.conftest import run_cli
from tests.parallel.helpers import CLOSED_EXAMPLES, EXAMPLES, leg_lengths, robot

FK_Q = {"five-bar": "1.2 1.9", "planar-3rpr": "160 200 190",
        "stewart-6ups": "700 700 700 700 700 700", "delta": "0.3 -0.1 0.2",
        "hybrid-3rpr-arm": "160 200 190 0.4 -0.7"}


def _file(name: str) -> str:
    return str(EXAMPLES / f"{name}.yaml")


@pytest.mark.parametrize("name", CLOSED_EXAMPLES)
def test_check_reports_the_closed_chain(name: str) -> None:
    result = run_cli("check", _file(name), "--format", "json")
    assert result.code == 0, result.err
    data = json.loads(result.out)["closed_chain"]
    mob = data["mobility"]
    assert mob["grubler"]["mobility"] == mob["rank"]["mobility"] == robot(name).dof
    text = run_cli("check", _file(name)).out
    assert "closed chain:" in text and "Grübler–Kutzbach" in text


@pytest.mark.parametrize("name", CLOSED_EXAMPLES)
def test_model_shows_both_mobility_counts(name: str) -> None:
    result = run_cli("model", _file(name))
    assert result.code == 0, result.err
    assert "Grübler–Kutzbach: M = Σf − λ·L" in result.out
    assert "rank of the loop-closure Jacobian" in result.out
    assert "reference assembly: residual" in result.out


def test_model_json_and_markdown(tmp_path: Path) -> None:
    md = tmp_path / "five.md"
    result = run_cli("model", _file("five-bar"), "--format", "json", "--markdown", str(md))
    assert result.code == 0, result.err
    data = json.loads(result.out)
    assert data["mobility"]["rank"]["mobility"] == 2 and data["actuated"] == ["R1", "R6"]
    assert "theta_{1}" in md.read_text(encoding="utf-8")


@pytest.mark.parametrize("name", CLOSED_EXAMPLES)
def test_fk_prints_an_assembled_pose(name: str) -> None:
    result = run_cli("fk", _file(name), "--q", FK_Q[name], "--format", "json")
    assert result.code == 0, result.err
    data = json.loads(result.out)
    assert data["success"] and data["residual"] <= 1e-9 and data["modes"]
    assert len(data["q_actuated"]) == robot(name).dof
    if name == "stewart-6ups":
        T = np.array(data["platform"])
        assert np.abs(leg_lengths(name, T) - 700.0).max() <= 1e-9
    text = run_cli("fk", _file(name), "--q", FK_Q[name], "--all").out
    assert "passive joints:" in text and "platform pose" in text and "frame after" in text


def test_fk_that_cannot_assemble_exits_1() -> None:
    result = run_cli("fk", _file("five-bar"), "--q", "pi 0")
    assert result.code == 1 and "FK FAILED" in result.out and "cannot be assembled" in result.out
    assert run_cli("fk", _file("five-bar"), "--q", "1 2 3").code == 2  # wrong count


@pytest.mark.parametrize(("name", "args"), [
    ("five-bar", ["--xyz", "100 250 0"]),
    ("planar-3rpr", ["--xyz", "190 125 0", "--rpy", "0 0 0.5"]),
    ("stewart-6ups", ["--xyz", "30 -20 650", "--rpy", "0.1 -0.05 0.2"]),
    ("delta", ["--xyz", "80 -40 -500", "--rpy", "0 0 0"]),
    ("hybrid-3rpr-arm", ["--xyz", "380 190 0", "--rpy", "0 0 0.6"]),
])
def test_ik_solves_and_roundtrips(name: str, args: list[str]) -> None:
    result = run_cli("ik", _file(name), *args, "--format", "json")
    assert result.code == 0, result.err + result.out
    data = json.loads(result.out)
    assert data["success"]
    r = robot(name)
    fk = r.fkine(data["q_actuated"], q0=data["q"], seeds=0)
    target = np.array(data["target"])
    cols = slice(0, 4) if "--rpy" in args else slice(3, 4)  # position only without --rpy
    assert np.abs(fk.pose[:3, cols] - target[:3, cols]).max() <= 1e-8
    if name == "stewart-6ups":
        assert all(leg["method"] == "closed-form" for leg in data["legs"])


def test_ik_platform_flag_and_unreachable() -> None:
    result = run_cli("ik", _file("planar-3rpr"), "--xyz", "190 125 0", "--rpy", "0 0 0.5",
                     "--platform")
    assert result.code == 0 and "platform target" in result.out
    far = run_cli("ik", _file("five-bar"), "--xyz", "100 600 0")
    assert far.code == 1 and "IK FAILED" in far.out


def test_tree_example_works_with_every_command() -> None:
    tree = _file("torso-two-arms")
    assert run_cli("check", tree).code == 0
    model = run_cli("model", tree)
    assert model.code == 0 and "M = Σf = 7 (no loops)" in model.out
    data = json.loads(run_cli("model", tree, "--format", "json").out)
    assert data["mobility"]["mobility"] == 7
    fk = run_cli("fk", tree, "--q", "0.1 0.2 0.3 0.4 0.5 0.6 0.7", "--format", "json")
    assert fk.code == 0
    T = np.array(json.loads(fk.out)["tool"]["R7"])
    xyz = " ".join(f"{v:.12f}" for v in T[:3, 3])
    ik = run_cli("ik", tree, "--xyz", xyz, "--ee", "R7", "--format", "json")
    assert ik.code == 0, ik.err + ik.out
    assert json.loads(ik.out)["success"]
