"""What the page says in its own words: structural edits (a leg removed), errors without
a file's key paths, distinct assembly-mode names, a mobility line that agrees with
itself, a joint check that claims only what it checked, snapped symbolic numbers and
no negative zeros."""

from __future__ import annotations

import copy
import re
from typing import Any

import numpy as np
import pytest
from starlette.testclient import TestClient

from acdm.web.checks import torque_verdict
from acdm.web.wording import key_words, snap_decimal

THREE_LEGS = "(R1 · D2 · R3 + R4 · D5 · R6 + R7 · D8 · R9) · L10"
TWO_LEGS = "(R1 · D2 · R3 + R4 · D5 · R6) · L10"


def example(client: TestClient, name: str) -> dict[str, Any]:
    data: dict[str, Any] = client.get(f"/api/examples/{name}").json()["robot"]
    return data


def test_removing_a_leg_drops_its_anchors(client: TestClient) -> None:
    robot = example(client, "planar-3rpr")
    assert robot["expression"] == THREE_LEGS
    edited = copy.deepcopy(robot)
    edited["expression"] = TWO_LEGS  # the page edits the expression; the rest stays
    r = client.post("/api/model", json={"robot": edited})
    assert r.status_code == 200, r.text
    data = r.json()
    assert data["legs"] == ["R1", "R4"] and data["actuated"] == ["D2", "D5"]
    assert data["edits"] == ["the anchors of the leg starting at R7 were dropped with the leg",
                             "D8 is no longer actuated (not in the expression)"]
    assert client.post("/api/scene", json={"robot": edited}).status_code == 200
    # a file opened as it is stays strict: nothing is dropped from it
    import yaml
    opened = client.post("/api/open", json={"text": yaml.safe_dump(edited), "name": "x.yaml"})
    assert opened.status_code == 422 and "D8" in opened.json()["error"]["message"]


def test_errors_name_no_file_keys(client: TestClient) -> None:
    robot = example(client, "planar-3rpr")
    bad = copy.deepcopy(robot)
    bad["branches"]["R7"]["platform"] = {"xyz": [0, 0]}
    err = client.post("/api/model", json={"robot": bad}).json()["error"]
    assert err["message"].startswith("the leg starting at R7: ")
    assert "branches" not in err["message"] and err["key_path"][:2] == ["branches", "R7"]
    grown = copy.deepcopy(robot)
    grown["expression"] = THREE_LEGS.replace(") · L10", " + R11 · D12 · R13) · L10")
    err = client.post("/api/model", json={"robot": grown}).json()["error"]
    assert "R11, D12, R13" in err["message"] and "Bindings" in err["message"]
    assert "modules" not in err["message"] and "add e.g." not in err["message"]


def test_key_words() -> None:
    assert key_words(("attach", "R2")) == "where R2 is attached"
    assert key_words(("actuated", 1)) == "the actuated joints"
    assert key_words(()) == ""


def test_assembly_modes_have_distinct_names(client: TestClient) -> None:
    robot = example(client, "planar-3rpr")
    modes = client.post("/api/scene", json={"robot": robot, "search": True}).json()[
        "assembly"]["modes"]
    names = [m["name"] for m in modes]
    assert len(modes) >= 2 and len(set(names)) == len(names)
    assert all(re.match(r"Mode \d+: ", n) for n in names)
    # the two modes of the 3-RPR share the platform's position: only the yaw tells them
    assert all("yaw" in n and "x " not in n for n in names), names


def test_mobility_line_agrees_with_itself(client: TestClient) -> None:
    m = client.post("/api/model", json={"robot": example(client, "delta-parallelograms")}
                    ).json()["mobility"]
    assert m["mobility"] == 3 and m["grubler"]["mobility"] == 0
    line = m["line"]
    assert line.startswith("Mobility 3 by the rank") and "count gives 0" in line
    assert "dependent" in line
    five = client.post("/api/model", json={"robot": example(client, "five-bar")}).json()
    assert five["mobility"]["line"].startswith(f"Mobility {five['mobility']['mobility']}:")
    assert "agree" in five["mobility"]["line"]


def test_joint_check_claims_only_what_it_checked(client: TestClient) -> None:
    improv = client.post("/api/torque", json={"robot": example(client, "improv-6dof"),
                                              "q": [0.6, 0.7, 0.0, 1.2, 0.0, 0.8]}).json()
    assert improv["checked"] == 0 and len(improv["rated_unknown"]) == 6
    assert "within their rated load" not in improv["verdict"]
    assert improv["verdict"].startswith("no joint has a rated torque")
    assert all(j["peak_check"] in ("within peak", "over peak") for j in improv["joints"])
    arm = client.post("/api/torque", json={"robot": example(client, "arm-6dof")}).json()
    assert arm["checked"] == 6 and arm["rated_unknown"] == []
    assert arm["verdict"] == ("all joints within their rated load" if arm["ok"] else
                              f"over the rated torque: {', '.join(arm['failing'])}")


@pytest.mark.parametrize(("joints", "words"), [
    ([{"name": "R1", "status": "over rated", "torque": 9.0, "rated": 5.0, "peak": 10.0},
      {"name": "R2", "status": "unknown", "torque": 1.0, "rated": None, "peak": 0.5}],
     "over the rated torque: R1; R2 have no rated torque; over the peak torque: R2"),
    ([{"name": "R1", "status": "ok", "torque": 1.0, "rated": 5.0, "peak": 10.0},
      {"name": "R2", "status": "unknown", "torque": 1.0, "rated": None, "peak": None}],
     "the 1 joints with a rated torque are within it; R2 have no rated torque"),
])
def test_torque_verdicts(joints: list[dict[str, Any]], words: str) -> None:
    assert torque_verdict(joints)["verdict"] == words


def test_symbolic_numbers_are_snapped(client: TestClient) -> None:
    data = client.post("/api/symbolic", json={"robot": example(client, "improv-6dof"),
                                              "part": "A"}).json()
    text = " ".join(e["latex"] for e in data["equations"])
    assert not re.search(r"\d{12,}", text)  # was \frac{747999999999997}{10000000000000}
    assert "\\frac{374}{5}" in text  # 74.8 mm, exactly


def test_snap_decimal_keeps_real_precision() -> None:
    import sympy

    assert snap_decimal(sympy.Rational(747999999999997, 10**13)) == sympy.Rational(374, 5)
    third = sympy.Rational(1, 3)
    assert snap_decimal(third) is third  # short denominator: as it is
    fine = sympy.Rational(1234567891, 10**9)  # a real 10-digit value stays
    assert snap_decimal(fine) == fine


def test_no_negative_zero_readings(client: TestClient) -> None:
    r = client.post("/api/fk", json={"robot": example(client, "arm-6dof")})
    assert not re.search(r"-0\.0(?![0-9])", r.text) and "e-1" not in r.text
    tool = next(iter(r.json()["tool"].values()))
    assert all(v == 0.0 or abs(v) > 1e-9 for row in tool["matrix"] for v in row)
    assert np.isfinite(tool["rpy"]).all()
