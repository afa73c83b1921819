"""The server's own guarantees: a computation past its time limit is stopped (its worker
process killed) and never stalls cheap requests; a client that goes away stops its
computation; only requests naming this machine are answered; bad numbers are 4xx."""

from __future__ import annotations

import json
import os
import socket
import threading
import time
import urllib.error
import urllib.request
from typing import Any

import pytest
from starlette.testclient import TestClient

from acdm.web.api import Limits, WebConfig
from acdm.web.server import create_app
from tests.symbolic.chains import chain_mapping
from tests.web.conftest import PAPER, local_client, paper_mapping, serving

#: ``A_i`` and ``T`` of 64 side-face joints: 2.6 s of work on an idle machine (more under
#: load), past the limit; the limit leaves a cheap request room on a loaded machine.
SLOW = {"robot": chain_mapping("side", 64), "part": "all"}
LIMIT = 1.0
#: The server's caps, raised for SLOW (modules, joints and symbolic models).
BIG = {"modules": 64, "dof": 64, "symbolic_dof": 64}
#: How long a cheap request may take while heavy ones run: generous, so that the test
#: holds at load 10 on 2 cores; an idle machine answers in tens of milliseconds.
CHEAP = 5.0


def post(url: str, path: str, body: Any, timeout: float = 30) -> tuple[int, dict[str, Any]]:
    request = urllib.request.Request(url + path, data=json.dumps(body).encode(),
                                     headers={"content-type": "application/json"})
    try:
        with urllib.request.urlopen(request, timeout=timeout) as response:
            return response.status, json.load(response)
    except urllib.error.HTTPError as error:
        return error.code, json.load(error)


def get(url: str, path: str) -> dict[str, Any]:
    with urllib.request.urlopen(url + path, timeout=10) as response:
        data: dict[str, Any] = json.load(response)
        return data


def alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    return True


def test_slow_requests_are_stopped_and_cheap_ones_answered(warmed: None) -> None:
    with serving(PAPER, Limits(seconds=LIMIT, **BIG)) as url:
        before = get(url, "/api/status")
        answers: list[tuple[int, dict[str, Any]]] = []
        slow = [threading.Thread(target=lambda: answers.append(post(url, "/api/symbolic", SLOW)))
                for _ in range(2)]
        for t in slow:
            t.start()
        deadline = time.monotonic() + 10  # until both are computing
        while (busy := get(url, "/api/status"))["busy"] < 2:
            assert time.monotonic() < deadline, f"the slow requests did not start: {busy}"
            time.sleep(0.02)
        assert busy["busy"] == 2
        start = time.monotonic()  # a cheap request meanwhile gets a worker of its own
        status, _ = post(url, "/api/fk", {"robot": paper_mapping(), "q": [0.1] * 6})
        assert status == 200 and time.monotonic() - start < CHEAP
        for t in slow:
            t.join(timeout=20)
        limit_passed = time.monotonic()
        status, data = post(url, "/api/parse", {"expression": "R1 · R2"})
        cheap = time.monotonic() - limit_passed
        assert status == 200 and data["dof"] == 2
        assert cheap < CHEAP, f"the cheap request took {cheap:.2f} s after the limit"
        assert [s for s, _ in answers] == [503, 503]
        assert all(f"longer than {LIMIT:g} s" in a["error"]["message"] for _, a in answers)
        after = get(url, "/api/status")
        assert after["killed"] - before["killed"] == 2
        gone = set(busy["pids"]) - set(after["pids"])
        assert len(gone) == 2 and not any(alive(pid) for pid in gone)


def test_a_client_that_leaves_stops_its_computation(warmed: None) -> None:
    with serving(PAPER, Limits(seconds=30.0, **BIG)) as url:
        host, port = url.removeprefix("http://").split(":")
        body = json.dumps(SLOW).encode()
        before = get(url, "/api/status")
        with socket.create_connection((host, int(port))) as sock:
            sock.sendall(b"POST /api/symbolic HTTP/1.1\r\nHost: 127.0.0.1\r\n"
                         b"content-type: application/json\r\ncontent-length: "
                         + str(len(body)).encode() + b"\r\n\r\n" + body)
            time.sleep(0.3)
        deadline = time.monotonic() + 5
        while get(url, "/api/status")["killed"] == before["killed"]:
            assert time.monotonic() < deadline, "the computation went on after the client left"
            time.sleep(0.1)


@pytest.fixture(scope="module")
def app() -> Any:
    return create_app(WebConfig(initial=paper_mapping(), limits=Limits(seconds=60.0)))


@pytest.mark.parametrize("host", ["localhost:8765", "127.0.0.1", "[::1]:9000"])
def test_local_host_names_are_answered(app: Any, host: str) -> None:
    with TestClient(app, base_url=f"http://{host}") as c:
        assert c.get("/api/initial").status_code == 200


@pytest.mark.parametrize("host", ["example.com", "localhost.example.com", "127.0.0.1.nip.io"])
def test_other_host_names_are_refused(app: Any, host: str) -> None:
    with TestClient(app, base_url=f"http://{host}") as c:
        for response in (c.get("/api/initial"), c.get("/"),
                         c.post("/api/parse", json={"expression": "R1"})):
            assert response.status_code == 400
            assert "answers requests to" in response.json()["error"]["message"]


def test_the_bound_address_is_answered() -> None:
    app = create_app(WebConfig(hosts=("localhost", "192.0.2.7")))
    with TestClient(app, base_url="http://192.0.2.7:8765") as c:
        assert c.get("/api/initial").status_code == 200


HUGE = {"name": "huge", "units": {"length": "mm"}, "expression": "R1 · R2",
        "modules": {"R1": {"dh": {"a": 1e308, "d": 1e308}},
                    "R2": {"dh": {"a": 1e308, "d": 1e308}}}}


@pytest.mark.parametrize(("path", "extra"), [
    ("/api/model", {}), ("/api/scene", {"q": [0.1, 0.2]}), ("/api/fk", {}),
    ("/api/ik", {"target": {"xyz": [1, 2, 3]}}), ("/api/torque", {}),
    ("/api/symbolic", {}), ("/api/export/report", {}), ("/api/export/mjcf", {}),
    ("/api/export/urdf", {}), ("/api/meshes", {})])
def test_huge_values_are_never_a_server_error(app: Any, path: str, extra: dict[str, Any]
                                              ) -> None:
    with local_client(app) as c:
        response = c.post(path, json={"robot": HUGE, **extra})
    assert response.status_code < 500, response.text[:300]
    if response.status_code != 200:
        assert response.json()["error"]["message"]
    elif response.headers["content-type"].startswith("application/json"):
        json.loads(response.text, parse_constant=lambda c: pytest.fail(f"{c} sent"))


@pytest.mark.parametrize("value", [b"NaN", b"Infinity", b"-Infinity", b"1e999"])
def test_non_finite_values_are_400(app: Any, value: bytes) -> None:
    with local_client(app) as c:
        response = c.post("/api/fk", content=b'{"robot": {}, "q": [' + value + b"]}",
                          headers={"content-type": "application/json"})
    assert response.status_code == 400 and response.json()["error"]["message"]


@pytest.mark.skipif(not os.path.isdir("/proc/self/fd"), reason="needs Linux's /proc")
def test_forked_workers_hold_no_socket_of_the_server() -> None:
    """A worker forked while the server has a listening socket and a client connection
    holds neither (else a connection the server closes would stay open for its client)."""
    from acdm.web.workers import WorkerPool

    def sockets(pid: int | str) -> set[str]:
        out = set()
        for fd in os.listdir(f"/proc/{pid}/fd"):
            try:
                link = os.readlink(f"/proc/{pid}/fd/{fd}")
            except FileNotFoundError:  # the listing's own descriptor
                continue
            if link.startswith("socket:"):
                out.add(link)
        return out

    listener = socket.create_server(("127.0.0.1", 0))
    client = socket.create_connection(listener.getsockname())
    accepted, _ = listener.accept()
    pool = WorkerPool(None, size=1, max_size=1)
    try:
        pool.start()
        server_side = {f"socket:[{os.fstat(s.fileno()).st_ino}]"
                       for s in (listener, accepted)}
        assert server_side <= sockets("self")
        (pid,) = pool.stats()["pids"]
        deadline = time.monotonic() + 10  # (the worker lets go of them as it starts)
        while sockets(pid) & server_side and time.monotonic() < deadline:
            time.sleep(0.05)
        held = sockets(pid)
        assert held and not held & server_side  # its own pipe only
    finally:
        pool.close()
        for s in (client, accepted, listener):
            s.close()


def _timing(header: str) -> dict[str, str]:
    """``Server-Timing`` as name → its ``dur`` (or its ``desc``)."""
    out = {}
    for entry in header.split(","):
        name, _, params = entry.strip().partition(";")
        key, _, value = params.partition("=")
        out[name] = value
        assert key in ("dur", "desc"), entry
    return out


def test_pose_updates_have_a_lane_of_their_own_and_say_where_their_time_went(
        warmed: None) -> None:
    """A pose update (a scene with ``poses_only``) is answered by the pose lane, whose
    worker is not niced (the heavy lane's are), and every worker's answer carries its
    ``Server-Timing``: read, wait, job and hop, in ms, and the lane."""
    app = create_app(WebConfig(initial=paper_mapping(), limits=Limits(seconds=60.0)))
    robot = paper_mapping()
    with local_client(app) as c:
        scene = c.post("/api/scene", json={"robot": robot, "q": [0.1] * 6,
                                           "poses_only": True})
        full = c.post("/api/scene", json={"robot": robot, "q": [0.1] * 6})
        parsed = c.post("/api/parse", json={"expression": "R1 · R2"})
        lanes = c.get("/api/status").json()["lanes"]
        (pose_pid,) = lanes["poses"]["pids"]
        mine = os.getpriority(os.PRIO_PROCESS, 0)
        assert os.getpriority(os.PRIO_PROCESS, pose_pid) == mine
        assert lanes["heavy"]["pids"]
        assert all(os.getpriority(os.PRIO_PROCESS, p) > mine for p in lanes["heavy"]["pids"])
    assert scene.status_code == full.status_code == parsed.status_code == 200
    timings = [_timing(r.headers["server-timing"]) for r in (scene, full, parsed)]
    assert [t["lane"] for t in timings] == ["poses", "heavy", "quick"]
    for t in timings:
        durations = [float(t[k]) for k in ("read", "wait", "job", "hop")]
        assert all(d >= 0 for d in durations) and float(t["job"]) > 0
        assert sum(durations) < 60_000
    assert "shape_poses" in scene.json() and "shapes" in full.json()
