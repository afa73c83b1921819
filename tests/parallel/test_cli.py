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
        "hybrid-3rpr-arm": "160 200 190 0.4 -0.7", "delta-parallelograms": "0.3 -0.1 0.2",
        "stacked-3rpr": "180 175 180 55 50 35", "arm-parallel-wrist": "0.4 -0.6 160 140"}
OVERCONSTRAINED = {"delta-parallelograms": 0}  # the count of an overconstrained mechanism


def _file(name: str) -> str:
    return str(EXAMPLES / f"{name}.yaml")


@pytest.mark.parametrize("name", CLOSED_EXAMPLES)
def test_check_reports_the_closed_chain(name: str) -> None:
    result = run_cli("check", _file(name), "--format", "json")
    assert result.code == 0, result.err
    data = json.loads(result.out)["closed_chain"]
    mob = data["mobility"]
    assert mob["rank"]["mobility"] == robot(name).dof
    assert mob["grubler"]["mobility"] == OVERCONSTRAINED.get(name, robot(name).dof)
    text = run_cli("check", _file(name)).out
    assert "closed chain:" in text and "Grübler–Kutzbach" in text


@pytest.mark.parametrize("name", CLOSED_EXAMPLES)
def test_model_shows_both_mobility_counts(name: str) -> None:
    result = run_cli("model", _file(name))
    assert result.code == 0, result.err
    assert "Grübler–Kutzbach: M = Σf − " in result.out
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


def test_fk_all_modes() -> None:
    q = " ".join(repr(float(v)) for v in leg_lengths("stewart-6ups",
                                                       robot("stewart-6ups").home().platform))
    result = run_cli("fk", _file("stewart-6ups"), "--q", q, "--modes", "all", "--format", "json")
    assert result.code == 0, result.err
    data = json.loads(result.out)
    assert data["search"] == "multi-start" and len(data["modes"]) == 8
    text = run_cli("fk", _file("planar-3rpr"), "--q", FK_Q["planar-3rpr"], "--modes", "all").out
    assert "every real assembly mode sought (sextic)" in text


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
    ("delta-parallelograms", ["--xyz", "80 -40 -500", "--rpy", "0 0 0"]),
    ("stacked-3rpr", ["--xyz", "215 110 0", "--rpy", "0 0 0.5"]),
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


def _massive_stewart(tmp_path: Path) -> str:
    """The Stewart platform with module masses and ratings (joints Type3, legs Linear300
    with a 400..900 mm stroke, platform Link100), as a robot file."""
    import yaml

    from tests.parallel.helpers import raw

    data = raw("stewart-6ups")
    types = {"R": {"type": "Type3"}, "D": {"type": "Linear300", "range": [400, 900]},
             "L": {"type": "Link100"}}
    data["modules"] = {n: {**b, **types[n[0]]} for n, b in data["modules"].items()}
    path = tmp_path / "stewart-massive.yaml"
    path.write_text(yaml.safe_dump(data, allow_unicode=True), encoding="utf-8")
    return str(path)


def test_torque_of_a_closed_chain_against_its_ratings(tmp_path: Path) -> None:
    file = _massive_stewart(tmp_path)
    q = "650 650 650 650 650 650"
    ok = run_cli("torque", file, "--q", q, "--payload", "5kg", "--format", "json")
    assert ok.code == 0, ok.err
    data = json.loads(ok.out)
    r = robot("stewart-6ups")
    assert data["actuated"] == list(r.actuated) and len(data["q"]) == len(r.joint_names)
    forces = {j["name"]: j for j in data["joints"]}
    def effort(j: dict) -> float:  # the unit is in the key: N·m for R, N for D
        return j["torque_Nm"] if j["kind"] == "R" else j["force_N"]

    assert all(effort(forces[n]) == 0.0 for n in r.passive)  # passive joints carry none
    legs = [forces[n] for n in r.actuated]
    from acdm.catalog import builtin_catalog

    rated = builtin_catalog()["Linear300"].joint.rated_effort  # type: ignore[union-attr]
    assert all(j["rated_N"] == rated and j["status"] == "ok" and effort(j) > 0 for j in legs)
    cap = data["max_payload"]["L37"]
    assert cap["rated_kg"] > 5 and cap["rated_joint"] in r.actuated
    heavy = run_cli("torque", file, "--q", q, "--payload", f"{cap['rated_kg'] * 1.01!r}")
    assert heavy.code == 1 and "verdict: FAIL" in heavy.out and "<-- OVER" in heavy.out
    text = run_cli("torque", file, "--q", q, "--payload", "5kg").out
    assert "passive joints carry no torque" in text and "max payload" in text


def test_simulate_a_closed_chain(tmp_path: Path) -> None:
    file = _massive_stewart(tmp_path)
    out = tmp_path / "sim"
    result = run_cli("simulate", file, "--from", "600 600 600 600 600 600", "--to",
                     "680 640 660 700 650 620", "--duration", "1", "--rate", "8", "-o",
                     str(out), "--no-progress", "--frames", "4", "--format", "json")
    assert result.code == 0, result.err + result.out
    data = json.loads(result.out)
    assert data["samples"] == 9 and data["verdict"] == "ok"
    assert {p.name for p in out.iterdir()} == {"trajectory.csv", "joints.png", "motion.gif"}
    header = (out / "trajectory.csv").read_text(encoding="utf-8").splitlines()[0]
    assert "q_R2 [rad]" in header and "tau_D3 [N]" in header
    refused = run_cli("simulate", file, "--from", "600 600 600 600 600 600", "--to",
                      "680 640 660 700 650 620", "--cartesian", "-o", str(out))
    assert refused.code == 2 and "actuated values" in refused.err


def test_a_motion_leaving_the_workspace_stops_where_it_cannot_be_assembled(tmp_path: Path
                                                                          ) -> None:
    import acdm
    from acdm.motion.closed import actuated_trajectory, simulate_closed

    r = acdm.load(_massive_stewart(tmp_path))
    traj = actuated_trajectory(r.mechanism, [600.0] * 6, [300.0] * 6, duration=1, rate=10)
    res = simulate_closed(r.mechanism, traj)
    assert res.ik_failed_at is not None and 0 < res.ik_failed_at < len(traj)
    assert len(res.trajectory) == res.ik_failed_at and res.solver == "FK" and not res.ok
    assert "cannot be assembled" in res.ik_reason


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
