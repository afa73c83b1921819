"""Design for a CoBRA task: which assembly of a module database, where its base, and how
it moves — the whole solution, ranked by the task's cost.

The inventory names one CoBRA module database (``catalogs: [modules.json]``, with
``count``/``modules`` limits, :mod:`acdm.design.inventory`); its serial candidates are
enumerated with the connectors that fit (:func:`acdm.design.space.stream`), and only
those ending in a module whose chosen connector is an end effector (connector type
``eef``: the tool CoBRA and Timor place there) are kept. Two phases, each on the Dask
cluster (or in this process):

1. **Screen** every candidate: IK for every goal pose from a few base poses the task
   accepts (:func:`acdm.tasks.solve.base_candidates`); a candidate that misses a goal
   pose from all of them is out (the report counts them).
2. **Solve** the rest, best screened first (fewest goals missed, then the shortest
   joint distance through the goals, then fewest modules), with
   :func:`acdm.tasks.solve.solve`: base pose, IK, OMPL paths, TOPP-RA timing, judged by
   acdm's judge (Timor's verdict). No candidate is started after the time limit, and an
   attempt under way plans no further base pose after it (the one being planned
   finishes, so a run may end a few seconds late); the valid solutions are ranked by
   the cost.

The result holds the best :class:`~acdm.tasks.solution.Solution` (write it with
:func:`acdm.tasks.write_solution`) and a row per solved candidate.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from acdm.design.build import catalog_paths
from acdm.design.enumerate import Candidate
from acdm.design.inventory import Inventory
from acdm.design.space import stream
from acdm.errors import NotSupportedError
from acdm.tasks import model as m
from acdm.tasks.assembly import ModuleSet, build_robot, load_module_set, set_name
from acdm.tasks.solution import Assembly, Solution

__all__ = ["Found", "Screened", "TaskJob", "TaskSearchResult", "assembly_of",
           "screen_candidate", "search_task", "solve_candidate"]

Report = Callable[[str], None]

#: Share of the time limit the screen may take; solving has the rest (at least).
SCREEN_SHARE = 0.5


@dataclass(frozen=True)
class TaskJob:
    """What every worker needs: the inventory, the task and the settings."""

    inventory: Inventory
    task: m.Task
    cost_function: str = "cyc"
    seed: int = 0
    plan_budget: float = 1.0


@dataclass(frozen=True)
class Screened:
    """A screened candidate: goal poses missed from its best base, and the joint
    distance through the goals there (rad / m)."""

    candidate: Candidate
    missed: int
    distance: float


@dataclass(frozen=True)
class Found:
    """A solved (or failed) candidate.

    Attributes:
        candidate: The candidate; ``assembly``: as CoBRA names it.
        cost: Its solution's cost (``None`` when none is valid).
        reason: Why there is none (empty when there is).
        seconds: Time to solve it.
        solution: The valid solution, or ``None``.
    """

    candidate: Candidate
    assembly: Assembly
    cost: float | None
    reason: str
    seconds: float
    solution: Solution | None = None


@dataclass(frozen=True)
class TaskSearchResult:
    """The outcome of :func:`search_task`.

    Attributes:
        screened: Candidates ending in an end effector that were screened;
            ``complete``: whether that is all of them (else the time limit came first);
            ``reachable``: that passed the screen; ``solved``: attempted.
        found: Every attempt, valid ones first by cost.
        seconds: Wall time; ``workers``: processes used.
    """

    screened: int
    complete: bool
    reachable: int
    solved: int
    found: tuple[Found, ...] = field(default=())
    seconds: float = 0.0
    workers: int = 1

    @property
    def best(self) -> Found | None:
        """The valid solution of lowest cost, if any."""
        return self.found[0] if self.found and self.found[0].solution is not None else None


def _module_set(inventory: Inventory) -> ModuleSet:
    paths = catalog_paths(inventory)
    if len(paths) != 1:
        raise NotSupportedError("a CoBRA task is designed for from one CoBRA module "
                                f"database; the inventory names {len(paths)} catalogs")
    return load_module_set(paths[0])


def _connector(modules: ModuleSet, type_name: str, code: int | None) -> Any:
    return next(c for c in modules.catalog[type_name].connectors if c.code == code)


def assembly_of(candidate: Candidate, modules: ModuleSet) -> Assembly:
    """The candidate as a CoBRA assembly: module IDs in chain order, each joined by the
    connector of its surface code to the next module's mount connector."""
    ids = {name: mid for mid, name in modules.names.items()}
    order = tuple(ids[t] for t in candidate.types)
    joins = tuple((i, _connector(modules, candidate.types[i], candidate.surfaces[i]).id,
                   i + 1, _connector(modules, candidate.types[i + 1], None).id)
                  for i in range(len(order) - 1))
    return Assembly(set_name(modules.path), order, joins)


def _ends_in_tool(candidate: Candidate, modules: ModuleSet) -> bool:
    last = _connector(modules, candidate.types[-1], candidate.surfaces[-1])
    return bool(last.type == "eef")


def screen_candidate(job: TaskJob, candidate: Candidate) -> Screened:
    """Phase 1: IK for the goal poses from up to four base poses."""
    from acdm.tasks.solve import base_candidates, score_base

    modules = _module_set(job.inventory)
    robot = build_robot(assembly_of(candidate, modules), modules)
    rng = np.random.default_rng(job.seed + candidate.index)
    best = min(score_base(job.task, robot, b, rng, give_up=True)
               for b in base_candidates(job.task, robot, rng, 2)[:4])
    return Screened(candidate, best[0], best[1])


def solve_candidate(job: TaskJob, candidate: Candidate, deadline: float | None = None
                    ) -> Found:
    """Phase 2: the whole solution (:func:`acdm.tasks.solve.solve`); after ``deadline``
    (``time.time()``) it plans no further base pose."""
    from acdm.tasks.solve import solve

    modules = _module_set(job.inventory)
    assembly = assembly_of(candidate, modules)
    robot = build_robot(assembly, modules)
    attempt = solve(job.task, robot, assembly, cost_function=job.cost_function,
                    seed=job.seed + candidate.index, bases=8, full=2,
                    plan_budget=job.plan_budget, deadline=deadline)
    cost = None if attempt.solution is None else attempt.solution.cost
    return Found(candidate, assembly, cost, attempt.reason, attempt.seconds,
                 attempt.solution)


def _warm(job: TaskJob, candidate: Candidate) -> None:
    """Load in this process what both phases use: the kernels of IK, collisions
    (discrete and swept) and inverse dynamics, the module set and the task's meshes."""
    from acdm.tasks.plan_motion import GoalPlanner

    screen_candidate(job, candidate)
    modules = _module_set(job.inventory)
    robot = build_robot(assembly_of(candidate, modules), modules)
    planner = GoalPlanner(job.task, robot, np.eye(4), seed=job.seed)
    q = np.zeros(robot.dof)
    planner.free(q)
    planner.segment_free(q, q + 1e-3)
    planner.tau(q[None], q[None], q[None])


def _candidates(inventory: Inventory, modules: ModuleSet) -> Iterator[Candidate]:
    if inventory.arms > 1 or inventory.parallel is not None:
        raise NotSupportedError("a CoBRA task is designed for with serial chains (a CoBRA "
                                "solution holds one chain); remove 'arms'/'parallel'")
    for c in stream(inventory):
        assert isinstance(c, Candidate)
        if _ends_in_tool(c, modules):
            yield c


class _Runner:
    """Runs a phase's function over items, on Dask or here, until a deadline."""

    def __init__(self, client: Any | None, workers: int, job: TaskJob) -> None:
        self.client, self.workers, self.job = client, workers, job
        # sent to every worker once, for both phases (hash=False: a key of its own)
        self.shared = None if client is None else client.scatter(job, broadcast=True,
                                                                 hash=False)

    def warm(self, candidate: Candidate) -> None:
        """Screen and solve ``candidate`` once in every process, results dropped: what
        the phases use (kernels, the module set, the task's meshes) is loaded before the
        time limit starts."""
        if self.client is None:
            _warm(self.job, candidate)
        else:
            self.client.run(_warm, self.job, candidate)

    def map(self, fn: Callable[..., Any], items: Iterable[Candidate], bar: Any,
            deadline: float, *extra: Any) -> tuple[list[Any], bool]:
        """The results of ``fn(job, item, *extra)`` in completion order, and whether every
        item was done (none is started after ``deadline``, ``time.monotonic()``)."""
        out: list[Any] = []
        pending = iter(items)
        if self.client is None:
            for c in pending:
                out.append(fn(self.job, c, *extra))
                bar.update(1)
                if time.monotonic() > deadline:
                    return out, next(pending, None) is None
            return out, True
        from distributed import as_completed

        first = [self.client.submit(fn, self.shared, c, *extra, pure=False)
                 for _, c in zip(range(2 * self.workers), pending, strict=False)]
        running = as_completed(first)  # type: ignore[no-untyped-call]
        complete = True
        for future in running:
            out.append(future.result())
            bar.update(1)
            if not complete:
                continue
            if time.monotonic() > deadline:
                complete = next(pending, None) is None
                continue
            nxt = next(pending, None)
            if nxt is not None:
                running.add(self.client.submit(  # type: ignore[no-untyped-call]
                    fn, self.shared, nxt, *extra, pure=False))
        return out, complete


def search_task(inventory: Inventory, task: m.Task, *, cost_function: str = "cyc",
                time_limit: float = 600.0, seed: int = 0, workers: int | None = None,
                scheduler: str | None = None, single_process: bool = False,
                progress: bool = False, report: Report | None = None) -> TaskSearchResult:
    """Find the assembly, base pose and motion of lowest cost for ``task``.

    Args:
        inventory: Names one CoBRA module database; serial chains only.
        task: The CoBRA task (:func:`acdm.tasks.read_task`).
        cost_function: CoBRA's cost descriptor the solutions are ranked by.
        time_limit: Seconds for both phases (the running attempts finish).
        seed: Seeds every random choice (per candidate: ``seed + index``).
        workers, scheduler, single_process: Where to run (as :func:`acdm.design.run_search`).
        progress: Draw progress bars on standard error.
        report: Called with a line of text per phase.

    Raises:
        NotSupportedError: Trees or parallel inventories, several catalogs.
        TaskFileError: A task acdm's solver cannot honour (before any work).
    """
    from tqdm import tqdm

    from acdm.tasks.costs import parse_cost_function
    from acdm.tasks.solve import check_supported

    t0 = time.monotonic()
    parse_cost_function(cost_function)
    check_supported(task)
    say = report or (lambda line: None)
    modules = _module_set(inventory)
    job = TaskJob(inventory, task, cost_function, seed)
    client = cluster = None
    n = 1
    if not single_process:
        from acdm.design.cluster import client as open_client

        client, cluster, n = open_client(scheduler, workers)
    try:
        runner = _Runner(client, n, job)
        first = next(_candidates(inventory, modules), None)
        if first is not None:  # every process loads and compiles what it uses, untimed
            runner.warm(first)
        say(f"{n} worker(s) ready in {time.monotonic() - t0:.1f} s")
        t0 = time.monotonic()  # the time limit is the search's, after the start-up
        # the screen may take at most SCREEN_SHARE of the time limit, the solving the rest
        with tqdm(desc="screen", unit="design", disable=not progress) as bar:
            screened, complete = runner.map(screen_candidate,
                                            _candidates(inventory, modules), bar,
                                            t0 + SCREEN_SHARE * time_limit)
        ok = sorted((s for s in screened if s.missed == 0),
                    key=lambda s: (s.distance, s.candidate.modules, s.candidate.index))
        say(f"screened {len(screened)}{'' if complete else ' (time limit: not all)'} "
            f"candidates ending in an end effector in {time.monotonic() - t0:.1f} s: "
            f"{len(ok)} reach every goal pose")
        with tqdm(total=len(ok), desc="solve", unit="design", disable=not progress) as bar:
            left = time_limit - (time.monotonic() - t0)
            found, _ = runner.map(solve_candidate, [s.candidate for s in ok], bar,
                                  t0 + time_limit, time.time() + left)
    finally:
        if client is not None:
            client.close()
        if cluster is not None:
            cluster.close()
    found.sort(key=lambda f: (f.cost is None, f.cost if f.cost is not None else 0.0,
                              f.candidate.index))
    return TaskSearchResult(len(screened), complete, len(ok), len(found), tuple(found),
                            time.monotonic() - t0, n)
