"""What the server refuses at its edge, before a worker sees it: bodies nested too deeply,
with too many keys or a key twice; ``Host`` headers that are not ``host[:port]``; and the
example scan, which skips special files."""

from __future__ import annotations

import json
import os
import threading
import time
from pathlib import Path
from typing import Any

import pytest
from starlette.testclient import TestClient

from acdm.web.api import Limits, WebConfig
from acdm.web.bodies import BadBody, check_body
from acdm.web.examples import list_examples
from acdm.web.hosts import host_of
from acdm.web.server import create_app
from tests.web.conftest import EXAMPLES, local_client, paper_mapping

HEAVY = ("/api/model", "/api/fk", "/api/symbolic", "/api/scene")


@pytest.fixture(scope="module")
def app() -> Any:
    return create_app(WebConfig(initial=paper_mapping(), limits=Limits(seconds=60.0)))


def post(c: TestClient, path: str, text: str) -> Any:
    return c.post(path, content=text.encode(), headers={"content-type": "application/json"})


@pytest.mark.parametrize("path", HEAVY)
def test_a_deeply_nested_robot_is_400_and_no_worker_dies(app: Any, path: str) -> None:
    with local_client(app) as c:
        before = c.get("/api/status").json()
        for levels in (495, 5000):
            body = '{"robot": {"name": ' + "[" * levels + "]" * levels + "}}"
            response = post(c, path, body)
            assert response.status_code == 400, response.text[:200]
            message = response.json()["error"]["message"]
            assert "nested" in message and "65 levels" in message
        after = c.get("/api/status").json()
    assert after["killed"] == before["killed"] and after["pids"] == before["pids"]


def test_nesting_within_the_limit_reaches_the_robot_check(app: Any) -> None:
    with local_client(app) as c:
        body = '{"robot": {"name": ' + "[" * 60 + "]" * 60 + "}}"
        response = post(c, "/api/model", body)
    assert response.status_code == 422  # the robot's own check: a name is text


def test_a_duplicate_key_is_400_with_its_path(app: Any) -> None:
    robot = json.dumps(paper_mapping())
    modules = robot.index('"modules": {') + len('"modules": {')
    twice = robot[:modules] + '"R1": {"type": "Type1"}, ' + robot[modules:]
    with local_client(app) as c:
        response = post(c, "/api/model", '{"robot": ' + twice + "}")
        top = post(c, "/api/parse", '{"expression": "R1", "expression": "R2"}')
    assert response.status_code == 400
    assert response.json()["error"]["message"] == "robot.modules: the key 'R1' is given twice"
    assert top.status_code == 400 and "'expression' is given twice" in top.text


def test_too_many_keys_are_refused_while_few_pass() -> None:
    many = json.dumps({f"k{i}": i for i in range(10_001)}).encode()
    with pytest.raises(BadBody, match="more than 10000 keys"):
        check_body(many, 65, 10_000)
    assert check_body(b'{"a": [1, {"b": 2}]}', 65, 10_000) == {"a": [1, {"b": 2}]}
    with pytest.raises(BadBody, match=r"^a\.0\.0: the JSON is nested deeper than 2"):
        check_body(b'{"a": [[[1]]]}', 2, 10)


@pytest.mark.parametrize("header", ["localhost:1@evil.com", "[::1]evil.com", "localhost:abc",
                                    "localhost:99999", "evil.com#localhost", "[::1",
                                    "localhost:80:80", "local host", ""])
def test_a_host_header_that_is_not_host_port_is_refused(app: Any, header: str) -> None:
    assert host_of(header) is None
    with TestClient(app, base_url="http://127.0.0.1") as c:
        response = c.get("/api/initial", headers={"host": header})
    assert response.status_code == 400 and "answers requests to" in response.text


@pytest.mark.parametrize(("header", "host"), [("LOCALHOST:8765", "localhost"),
                                              ("[0:0::1]:80", "::1"), ("127.0.0.1", "127.0.0.1")])
def test_host_port_is_read(header: str, host: str) -> None:
    assert host_of(header) == host


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="needs FIFOs")
def test_the_example_scan_skips_a_fifo(tmp_path: Path) -> None:
    (tmp_path / "arm.yaml").write_text((EXAMPLES / "paper-6dof.yaml").read_text("utf-8"))
    os.mkfifo(tmp_path / "trap.yaml")
    (tmp_path / "dir.yaml").mkdir()
    found: list[list[dict[str, Any]]] = []
    scan = threading.Thread(target=lambda: found.append(list_examples(tmp_path)), daemon=True)
    start = time.process_time()
    scan.start()
    scan.join(timeout=30)
    if scan.is_alive():  # it waits for a writer: give it one, so the thread ends
        with open(tmp_path / "trap.yaml", "w") as writer:
            writer.write("x: 1\n")
        pytest.fail("the example scan opened the FIFO")
    assert [e["name"] for e in found[0]] == ["arm"]
    assert time.process_time() - start < 5
