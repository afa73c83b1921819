"""``acdm torque``: table, max payload, JSON, exit codes 0 / 1 / 2."""

from __future__ import annotations

import json

import pytest

from tests.cli.conftest import EXAMPLES, run_cli

PAPER = str(EXAMPLES / "paper-6dof.yaml")
POSE = "0 60 30 0 45 0"


def test_within_ratings_exit_0() -> None:
    result = run_cli("torque", PAPER, "--q", POSE, "--deg", "--payload", "10kg",
                     "--payload-com", "0 0 50")
    assert result.code == 0, result.err
    out = result.out
    for word in ("torque", "rated", "peak", "margin", "R1", "R6", "max payload", "kg",
                 "verdict: OK"):
        assert word in out
    assert "<--" not in out


def test_over_rating_exit_1_and_marked() -> None:
    result = run_cli("torque", PAPER, "--q", POSE, "--deg", "--payload", "60 kg")
    assert result.code == 1, result.err
    marked = [line for line in result.out.splitlines() if "<-- OVER" in line]
    assert marked and all(line.split()[0] in ("R2", "R3", "R5") for line in marked)
    assert "verdict: FAIL" in result.out


@pytest.mark.parametrize("mass", ["5kg", "5 kg", "5000 g", "5"])
def test_payload_spellings_agree(mass: str) -> None:
    data = json.loads(run_cli("torque", PAPER, "--q", POSE, "--deg", "--payload", mass,
                              "--format", "json").out)
    assert data["payload"]["mass_kg"] == 5.0


def test_json_fields_and_consistency() -> None:
    result = run_cli("torque", PAPER, "--q", POSE, "--deg", "--payload", "60kg", "--format",
                     "json")
    assert result.code == 1
    data = json.loads(result.out)
    assert data["ok"] is False and set(data["failing"]) <= {"R2", "R3", "R5"}
    joints = data["joints"]
    assert [j["name"] for j in joints] == ["R1", "R2", "R3", "R4", "R5", "R6"]
    for j in joints:
        assert j["margin_Nm"] == pytest.approx(j["rated_Nm"] - abs(j["torque_Nm"]))
        assert (j["status"] == "ok") == (abs(j["torque_Nm"]) <= j["rated_Nm"])
    cap = data["max_payload"]["R6"]
    assert cap["rated_kg"] < 60 < cap["peak_kg"] or cap["peak_kg"] < 60
    again = json.loads(run_cli("torque", PAPER, "--q", POSE, "--deg", "--payload",
                               f"{cap['rated_kg']!r}", "--format", "json").out)
    limiting = next(j for j in again["joints"] if j["name"] == cap["rated_joint"])
    assert abs(limiting["torque_Nm"]) == pytest.approx(limiting["rated_Nm"], rel=1e-9)


def test_tree_needs_ee_for_a_payload() -> None:
    tree = str(EXAMPLES / "torso-two-arms.yaml")
    q = "0 0.3 0.2 0.1 -0.3 0.2 0.1"
    assert run_cli("torque", tree, "--q", q).code == 0
    result = run_cli("torque", tree, "--q", q, "--payload", "1kg")
    assert result.code == 2 and "--ee" in result.err
    data = json.loads(run_cli("torque", tree, "--q", q, "--payload", "1kg", "--ee", "R4",
                              "--format", "json").out)
    assert list(data["max_payload"]) == ["R4"]
    both = json.loads(run_cli("torque", tree, "--q", q, "--format", "json").out)
    assert set(both["max_payload"]) == {"R4", "R7"}


@pytest.mark.parametrize("argv", [
    ("--q", "0 0 0"),                                   # wrong count
    ("--q", POSE, "--payload=-3kg"),                    # negative mass
    ("--q", POSE, "--payload", "5 lb"),                 # unknown unit
    ("--q", POSE, "--payload-com", "0 0"),              # two numbers
    ("--q", POSE, "--payload-com", "0 0 __import__"),   # not a number
    ("--q", POSE, "--gravity", "0 0 nan"),              # not finite
    ("--q", "0 0 0 0 0 x"),
])
def test_bad_input_exit_2(argv: tuple[str, ...]) -> None:
    result = run_cli("torque", PAPER, *argv)
    assert result.code == 2, (argv, result.out, result.err)
    assert "Traceback" not in result.err and result.err.startswith("acdm: error")
