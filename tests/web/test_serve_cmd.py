"""``acdm serve`` as a user starts it: prints its address, binds to 127.0.0.1, serves."""

from __future__ import annotations

import json
import re
import signal
import subprocess
import sys
import time
import urllib.request

from tests.cli.conftest import run_cli
from tests.web.conftest import PAPER, paper_mapping

ENTRY = "from acdm.cli.main import entry; entry()"


def test_serve_prints_its_address_and_serves_the_file() -> None:
    proc = subprocess.Popen([sys.executable, "-c", ENTRY, "serve", str(PAPER), "--port", "0",
                             "--no-warm-up"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True)
    try:
        assert proc.stdout is not None
        line = proc.stdout.readline()  # the first line is the address
        match = re.match(r"acdm serve: http://127\.0\.0\.1:(\d+)/", line)
        assert match, line
        url = f"http://127.0.0.1:{match.group(1)}"
        with urllib.request.urlopen(url + "/api/initial", timeout=10) as response:
            assert json.load(response)["robot"] == paper_mapping()
        with urllib.request.urlopen(url + "/", timeout=10) as response:
            assert b"acdm configurator" in response.read()
    finally:
        proc.send_signal(signal.SIGINT)
        deadline = time.monotonic() + 15
        while proc.poll() is None and time.monotonic() < deadline:
            time.sleep(0.1)
        if proc.poll() is None:
            proc.kill()
        proc.wait(timeout=10)
    assert proc.returncode == 0


def test_serve_reports_a_bad_file() -> None:
    result = run_cli("serve", "no-such-robot.yaml", "--no-warm-up")
    assert result.code == 2 and "no-such-robot.yaml" in result.err


def test_serve_reports_a_missing_catalog() -> None:
    result = run_cli("serve", "--catalog", "no-such-catalog.yaml", "--no-warm-up")
    assert result.code == 2 and "no-such-catalog.yaml" in result.err
