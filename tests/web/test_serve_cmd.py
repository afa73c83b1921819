"""``acdm serve`` as a user starts it: prints its address, binds to 127.0.0.1, serves."""

from __future__ import annotations

import json
import re
import subprocess
import sys
import urllib.request

from tests.cli.conftest import run_cli
from tests.processes import started, stop
from tests.web.conftest import PAPER, paper_mapping

ENTRY = "from acdm.cli.main import entry; entry()"


def test_serve_prints_its_address_and_serves_the_file() -> None:
    with started([sys.executable, "-c", ENTRY, "serve", str(PAPER), "--port", "0",
                  "--no-warm-up"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                 text=True) as proc:
        assert proc.stdout is not None
        line = proc.stdout.readline()  # the first line is the address
        match = re.match(r"acdm serve: http://127\.0\.0\.1:(\d+)/", line)
        assert match, line
        url = f"http://127.0.0.1:{match.group(1)}"
        with urllib.request.urlopen(url + "/api/initial", timeout=10) as response:
            assert json.load(response)["robot"] == paper_mapping()
        with urllib.request.urlopen(url + "/", timeout=10) as response:
            assert b"acdm configurator" in response.read()
        code = stop(proc, grace=60.0)  # Ctrl+C: a clean exit, even on a loaded machine
    assert code == 0


def test_serve_reports_a_bad_file() -> None:
    result = run_cli("serve", "no-such-robot.yaml", "--no-warm-up")
    assert result.code == 2 and "no-such-robot.yaml" in result.err


def test_serve_reports_a_missing_catalog() -> None:
    result = run_cli("serve", "--catalog", "no-such-catalog.yaml", "--no-warm-up")
    assert result.code == 2 and "no-such-catalog.yaml" in result.err


def test_a_bad_port_is_one_line_and_exit_code_2() -> None:
    for port in ("99999", "-1"):
        result = run_cli("serve", "--port", port, "--no-warm-up")
        assert result.code == 2
        assert result.err.count("\n") == 1 and f"--port {port} is not a port" in result.err
        assert "Traceback" not in result.err


def test_an_address_in_use_is_one_line_and_exit_code_2() -> None:
    import socket

    with socket.socket() as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen()
        port = taken.getsockname()[1]
        result = run_cli("serve", "--port", str(port), "--no-warm-up")
    assert result.code == 2 and result.err.count("\n") == 1
    assert f"cannot listen on 127.0.0.1:{port}" in result.err


def test_binding_every_address_warns() -> None:
    with started([sys.executable, "-c", ENTRY, "serve", "--host", "0.0.0.0", "--port", "0",
                  "--no-warm-up"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                 text=True) as proc:
        assert proc.stderr is not None
        warning = proc.stderr.readline()
        assert warning.startswith("acdm serve: warning: listening on 0.0.0.0")
        assert "other machines" in warning and "--allow-host" in warning


def test_without_a_file_the_page_starts_with_the_default_example() -> None:
    import argparse

    from acdm.cli.serve_cmd import web_config
    from acdm.web.examples import DEFAULT_EXAMPLE_Q
    from tests.web.conftest import EXAMPLES

    args = argparse.Namespace(file=None, catalog=[], examples=str(EXAMPLES), host="127.0.0.1",
                              allow_host=["robots.local"])
    cfg = web_config(args)
    assert cfg.initial["name"] == "improv-6dof" and cfg.initial_q == DEFAULT_EXAMPLE_Q
    assert cfg.examples == EXAMPLES.resolve() and "acdm:improv" in \
        cfg.known_catalogs
    assert cfg.hosts == ("localhost", "127.0.0.1", "::1", "127.0.0.1", "robots.local")
    started = web_config(argparse.Namespace(file=str(PAPER), catalog=[], examples=None,
                                            host="0.0.0.0", allow_host=[]))
    assert started.initial == paper_mapping() and started.initial_q is None
    assert started.examples == PAPER.resolve().parent and "0.0.0.0" not in started.hosts


def test_an_example_file_opens_at_its_pose() -> None:
    import argparse

    from acdm.cli.serve_cmd import web_config
    from acdm.web.examples import EXAMPLE_POSES
    from tests.web.conftest import EXAMPLES

    cfg = web_config(argparse.Namespace(file=str(EXAMPLES / "torso-two-arms.yaml"),
                                        catalog=[], examples=None, host="127.0.0.1",
                                        allow_host=[]))
    assert cfg.initial_q == EXAMPLE_POSES["torso-two-arms"]


def test_a_cold_cache_answers_at_once_with_the_numpy_kernels(tmp_path: object) -> None:
    # an empty numba cache, no compile: every answer must come from the numpy kernels
    # (a kernel compiled in the foreground would take far past the limit on this page)
    import os
    import time
    from pathlib import Path

    from tests.web.conftest import EXAMPLES

    cache = Path(str(tmp_path))
    env = {**os.environ, "NUMBA_CACHE_DIR": str(cache / "numba"),
           "XDG_CACHE_HOME": str(cache / "xdg")}
    env.pop("ACDM_KERNELS", None)
    with started([sys.executable, "-c", ENTRY, "serve", "--examples", str(EXAMPLES),
                  "--port", "0", "--no-warm-up"], stdout=subprocess.PIPE,
                 stderr=subprocess.PIPE, text=True, env=env) as proc:
        assert proc.stdout is not None
        match = re.match(r"acdm serve: http://127\.0\.0\.1:(\d+)/", proc.stdout.readline())
        assert match
        url = f"http://127.0.0.1:{match.group(1)}"
        with urllib.request.urlopen(url + "/api/status", timeout=10) as response:
            assert json.load(response)["kernels"]["state"] == "numpy"
        with urllib.request.urlopen(url + "/api/initial", timeout=10) as response:
            initial = json.load(response)
        body = json.dumps({"robot": initial["robot"], "q": initial["q"]}).encode()
        request = urllib.request.Request(url + "/api/scene", data=body,
                                         headers={"content-type": "application/json"})
        t0 = time.monotonic()
        with urllib.request.urlopen(request, timeout=60) as response:
            scene = json.load(response)
        took = time.monotonic() - t0
        assert scene["shapes"] and scene["collisions"]["checked"] is False
        assert took < 20.0, f"the first scene took {took:.1f} s"
        assert stop(proc, grace=60.0) == 0
    assert not list((cache / "numba").rglob("*.nbi"))  # nothing was compiled
