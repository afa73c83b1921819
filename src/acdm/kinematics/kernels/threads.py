"""Large batches on every core: plain threads, each running a compiled kernel on its
own rows (the kernels release the GIL).

Why not numba's ``parallel=True``: its default OpenMP layer spins while it waits, and
on a machine whose cores are also busy with other work that turned a 1,000-pose batch
from 0.05 ms into 8 ms (measured); the OpenMP layer is also not fork-safe, and
numba's other built-in layer not thread-safe. Threads over GIL-free kernels have none
of these problems and cost ~0.1 ms to start, hence the batch-size thresholds.

The number of threads is the cores this process may use, or ``ACDM_THREADS``.

>>> import numpy as np
>>> seen = []
>>> ok = run_chunks(lambda a, b: seen.append((a, b)) or True, 10, 4, threads=1)
>>> ok, seen
(True, [(0, 4), (4, 8), (8, 10)])
"""

from __future__ import annotations

import os
import threading
from collections.abc import Callable

__all__ = ["available_threads", "run_chunks"]


def available_threads() -> int:
    """Threads for a large batch: ``ACDM_THREADS`` if set (≥ 1), else the usable cores."""
    raw = os.environ.get("ACDM_THREADS", "").strip()
    if raw.isdigit() and int(raw) >= 1:
        return int(raw)
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - not Linux
        return max(1, os.cpu_count() or 1)


def run_chunks(work: Callable[[int, int], bool], n: int, chunk: int,
               threads: int | None = None) -> bool:
    """Call ``work(start, stop)`` on consecutive chunks of ``range(n)``, on ``threads``
    threads taking the next chunk as they finish (uneven chunks balance out); True when
    every call returned True. With one thread (or one chunk) it all runs here.
    """
    count = (n + chunk - 1) // chunk
    workers = min(available_threads() if threads is None else threads, count)
    if workers <= 1:
        return all([work(k * chunk, min(n, (k + 1) * chunk)) for k in range(count)])
    lock = threading.Lock()
    position = [0]
    results: list[bool] = []
    errors: list[BaseException] = []

    def loop() -> None:
        while True:
            with lock:
                k = position[0]
                position[0] += 1
            if k >= count or errors:
                return
            try:
                ok = work(k * chunk, min(n, (k + 1) * chunk))
            except BaseException as exc:  # re-raised in the calling thread
                errors.append(exc)
                return
            results.append(ok)

    pool = [threading.Thread(target=loop, name=f"acdm-{i}", daemon=True)
            for i in range(workers - 1)]
    for t in pool:
        t.start()
    loop()
    for t in pool:
        t.join()
    if errors:
        raise errors[0]
    return all(results)
