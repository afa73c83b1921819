"""A Dask worker lost while the run starts (during the warm-up every worker runs) is no
error: the search goes on, on the workers there are, and finds what a single-process
run finds. (A worker lost mid-run: tests/design/test_runner.py.)"""

from __future__ import annotations

import os
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from acdm.design import cluster as cluster_module
from acdm.design import runner
from acdm.design.runner import run_search
from acdm.design.store import Store
from tests.design.helpers import search_problem, two_worker_cluster

distributed = pytest.importorskip("distributed")


@pytest.fixture(scope="module")
def local_cluster() -> Iterator[Any]:
    yield from two_worker_cluster()


def test_an_error_of_the_warm_up_itself_is_raised(local_cluster: Any) -> None:
    def broken() -> None:
        raise ImportError("no module named acdm")

    with distributed.Client(local_cluster.scheduler_address) as client, \
            pytest.raises(ImportError, match="no module named acdm"):
        cluster_module.prepare(client, broken)


def test_a_worker_lost_during_start_up_is_retried(tmp_path: Path, local_cluster: Any,
                                                   monkeypatch: pytest.MonkeyPatch) -> None:
    marker = str(tmp_path / "died")

    def warm_up_and_die_once() -> None:  # (pickled by value: a local function)
        try:
            os.close(os.open(marker, os.O_CREAT | os.O_EXCL))
        except FileExistsError:
            return
        os._exit(1)  # the first worker to warm up dies, as a worker lost at start-up

    def open_client(scheduler: str | None, workers: int | None) -> tuple[Any, Any, int]:
        return cluster_module.client(scheduler, workers, warm=warm_up_and_die_once)

    monkeypatch.setattr(runner, "open_client", open_client)
    inv, task = search_problem()
    summary = run_search(inv, task, tmp_path / "c.db",
                         scheduler=local_cluster.scheduler_address, batch_seconds=0.3)
    assert os.path.exists(marker), "no worker died"
    assert summary.evaluated == 132
    single = run_search(inv, task, tmp_path / "s.db", single_process=True)
    assert single.evaluated == 132
    with Store(tmp_path / "c.db", readonly=True) as a, Store(tmp_path / "s.db",
                                                             readonly=True) as b:
        got, ref = a.results(), b.results()
    assert len(got) == len(ref) and all(x.identical(y) for x, y in zip(got, ref, strict=True))
