"""Run a design search: enumerate, deduplicate, evaluate, store, on a Dask cluster.

Two phases, both sent to the workers in batches:

1. *Census*: every enumerated candidate is built and its kinematic signature computed
   (:func:`acdm.design.signature.mechanism_signature`); the store keeps one row per
   candidate. When it is complete, the size of the space (all assemblies, enumerated,
   distinct mechanisms) is known and reported.
2. *Evaluation*: the representative of each mechanism (its lowest-index candidate) is
   evaluated (:func:`acdm.design.evaluate.evaluate`) and stored as its batch arrives.

By default an embedded :class:`distributed.LocalCluster` on 127.0.0.1 runs one
single-threaded worker process per core; ``scheduler="tcp://HOST:PORT"`` uses an
existing cluster instead (its workers need ``acdm`` installed); ``single_process=True``
runs everything in this process (the reference for tests). Batches are sized from the
measured time per candidate to take about ``batch_seconds`` each, so that scheduling
overhead stays small; a batch lost with its worker is recomputed by Dask (and tasks
that raise are retried), so a lost worker changes nothing in the results. ``resume``
continues a file whose run was interrupted, re-evaluating nothing it holds.
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from acdm.design.cluster import WORKER_ENV, Pool, Sizer, batches, close_all
from acdm.design.cluster import client as open_client
from acdm.design.evaluate import Evaluation, Problem, build_robot, evaluate_many
from acdm.design.inventory import Inventory
from acdm.design.ratings import check_ratings, skipped_checks
from acdm.design.report import template_json
from acdm.design.signature import mechanism_signature
from acdm.design.space import AnyCandidate, count, from_key, stream
from acdm.design.store import Store
from acdm.design.task import Task
from acdm.errors import AcdmError, FileError, NotSupportedError

if TYPE_CHECKING:
    from acdm.design.numeric import Kit

__all__ = ["WORKER_ENV", "PhaseStats", "RunSummary", "SpaceSize", "census_batch",
           "close_all", "evaluate_batch", "run_search", "signature_of"]

@dataclass(frozen=True)
class SpaceSize:
    """Size of the design space.

    Attributes:
        raw: Every assembly the inventory allows (all types and surface codes).
        enumerated: After merging symmetric surfaces (what the census builds).
        distinct: Distinct mechanisms (after the kinematic signature), ``None`` until
            the census is complete.
    """

    raw: int
    enumerated: int
    distinct: int | None = None


@dataclass
class PhaseStats:
    """Timing of one phase: ``efficiency`` is worker compute time over
    ``workers × wall time``; ``overhead = 1 − efficiency`` (scheduling, transfer,
    the driver, idle workers at the end)."""

    name: str
    candidates: int = 0
    batches: int = 0
    seconds: float = 0.0
    compute_seconds: float = 0.0
    workers: int = 1

    @property
    def rate(self) -> float:
        """Candidates per second."""
        return self.candidates / self.seconds if self.seconds > 0 else 0.0

    @property
    def efficiency(self) -> float:
        """Compute time over available worker time (0 to 1)."""
        wall = self.seconds * self.workers
        return min(1.0, self.compute_seconds / wall) if wall > 0 else 0.0

    @property
    def overhead(self) -> float:
        """``1 − efficiency``."""
        return 1.0 - self.efficiency if self.candidates else 0.0


@dataclass
class RunSummary:
    """What a run did."""

    space: SpaceSize
    stored: int
    feasible: int
    workers: int
    seconds: float
    phases: dict[str, PhaseStats] = field(default_factory=dict)

    @property
    def evaluated(self) -> int:
        """Candidates evaluated by this run (not counting those already stored)."""
        return self.phases["evaluate"].candidates if "evaluate" in self.phases else 0


def census_batch(problem: Problem, batch: Sequence[AnyCandidate]
                 ) -> tuple[list[tuple[int, str, str]], float]:
    """Signatures of a batch: ``[(index, key, signature)]`` and the seconds it took. A
    candidate whose robot cannot be built gets a signature of its own (its evaluation
    then records why)."""
    from acdm.design.enumerate import Candidate
    from acdm.design.numeric import numeric_kit
    from acdm.design.signature import signatures

    t0 = time.perf_counter()
    kit = numeric_kit(problem.inventory)
    rows: list[tuple[int, str, str]] = []
    numeric = []  # (row, features): serial chains signed together, on the numeric chains
    for c in batch:
        sig = ""
        if kit is not None and isinstance(c, Candidate):
            try:
                numeric.append((len(rows), kit.features(c)))
            except AcdmError:
                sig = "unbuildable:" + c.key
        else:
            sig = signature_of(problem, kit, c)
        rows.append((c.index, c.key, sig))
    for (row, _), sig in zip(numeric, signatures([f for _, f in numeric]), strict=True):
        rows[row] = (rows[row][0], rows[row][1], sig)
    return rows, time.perf_counter() - t0


def signature_of(problem: Problem, kit: Kit | None, c: AnyCandidate) -> str:
    """The kinematic signature of ``c`` (on its numeric chain when ``kit``, the
    inventory's :func:`acdm.design.numeric.numeric_kit`, is not ``None``: the same
    signature); a candidate whose robot cannot be built gets one of its own."""
    from acdm.design.parallel_families import ParallelCandidate
    from acdm.design.trees import TreeCandidate, tree_signature
    from acdm.reconfig.signature import features_signature

    try:
        if isinstance(c, ParallelCandidate):  # deduplicated by construction
            return "parallel:" + c.key
        if isinstance(c, TreeCandidate):
            return tree_signature(build_robot(problem.inventory, c))
        if kit is not None:
            return features_signature(kit.features(c))
        return mechanism_signature(build_robot(problem.inventory, c))
    except AcdmError:
        return "unbuildable:" + c.key


def evaluate_batch(problem: Problem, batch: Sequence[AnyCandidate]
                   ) -> tuple[list[Evaluation], float]:
    """Evaluations of a batch and the seconds it took."""
    t0 = time.perf_counter()
    if problem.inventory.parallel is not None:  # closed chains: one robot each
        from acdm.design.parallel_eval import evaluate_parallel

        out = [evaluate_parallel(problem, c) for c in batch]  # type: ignore[arg-type]
    else:
        out = evaluate_many(problem, batch)  # type: ignore[arg-type]
    return out, time.perf_counter() - t0


def _open(db: str | os.PathLike[str], problem: Problem, resume: bool, space: SpaceSize
          ) -> Store:
    existed = os.path.exists(db) and os.path.getsize(db) > 0
    store = Store(db)
    if existed and not store.is_empty():
        if not resume:
            store.close()
            raise FileError("the results file already holds a search; pass --resume to "
                            "continue it, --overwrite to replace it, or choose another file",
                            path=os.fspath(db))
        if store.meta("problem") != problem.digest:
            other = f"{store.meta('inventory')!r} × {store.meta('task')!r}"
            store.close()
            raise FileError(f"the results file belongs to another inventory or task (its "
                            f"search is {other}); choose another file", path=os.fspath(db))
    else:
        store.set_meta(problem=problem.digest, inventory=problem.inventory.name,
                       task=problem.task.name, raw=space.raw, enumerated=space.enumerated,
                       objectives=",".join(problem.task.objectives),
                       length_unit=problem.inventory.length_unit, census_complete=0,
                       skipped="\n".join(skipped_checks(problem.inventory, problem.task)),
                       robot_template=template_json(
                           problem.inventory.length_unit, problem.inventory.tool,
                           [c.path for c in problem.inventory.catalogs]))
    return store


def _pending_census(inv: Inventory, store: Store) -> Iterator[AnyCandidate]:
    done = store.census_indices()
    nxt = next(done, None)
    for c in stream(inv):
        while nxt is not None and nxt < c.index:
            nxt = next(done, None)
        if nxt == c.index:
            continue
        yield c


def _pending_evaluations(store: Store) -> Iterator[AnyCandidate]:
    after = -1
    while True:
        page = store.representatives(after, 5000)
        if not page:
            return
        for idx, key in page:
            yield from_key(key, idx)
        after = page[-1][0]


def _phase(name: str, pool: Pool, fn: Any, problem: Problem, items: Iterator[AnyCandidate],
           total: int, batch_seconds: float, progress: bool,
           store_fn: Callable[[list[Any]], None]) -> PhaseStats:
    from tqdm import tqdm

    stats = PhaseStats(name, workers=pool.workers)
    sizer = Sizer(batch_seconds, pool.workers)
    bar = tqdm(total=total, desc=name, unit="cand", disable=not progress, smoothing=0.1,
               dynamic_ncols=True)
    t0 = time.perf_counter()

    def on_result(result: list[Any], seconds: float) -> None:
        store_fn(result)
        sizer.update(len(result), seconds)
        stats.candidates += len(result)
        stats.batches += 1
        stats.compute_seconds += seconds
        bar.update(len(result))

    try:
        pool.run(fn, problem, batches(items, sizer, total), on_result)
    finally:
        bar.close()
    stats.seconds = time.perf_counter() - t0
    return stats


def run_search(inventory: Inventory, task: Task, db: str | os.PathLike[str], *,
               scheduler: str | None = None, workers: int | None = None,
               single_process: bool = False, resume: bool = False,
               batch_seconds: float = 1.0, progress: bool = False,
               report: Callable[[str], None] | None = None) -> RunSummary:
    """Search the configurations of ``inventory`` for ``task``; results go to ``db``.

    Args:
        inventory: The modules.
        task: The task.
        db: The SQLite results file.
        scheduler: Address of an existing Dask scheduler (``tcp://HOST:PORT``).
        workers: Worker processes of the embedded cluster (default: every core).
        single_process: Evaluate in this process, without Dask.
        resume: Continue an interrupted run stored in ``db``.
        batch_seconds: Aimed-for duration of one batch on a worker.
        progress: Show progress bars (candidates done, rate, ETA) on standard error.
        report: Called with one line of text for each stage (e.g. the space size).

    Raises:
        FileError: ``db`` holds another search, or holds one and ``resume`` is False;
            the task asks for a margin on a rating the modules do not give
            (:func:`acdm.design.ratings.check_ratings`).
    """
    say = report or (lambda _line: None)
    t0 = time.perf_counter()
    check_ratings(inventory, task)
    problem = Problem.of(inventory, task)
    if inventory.arms > 1 and task.paths:
        raise NotSupportedError("paths are checked on serial chains only; a tree's targets "
                                "are points (drop 'paths' from the task or 'arms' from the "
                                "inventory)")
    if inventory.parallel is not None and (task.paths or task.workspace is not None
                                           or task.collision_free
                                           or task.current is not None):
        raise NotSupportedError("a parallel inventory's targets are poses only: drop "
                                "'paths', 'workspace', 'collision_free' and 'current' "
                                "from the task")
    space = SpaceSize(count(inventory, prune=False), count(inventory))
    store = _open(db, problem, resume, space)
    if store.meta("search") is not None:
        other = store.meta("search")
        store.close()
        raise FileError(f"the results file holds an evolutionary search ({other}); resume "
                        "it with --search evolve, or choose another file", path=os.fspath(db))
    client = cluster = None
    try:
        say(f"design space: {space.raw} assemblies, {space.enumerated} after merging "
            "symmetric surfaces")
        n = 1
        if not single_process:
            client, cluster, n = open_client(scheduler, workers)
        pool = Pool(client, n)
        phases = {}
        if store.meta("census_complete") != "1":
            todo = space.enumerated - store.census_count()
            phases["census"] = _phase("census", pool, census_batch, problem,
                                      _pending_census(inventory, store), todo,
                                      batch_seconds, progress, store.add_census)
            store.set_meta(census_complete=1)
        distinct = store.distinct_count()
        space = SpaceSize(space.raw, space.enumerated, distinct)
        done = store.result_count()
        say(f"distinct mechanisms: {distinct} (duplicates removed: "
            f"{space.enumerated - distinct}); already evaluated: {done}; workers: {n}")
        phases["evaluate"] = _phase("evaluate", pool, evaluate_batch, problem,
                                    _pending_evaluations(store), distinct - done,
                                    batch_seconds, progress, store.add_results)
        store.set_meta(complete=1)
        return RunSummary(space, store.result_count(), store.result_count(feasible=True), n,
                          time.perf_counter() - t0, phases)
    finally:
        close_all(store, client, cluster)
