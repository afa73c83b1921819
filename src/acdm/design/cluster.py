"""Where a search's batches run: in this process, or on a Dask cluster.

:class:`Pool` runs a batch function over a stream of batches (a few in flight per
worker), :class:`Sizer` sizes the batches to take about a given time, :func:`client`
connects to a scheduler or starts an embedded cluster. Used by the exhaustive search
(:mod:`acdm.design.runner`) and the evolutionary one (:mod:`acdm.design.evolve`).
"""

from __future__ import annotations

import importlib
import logging
import math
import os
from collections.abc import Callable, Iterator, Sequence
from typing import Any

from acdm.design.evaluate import Problem
from acdm.design.space import AnyCandidate
from acdm.design.store import Store

__all__ = ["WORKER_ENV", "Pool", "Sizer", "batches", "client", "close_all", "distributed",
           "prepare", "warm_up"]


#: Environment of the embedded cluster's workers: one thread each, no nested pools.
WORKER_ENV = {"OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1",
              "NUMBA_NUM_THREADS": "1"}


class Sizer:
    """Batch sizes that make a batch take about ``target`` seconds."""

    def __init__(self, target: float, workers: int, first: int = 4) -> None:
        self.target, self.workers, self.first = target, workers, first
        self.per_item: float | None = None

    def update(self, count: int, seconds: float) -> None:
        if count <= 0:
            return
        x = max(seconds / count, 1e-6)
        if self.per_item is None or x < 0.25 * self.per_item:
            self.per_item = x  # the first batches paid once-only costs (imports)
        else:
            self.per_item = 0.7 * self.per_item + 0.3 * x

    def size(self, remaining: int) -> int:
        if self.per_item is None:
            return self.first
        n = int(self.target / self.per_item)
        n = min(n, math.ceil(remaining / (2 * self.workers)))  # even out the tail
        return max(1, min(n, 50_000))


def batches(items: Iterator[AnyCandidate], sizer: Sizer, total: int
             ) -> Iterator[list[AnyCandidate]]:
    sent = 0
    while True:
        batch = []
        for c in items:
            batch.append(c)
            if len(batch) >= sizer.size(total - sent):
                break
        if not batch:
            return
        sent += len(batch)
        yield batch


class Pool:
    """Runs batch functions in this process, or on a Dask client."""

    def __init__(self, client: Any | None, workers: int) -> None:
        self.client, self.workers = client, workers

    def run(self, fn: Callable[[Problem, Sequence[AnyCandidate]], tuple[list[Any], float]],
            problem: Problem, batches: Iterator[list[AnyCandidate]],
            on_result: Callable[[list[Any], float], None]) -> None:
        if self.client is None:
            for batch in batches:
                on_result(*fn(problem, batch))
            return
        client = self.client
        as_completed = distributed().as_completed

        def submit(batch: list[AnyCandidate]) -> Any:
            return client.submit(fn, problem, batch, pure=False, retries=3)

        first = [submit(b) for _, b in zip(range(3 * self.workers), batches, strict=False)]
        queue = as_completed(first)
        for future in queue:
            result, seconds = future.result()
            future.release()
            on_result(result, seconds)
            nxt = next(batches, None)
            if nxt is not None:
                queue.add(submit(nxt))


def close_all(store: Store, client: Any | None, cluster: Any | None) -> None:
    """Close the results file, then the Dask client and the embedded cluster, if any."""
    store.close()
    if client is not None:
        client.close()
    if cluster is not None:
        cluster.close()


def distributed() -> Any:
    """The ``distributed`` package (imported only when a cluster is used)."""
    return importlib.import_module("distributed")


def warm_up() -> None:
    """Import what the batch functions import lazily (and the compiled kernels they load),
    so that the first batches' times measure the work."""
    importlib.import_module("acdm.design.fast")
    importlib.import_module("acdm.design.checks")
    importlib.import_module("acdm.design.signature")


def prepare(client: Any, fn: Callable[[], None] = warm_up) -> None:
    """Run ``fn`` (:func:`warm_up`) on every worker of ``client``.

    A worker lost meanwhile (Dask answers for it with ``CommClosedError``: "Stream is
    closed", an ``OSError``) is skipped: the warm-up only saves time, its nanny starts
    another worker, and a batch on a lost worker is retried on another (``retries``).
    An error of ``fn`` itself (a worker without acdm installed) is raised."""
    answers = client.run(fn, on_error="return")
    for answer in answers.values():
        if isinstance(answer, BaseException) and not isinstance(answer, OSError):
            raise answer


def client(scheduler: str | None, workers: int | None,
           warm: Callable[[], None] = warm_up) -> tuple[Any, Any, int]:
    """A Dask client on ``scheduler``, or on an embedded cluster of ``workers`` processes
    (default: one a core): ``(client, cluster or None, workers)``. Every worker loads what
    the batches use at once (``warm``, :func:`prepare`: a worker lost then is no
    error)."""
    dd = distributed()
    if scheduler:
        remote = dd.Client(scheduler, timeout="30s")
        prepare(remote, warm)
        return remote, None, max(1, sum(remote.nthreads().values()))
    n = workers or os.cpu_count() or 1
    # CRITICAL: the embedded cluster's own comm errors (a worker's heartbeat that meets a
    # closed stream on a loaded machine, logged by distributed.worker at ERROR with a
    # traceback) are Dask's to recover from, and were printed in the middle of acdm's
    # output; a run that really fails raises in the client, and acdm reports it.
    cluster = dd.LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                              host="127.0.0.1", dashboard_address=None,
                              silence_logs=logging.CRITICAL, env=WORKER_ENV)
    local = dd.Client(cluster)
    prepare(local, warm)
    return local, cluster, n
