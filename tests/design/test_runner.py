"""Searches on a real ``distributed.LocalCluster`` on loopback: end to end, identical to a
single-process run, a worker killed mid-run, and a search killed (``kill -9``) and
resumed from the command line."""

from __future__ import annotations

import os
import signal
import sqlite3
import subprocess
import sys
import threading
import time
from collections.abc import Callable, Iterator
from pathlib import Path

import pytest
import yaml

from acdm.design.evaluate import Evaluation
from acdm.design.runner import run_search
from acdm.design.store import Store
from acdm.errors import FileError
from tests.design.helpers import SEARCH_INVENTORY, SEARCH_TASK, search_problem, two_worker_cluster

distributed = pytest.importorskip("distributed")


def _results(db: Path) -> list[Evaluation]:
    with Store(db, readonly=True) as s:
        return s.results()


def _same(a: list[Evaluation], b: list[Evaluation]) -> bool:
    return len(a) == len(b) and all(x.identical(y) for x, y in zip(a, b, strict=True))


def _count(db: Path, table: str) -> int:
    try:
        conn = sqlite3.connect(db, timeout=5)
        try:
            return int(conn.execute(f"SELECT COUNT(*) FROM {table}").fetchone()[0])
        finally:
            conn.close()
    except sqlite3.OperationalError:  # not created yet
        return 0


@pytest.fixture(scope="module")
def reference(tmp_path_factory: pytest.TempPathFactory) -> list[Evaluation]:
    db = tmp_path_factory.mktemp("ref") / "single.db"
    inv, task = search_problem()
    summary = run_search(inv, task, db, single_process=True)
    assert summary.space.raw == 351 and summary.space.enumerated == 144
    assert summary.space.distinct == summary.stored == 132
    return _results(db)


@pytest.fixture(scope="module")
def cluster() -> Iterator[object]:
    yield from two_worker_cluster()


def test_reference_has_feasible_and_rejected(reference: list[Evaluation]) -> None:
    stages = {e.stage for e in reference}
    assert "ok" in stages and len(stages) >= 2
    assert all(e.reason for e in reference if not e.feasible)


def test_search_on_cluster_is_the_single_process_search(
        tmp_path: Path, cluster: distributed.LocalCluster,
        reference: list[Evaluation]) -> None:
    inv, task = search_problem()
    lines: list[str] = []
    summary = run_search(inv, task, tmp_path / "c.db", scheduler=cluster.scheduler_address,
                         batch_seconds=0.3, report=lines.append)
    assert summary.workers == 2 and summary.evaluated == 132
    assert lines[0].startswith("design space: 351 assemblies, 144 after merging")
    assert "distinct mechanisms: 132" in lines[1]
    assert summary.phases["evaluate"].batches > 2
    assert _same(_results(tmp_path / "c.db"), reference)


def test_lost_worker_changes_nothing(tmp_path: Path, cluster: distributed.LocalCluster,
                                     reference: list[Evaluation]) -> None:
    db = tmp_path / "w.db"
    inv, task = search_problem()
    client = distributed.Client(cluster.scheduler_address)
    pids = set(client.run(os.getpid).values())
    errors: list[BaseException] = []

    def search() -> None:
        try:
            run_search(inv, task, db, scheduler=cluster.scheduler_address, batch_seconds=0.2)
        except BaseException as exc:  # reported below
            errors.append(exc)

    thread = threading.Thread(target=search)
    thread.start()
    deadline = time.monotonic() + 600
    while _count(db, "results") < 10 and time.monotonic() < deadline and thread.is_alive():
        time.sleep(0.02)
    at_kill = _count(db, "results")
    victim = sorted(pids)[0]
    os.kill(victim, signal.SIGKILL)
    thread.join(300)
    assert not thread.is_alive() and not errors, errors
    assert 10 <= at_kill < 132, "the worker was not killed mid-run"
    client.wait_for_workers(2, timeout=60)
    assert set(client.run(os.getpid).values()) != pids  # the nanny started a new worker
    client.close()
    assert _same(_results(db), reference)


def _cli(*args: str) -> subprocess.Popen[bytes]:
    code = "import sys; from acdm.cli.main import main; sys.exit(main())"
    return subprocess.Popen([sys.executable, "-c", code, "design", *args],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            start_new_session=True)


def _kill_when(proc: subprocess.Popen[bytes], ready: Callable[[], bool], what: str) -> None:
    deadline = time.monotonic() + 600
    while not ready() and proc.poll() is None and time.monotonic() < deadline:
        time.sleep(0.02)
    assert proc.poll() is None, f"the search ended before it could be killed {what}"
    assert ready(), f"the search made no progress {what} in 600 s"
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait(30)


def test_kill_9_and_resume(tmp_path: Path, reference: list[Evaluation]) -> None:
    inv_file, task_file, db = tmp_path / "inv.yaml", tmp_path / "task.yaml", tmp_path / "r.db"
    inv_file.write_text(yaml.safe_dump(SEARCH_INVENTORY, sort_keys=False))
    task_file.write_text(yaml.safe_dump(SEARCH_TASK, sort_keys=False))
    common = [str(inv_file), str(task_file), "-o", str(db), "--workers", "2",
              "--batch-seconds", "0.2", "--no-progress"]
    # killed during the census ...
    proc = _cli(*common)
    _kill_when(proc, lambda: _count(db, "census") > 0, "in the census")
    assert 0 < _count(db, "census") < 144 and _count(db, "results") == 0
    # ... refused without --resume, killed again during the evaluation ...
    refused = _cli(*common)
    _, err = refused.communicate(timeout=120)
    assert refused.returncode == 2 and b"--resume" in err
    proc = _cli(*common, "--resume")
    _kill_when(proc, lambda: _count(db, "results") >= 10, "in the evaluation")
    stored = {e.key: e.seconds for e in _results(db)}
    assert 10 <= len(stored) < 132
    # ... and resumed to the end: nothing stored is evaluated again, nothing is lost
    proc = _cli(*common, "--resume")
    out, err = proc.communicate(timeout=300)
    assert proc.returncode == 0, err.decode()
    assert f"already evaluated: {len(stored)}".encode() in err
    final = _results(db)
    assert {e.key: e.seconds for e in final if e.key in stored} == stored
    assert _same(final, reference)
    assert b"rank" in out


def test_a_file_belongs_to_one_search(tmp_path: Path) -> None:
    inv, task = search_problem()
    db = tmp_path / "x.db"
    with Store(db) as s:
        s.set_meta(problem="something else", inventory="other", task="other")
    with pytest.raises(FileError, match="another inventory or task"):
        run_search(inv, task, db, single_process=True, resume=True)
    with pytest.raises(FileError, match="pass --resume"):
        run_search(inv, task, db, single_process=True)
