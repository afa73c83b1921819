"""A real cluster: ``dask scheduler`` and two ``dask worker`` processes on 127.0.0.1
(free ports), a search sent to it with ``acdm design --scheduler``, one worker killed
(``kill -9``) mid-run; the results equal the single-process run's."""

from __future__ import annotations

import os
import signal
import socket
import sqlite3
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path

import pytest

from acdm.design.evaluate import Evaluation
from acdm.design.runner import WORKER_ENV
from acdm.design.store import Store
from tests.design.conftest import README_INVENTORY, README_TASK

pytest.importorskip("distributed")

INVENTORY, TASK = README_INVENTORY, README_TASK


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def _dask(*args: str) -> list[str]:
    script = Path(sys.executable).with_name("dask")
    return [str(script), *args] if script.exists() else [sys.executable, "-m", "dask", *args]


def _count(db: Path) -> int:
    try:
        conn = sqlite3.connect(db, timeout=5)
        try:
            return int(conn.execute("SELECT COUNT(*) FROM results").fetchone()[0])
        finally:
            conn.close()
    except sqlite3.OperationalError:  # not created yet
        return 0


def _wait_port(port: int, deadline: float) -> None:
    while time.monotonic() < deadline:
        with socket.socket() as s:
            if s.connect_ex(("127.0.0.1", port)) == 0:
                return
        time.sleep(0.1)
    raise AssertionError(f"the scheduler did not open port {port}")


@pytest.fixture()
def cluster(tmp_path: Path) -> Iterator[tuple[str, list[subprocess.Popen[bytes]]]]:
    port = _free_port()
    env = {**os.environ, **WORKER_ENV}
    logs = [(tmp_path / f"{name}.log").open("wb")
            for name in ("scheduler", "w1", "w2")]
    procs = [subprocess.Popen(_dask("scheduler", "--host", "127.0.0.1", "--port", str(port),
                                    "--no-dashboard"), stdout=logs[0], stderr=logs[0],
                              env=env, start_new_session=True)]
    address = f"tcp://127.0.0.1:{port}"
    try:
        _wait_port(port, time.monotonic() + 60)
        for k in (1, 2):
            procs.append(subprocess.Popen(
                _dask("worker", address, "--nthreads", "1", "--no-nanny", "--host",
                      "127.0.0.1", "--no-dashboard", "--name", f"w{k}"),
                stdout=logs[k], stderr=logs[k], env=env, start_new_session=True))
        import distributed

        with distributed.Client(address, timeout="30s") as client:
            client.wait_for_workers(2, timeout=60)
        yield address, procs
    finally:
        for p in procs:
            if p.poll() is None:
                os.killpg(p.pid, signal.SIGKILL)
                p.wait(30)
        for f in logs:
            f.close()


def test_search_on_a_real_cluster_survives_a_killed_worker(
        tmp_path: Path, exhaustive: list[Evaluation],
        cluster: tuple[str, list[subprocess.Popen[bytes]]]) -> None:
    address, procs = cluster
    ref = exhaustive  # the single-process run of the same search (tests/design/conftest.py)
    db = tmp_path / "cluster.db"
    code = "import sys; from acdm.cli.main import main; sys.exit(main())"
    search = subprocess.Popen(
        [sys.executable, "-c", code, "design", str(INVENTORY), str(TASK), "-o", str(db),
         "--scheduler", address, "--batch-seconds", "0.1", "--no-progress"],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    deadline = time.monotonic() + 300
    while _count(db) < 200 and search.poll() is None and time.monotonic() < deadline:
        time.sleep(0.02)
    at_kill = _count(db)
    os.killpg(procs[1].pid, signal.SIGKILL)  # one worker, mid-run
    out, err = search.communicate(timeout=300)
    assert search.returncode == 0, err.decode()
    assert 200 <= at_kill < len(ref), "the worker was not killed mid-run"
    assert procs[1].wait(10) == -signal.SIGKILL
    with Store(db, readonly=True) as s:
        got = s.results()
    assert len(got) == len(ref) and all(
        {**a.__dict__, "seconds": 0} == {**b.__dict__, "seconds": 0}
        for a, b in zip(got, ref, strict=True))
    assert b"workers: 2" in err and b"rank" in out
