"""Fuzzing the web configurator's JSON API: damaged request bodies get a 4xx answer
with an error object (never a 500, never a hang)."""

from __future__ import annotations

import json
from collections.abc import Iterator
from typing import Any

import pytest
from hypothesis import given
from hypothesis import strategies as st

from tests.fuzzing import HOSTILE_VALUES, fuzz, time_limit

from .mutations import damaged_data, edited_text

pytest.importorskip("fastapi", reason="the web extra (fastapi, uvicorn) is not installed")

from starlette.testclient import TestClient

from acdm.web.api import Limits, WebConfig, warm_up
from acdm.web.server import create_app
from tests.web.conftest import paper_mapping

ENDPOINTS = ["/api/parse", "/api/model", "/api/fk", "/api/scene", "/api/torque", "/api/ik",
             "/api/export/urdf"]
BODY = {"robot": paper_mapping(), "q": [0.1, 0.2, 0.3, 0, 0, 0], "expression": "R1 · R2",
        "target": {"xyz": [300, 0, 900], "rpy": [0, 0, 0]}, "payload_kg": 1.0}


@pytest.fixture(scope="module")
def web() -> Iterator[TestClient]:
    """The app in-process, started with the paper's robot."""
    warm_up()
    app = create_app(WebConfig(initial=paper_mapping(), limits=Limits(seconds=60.0)))
    with TestClient(app) as client:
        yield client


def body_for(endpoint: str, data: dict[str, Any]) -> dict[str, Any]:
    """The keys ``endpoint`` takes, from ``data`` (the damaged full body)."""
    if endpoint == "/api/parse":
        return {"expression": data.get("expression")}
    keep = {"/api/fk": ("robot", "q"), "/api/scene": ("robot", "q"),
            "/api/torque": ("robot", "q", "payload_kg"), "/api/ik": ("robot", "target"),
            "/api/model": ("robot",), "/api/export/urdf": ("robot",)}[endpoint]
    return {k: data[k] for k in keep if k in data}


def answered(web: TestClient, endpoint: str, content: str) -> None:
    with time_limit():
        response = web.post(endpoint, content=content,
                               headers={"content-type": "application/json"})
    assert response.status_code != 500, response.text[:500]
    assert response.status_code in (200, 400, 413, 422, 503), response.status_code
    if response.status_code != 200:
        assert "error" in response.json()


@fuzz(60)
@given(st.sampled_from(ENDPOINTS), damaged_data(BODY))
def test_damaged_bodies(web: TestClient, endpoint: str, data: dict[str, Any]) -> None:
    answered(web, endpoint, json.dumps(body_for(endpoint, data)))


@fuzz(40)
@given(st.sampled_from(ENDPOINTS), edited_text(json.dumps(BODY)))
def test_edited_json(web: TestClient, endpoint: str, text: str) -> None:
    answered(web, endpoint, text)


@fuzz(30)
@given(st.sampled_from(HOSTILE_VALUES))
def test_hostile_expressions(web: TestClient, value: Any) -> None:
    answered(web, "/api/parse", json.dumps({"expression": value}))
