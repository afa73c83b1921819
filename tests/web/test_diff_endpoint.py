"""POST /api/diff: the build plan between two robots sent as robot-file content (the
JSON the web page will show; the page itself is not built yet)."""

from __future__ import annotations

from typing import Any

import yaml
from starlette.testclient import TestClient

import acdm
from tests.web.conftest import EXAMPLES, paper_mapping


def _wrist() -> dict[str, Any]:
    data: dict[str, Any] = yaml.safe_load((EXAMPLES / "spherical-wrist-6dof.yaml").read_text())
    return data


def test_diff_gives_the_plan_of_the_library(client: TestClient) -> None:
    r = client.post("/api/diff", json={"robot": paper_mapping(), "target": _wrist()})
    assert r.status_code == 200, r.text
    data = r.json()
    plan = acdm.reconfiguration(paper_mapping(), _wrist())
    assert data["cost"] == plan.cost == 8.0
    assert data["operations"] == plan.counts()
    assert [s["robot"] for s in data["steps"]] == [str(s.robot.expression) for s in plan.steps]
    assert data["steps"][-1]["robot"] == "R¹₂ · R²₄ · L⁷₂ · R³₄ · (R⁴₂ × R⁵₃ × R⁶)"


def test_diff_takes_costs_and_reports_bad_ones(client: TestClient) -> None:
    body = {"robot": paper_mapping(), "target": _wrist(), "costs": {"turn": 3}}
    data = client.post("/api/diff", json=body).json()
    assert data["costs"]["turn"] == 3 and data["operations"]["turn"] == 0
    bad = client.post("/api/diff", json={**body, "costs": {"glue": 1}})
    assert bad.status_code == 422 and "unknown operation 'glue'" in bad.json()["error"]["message"]
    neg = client.post("/api/diff", json={**body, "costs": {"turn": -1}})
    assert neg.status_code == 422


def test_diff_of_the_same_robot_is_empty(client: TestClient) -> None:
    data = client.post("/api/diff", json={"robot": paper_mapping(),
                                          "target": paper_mapping()}).json()
    assert data["cost"] == 0 and data["steps"] == [] and data["same_mechanism"]
