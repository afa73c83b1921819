"""A server that holds under attack: half-open connections (slowloris) are cut after the
header deadline and capped per client, a body that never ends is cut after the body
deadline, and heavy requests in parallel never make a quick one wait (a lane of its own):
the heavy ones past the queue get 503 with ``Retry-After``.

The first test runs against a real ``acdm serve`` process, as a user starts it."""

from __future__ import annotations

import json
import os
import re
import socket
import struct
import subprocess
import sys
import threading
import time
import urllib.error
import urllib.request
from typing import Any

import pytest

from acdm.web.api import Limits
from tests.processes import started, stop
from tests.symbolic.chains import chain_mapping
from tests.web.conftest import PAPER, serving
from tests.web.test_server import post

ENTRY = "from acdm.cli.main import entry; entry()"
#: The attacker's address: another loopback address than the page's (127.0.0.1), as
#: another machine would be (the cap counts the connections of one address).
ATTACKER = "127.0.0.2"
#: A symbolic model of 32 joints (``A_i`` and ``T``): seconds of work per request.
HEAVY = {"robot": chain_mapping("side", 32), "part": "all"}
#: A quick request's answer time while the heavy lane is full. The aim is 1 s (an idle
#: machine answers in milliseconds); the margin is for a loaded 2-core machine.
QUICK = 2.0


def half_open(port: int, n: int, source: str = ATTACKER) -> list[socket.socket]:
    """``n`` connections that send the start of a request and never finish its headers."""
    out = []
    for _ in range(n):
        s = socket.create_connection(("127.0.0.1", port), timeout=10,
                                     source_address=(source, 0))
        s.sendall(b"GET / HTTP/1.1\r\nHost: 127.0.0.1\r\n")
        out.append(s)
    return out


def post_heavy(url: str) -> tuple[int, str | None, dict[str, Any]]:
    """Status, ``Retry-After`` and JSON of a heavy request."""
    request = urllib.request.Request(url + "/api/symbolic", data=json.dumps(HEAVY).encode(),
                                     headers={"content-type": "application/json"})
    try:
        with urllib.request.urlopen(request, timeout=90) as response:
            return response.status, None, json.load(response)
    except urllib.error.HTTPError as error:
        return error.code, error.headers.get("retry-after"), json.load(error)


def answer(s: socket.socket, timeout: float) -> bytes:
    """What the server sends before it closes ``s`` (b'' if it sends nothing in time)."""
    s.settimeout(timeout)
    data = b""
    try:
        while chunk := s.recv(4096):
            data += chunk
    except TimeoutError:
        pass
    return data


def test_serve_holds_against_slowloris_and_heavy_requests() -> None:
    with started([sys.executable, "-c", ENTRY, "serve", str(PAPER), "--port", "0",
                  "--no-warm-up"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                 text=True) as proc:
        assert proc.stdout is not None
        match = re.match(r"acdm serve: http://127\.0\.0\.1:(\d+)/", proc.stdout.readline())
        assert match
        port = int(match.group(1))
        url = f"http://127.0.0.1:{port}"
        cap = Limits().connections_per_client
        sockets = half_open(port, cap + 10)
        try:
            for _ in range(50):  # clients past the cap that leave at once (reset)
                s = socket.create_connection(("127.0.0.1", port), source_address=(ATTACKER, 0))
                s.sendall(b"GET / HTTP/1.1\r\n")
                s.setsockopt(socket.SOL_SOCKET, socket.SO_LINGER, struct.pack("ii", 1, 0))
                s.close()
            refused = [answer(s, 0.5) for s in sockets[cap:]]
            assert all(r.startswith(b"HTTP/1.1 503") and b"retry-after" in r
                       and b"connections open already" in r for r in refused), refused[:1]
            replies: list[tuple[int, str | None, dict[str, Any]]] = []
            heavy = [threading.Thread(target=lambda: replies.append(post_heavy(url)))
                     for _ in range(10)]
            for t in heavy:
                t.start()
            time.sleep(0.5)  # the heavy lane is full
            times = []
            for i in range(10):
                start = time.monotonic()
                status, data = post(url, "/api/parse", {"expression": f"R1 · R{i + 2}"})
                times.append(time.monotonic() - start)
                assert status == 200 and data["dof"] == 2
            for t in heavy:
                t.join(timeout=90)
            assert max(times) < QUICK, f"quick requests took {max(times):.2f} s"
            # 4 heavy workers at most, 4 requests waiting: the rest are 503 at once
            assert len(replies) == 10 and {s for s, _, _ in replies} == {200, 503}
            busy = [(retry, d) for s, retry, d in replies if s == 503]
            assert all(d["error"]["type"] == "Busy" and retry == "5" for retry, d in busy)
            fds = len(os.listdir(f"/proc/{proc.pid}/fd"))
            assert fds < 200, f"the server holds {fds} descriptors"
        finally:
            for s in sockets:
                s.close()
        stop(proc)
        assert proc.stderr is not None
        log = proc.stderr.read()
        assert "Traceback" not in log and "Exception" not in log, log[-2000:]


def test_headers_and_bodies_that_never_finish_are_cut() -> None:
    with serving(PAPER, Limits(header_seconds=1.0, body_seconds=1.0)) as url:
        port = int(url.rsplit(":", 1)[1])
        (slow,) = half_open(port, 1)
        body = socket.create_connection(("127.0.0.1", port), timeout=10)
        body.sendall(b"POST /api/parse HTTP/1.1\r\nHost: 127.0.0.1\r\ncontent-type: "
                     b"application/json\r\ncontent-length: 100\r\n\r\n{\"expr")
        start = time.monotonic()
        cut = answer(slow, 8)
        assert cut.startswith(b"HTTP/1.1 408") and b"within 1 s" in cut
        late = answer(body, 8)
        assert late.startswith(b"HTTP/1.1 408") and b"body did not arrive" in late
        assert time.monotonic() - start < 8
        # a byte now and then does not keep a request's headers waiting for ever
        drip = socket.create_connection(("127.0.0.1", port), timeout=10)
        start = time.monotonic()
        with pytest.raises(OSError):  # the server cut it: a send meets the reset
            for c in b"GET / HTTP/1.1\r\nHost: 127.0.0.1\r\n" * 2:
                drip.sendall(bytes([c]))
                time.sleep(0.2)
        assert time.monotonic() - start < 5
        for s in (slow, body, drip):
            s.close()
