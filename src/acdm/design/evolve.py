"""The evolutionary search, for spaces too large to enumerate: NSGA-II (pymoo).

pymoo's :class:`~pymoo.algorithms.moo.nsga2.NSGA2` runs in its ask-and-tell form: each
generation it asks for the offspring to evaluate, this module evaluates them (in
batches, in this process or on the Dask cluster, exactly as the exhaustive search does)
and tells it the costs. The genome is a serial candidate, varied and repaired by
:mod:`acdm.design.genome` into canonical form; candidates with the same kinematic
signature are one design, evaluated once. A design's costs are its objectives
(:func:`acdm.design.pareto.costs`); an infeasible one carries a constraint violation
graded by how far it got (a torque failure is nearer than an unreachable target), so
the population moves toward feasibility first.

Half of each generation's offspring come from a Pareto local search instead: designs
not evaluated yet that are one change away (:func:`acdm.design.genome.neighbours`: a
module's type or surface, two modules swapped, one moved, one inserted or removed) from
the designs on the front so far, the front's members taken in turn. Feasible designs of
a module set are few and lie close together (orderings of the same modules), so
walking their neighbourhoods finds the front's members that crossover and random
mutation rarely hit: on the README example NSGA-II alone reached 0.79–0.87 of the
exhaustive front's hypervolume for half of the seeds tried, with the local search
every seed tried reaches it (tests/design/test_evolve.py).

Every evaluation is stored in the SQLite results file as it arrives (the census table
holds each design's signature). The algorithm is deterministic for a seed, so
``resume`` replays the generations from the stored evaluations (nothing is evaluated
again) and continues. The run ends after ``generations`` generations or when
``evaluations`` designs have been evaluated.
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from pymoo.algorithms.moo.nsga2 import NSGA2
from pymoo.core.crossover import Crossover
from pymoo.core.duplicate import ElementwiseDuplicateElimination
from pymoo.core.evaluator import Evaluator
from pymoo.core.mutation import Mutation
from pymoo.core.problem import Problem as PymooProblem
from pymoo.core.sampling import Sampling
from pymoo.core.termination import NoTermination
from pymoo.problems.static import StaticProblem

from acdm.design.cluster import Pool, close_all
from acdm.design.cluster import client as open_client
from acdm.design.evaluate import Evaluation, Problem
from acdm.design.genome import cross, mutate, neighbours, random_candidate
from acdm.design.inventory import Inventory
from acdm.design.numeric import numeric_kit
from acdm.design.pareto import costs, pareto_layers
from acdm.design.ratings import check_ratings
from acdm.design.runner import (
    PhaseStats,
    RunSummary,
    SpaceSize,
    _open,
    evaluate_batch,
    signature_of,
)
from acdm.design.space import AnyCandidate, count, from_key
from acdm.design.store import Store
from acdm.design.task import Task
from acdm.errors import FileError, NotSupportedError

__all__ = ["EvolveSettings", "run_evolution"]

#: Constraint violation of an infeasible design, by the stage that rejected it.
VIOLATION = {"model": 10.0, "ratings": 10.0, "reach": 8.0, "ik": 6.0, "limits": 5.0,
             "torque": 3.0, "workspace": 2.0, "collision": 2.0, "motion": 1.0}


@dataclass(frozen=True)
class EvolveSettings:
    """Settings of :func:`run_evolution`.

    Attributes:
        population: Designs per generation.
        generations: Most generations.
        evaluations: Most distinct designs evaluated (the budget).
        seed: Seed of the algorithm (the same seed gives the same run).
    """

    population: int = 40
    generations: int = 100
    evaluations: int = 2000
    seed: int = 0

    def describe(self) -> str:
        """The settings as one line (stored in the results file)."""
        return (f"nsga2 population={self.population} generations={self.generations} "
                f"evaluations={self.evaluations} seed={self.seed}")


@dataclass(frozen=True)
class Genome:
    """The variation of one kind of design space: serial chains
    (:mod:`acdm.design.genome`) or trees (:mod:`acdm.design.tree_genome`)."""

    random: Callable[[Inventory, np.random.Generator], Any]
    mutate: Callable[[Inventory, Any, np.random.Generator], Any]
    cross: Callable[[Inventory, Any, Any, np.random.Generator], Any]
    neighbours: Callable[[Inventory, Any], list[Any]]

    @staticmethod
    def of(inv: Inventory) -> Genome:
        """The genome of ``inv``'s space (trees when it asks for arms)."""
        if inv.arms > 1:
            from acdm.design import tree_genome as t

            return Genome(t.random_tree, t.mutate_tree, t.cross_trees, t.tree_neighbours)
        return Genome(random_candidate, mutate, cross, neighbours)


def _operators(inv: Inventory, genome: Genome) -> tuple[Any, Any, Any, Any]:
    """pymoo's sampling, crossover, mutation and duplicate elimination over genomes."""

    class Sample(Sampling):  # type: ignore[misc]
        def _do(self, problem: Any, n_samples: int, *, random_state: Any = None,
                **kwargs: Any) -> Any:
            X = np.empty((n_samples, 1), dtype=object)
            for i in range(n_samples):
                X[i, 0] = genome.random(inv, random_state)
            return X

    class Cross(Crossover):  # type: ignore[misc]
        def __init__(self) -> None:
            super().__init__(2, 2)

        def _do(self, problem: Any, X: Any, *, random_state: Any = None, **kwargs: Any
                ) -> Any:
            _, n_matings, _ = X.shape
            Y = np.empty((2, n_matings, 1), dtype=object)
            for k in range(n_matings):
                a, b = X[0, k, 0], X[1, k, 0]
                Y[0, k, 0] = genome.cross(inv, a, b, random_state)
                Y[1, k, 0] = genome.cross(inv, b, a, random_state)
            return Y

    class Mutate(Mutation):  # type: ignore[misc]
        def _do(self, problem: Any, X: Any, *, random_state: Any = None, **kwargs: Any
                ) -> Any:
            for i in range(len(X)):
                if random_state.random() < 0.7:
                    X[i, 0] = genome.mutate(inv, X[i, 0], random_state)
            return X

    class Same(ElementwiseDuplicateElimination):  # type: ignore[misc]
        def is_equal(self, a: Any, b: Any) -> bool:
            return bool(a.X[0].key == b.X[0].key)  # canonical genomes: equal keys

    return Sample(), Cross(), Mutate(), Same()


class _Evaluator:
    """Evaluates genomes once per signature, with the store as cache.

    Designs are numbered in the order they are first asked for in this run, so a
    resumed run (which replays the same generations) gives them the same numbers."""

    def __init__(self, problem: Problem, store: Store, pool: Pool, batch: int,
                 progress: Callable[[int], None]) -> None:
        self.problem, self.store, self.pool, self.batch = problem, store, pool, batch
        self.progress = progress
        self.kit = numeric_kit(problem.inventory)
        self.stored: dict[str, Evaluation] = {e.key: e for e in store.results()}
        self.seen: dict[str, str] = {}          # signature → key, in this run
        self.signature_of: dict[str, str] = {}  # key → signature
        self._signatures: dict[str, str] = {}  # key → signature, of every genome met
        self.neighbours: dict[str, list[AnyCandidate]] = {}  # key → its neighbours
        self.stats = PhaseStats("evaluate", workers=pool.workers)

    def signature(self, c: AnyCandidate) -> str:
        """The kinematic signature of ``c``, computed once per key in a run (the local
        search meets the same neighbours of the front generation after generation)."""
        sig = self._signatures.get(c.key)
        if sig is None:
            sig = self._signatures[c.key] = signature_of(self.problem, self.kit, c)
        return sig

    @property
    def evaluated(self) -> int:
        """Distinct designs asked for so far (the budget's count)."""
        return len(self.seen)

    def __call__(self, genomes: list[AnyCandidate], budget: int) -> list[Evaluation | None]:
        """The evaluation of each genome (``None`` past the budget)."""
        keys, todo = [], []
        for c in genomes:
            sig = self.signature(c)
            key = self.seen.get(sig)
            if key is None and len(self.seen) < budget:
                key = self.seen[sig] = c.key
                self.signature_of[key] = sig
                if key not in self.stored:
                    todo.append(from_key(key, len(self.seen) - 1))
            keys.append(key)
        if todo:
            t0 = time.perf_counter()
            chunks: list[list[AnyCandidate]] = [list(todo[i:i + self.batch])
                                                 for i in range(0, len(todo), self.batch)]

            def on_result(result: list[Evaluation], seconds: float) -> None:
                self.store.add_census([(e.index, e.key, self.signature_of[e.key])
                                       for e in result])
                self.store.add_results(result)
                self.stored.update({e.key: e for e in result})
                self.stats.candidates += len(result)
                self.stats.batches += 1
                self.stats.compute_seconds += seconds
                self.progress(len(result))

            self.pool.run(evaluate_batch, self.problem, iter(chunks), on_result)
            self.stats.seconds += time.perf_counter() - t0
        return [None if k is None else self.stored[k] for k in keys]


def _costs(evaluations: list[Evaluation | None], objectives: tuple[str, ...]
           ) -> tuple[np.ndarray[Any, Any], np.ndarray[Any, Any]]:
    F = np.zeros((len(evaluations), len(objectives)))
    G = np.zeros((len(evaluations), 1))
    for i, e in enumerate(evaluations):
        if e is None:  # past the budget: the worst of all
            G[i, 0] = 100.0
        elif not e.feasible:
            G[i, 0] = VIOLATION.get(e.stage, 10.0)
        else:
            row = costs([e], objectives)[0]
            F[i] = np.where(np.isfinite(row), row, 1e12)
    return F, G


def _local(inv: Inventory, genome: Genome, ev: _Evaluator, objectives: tuple[str, ...],
           rng: np.random.Generator, most: int) -> list[AnyCandidate]:
    """Up to ``most`` designs not evaluated yet, each one change away from a design on the
    front so far (the Pareto local search half of each generation, module docstring;
    while none is feasible, from the designs rejected at the latest stage), taken from
    the front's members in turn, in an order drawn from ``rng``."""
    done = [ev.stored[k] for k in ev.seen.values() if k in ev.stored]
    if not done or most <= 0:
        return []
    front = [e for e in done if e.feasible]
    if front:
        front = [e for e, on in zip(front, pareto_layers(costs(front, objectives)) == 0,
                                    strict=True) if on]
    else:  # none feasible yet: the designs that got furthest
        least = min(VIOLATION.get(e.stage, 10.0) for e in done)
        front = [e for e in done if VIOLATION.get(e.stage, 10.0) == least]
    pools = []
    for i in rng.permutation(len(front)):
        key = front[int(i)].key
        options = ev.neighbours.get(key)
        if options is None:  # a design stays on the front for generations: once each
            options = ev.neighbours[key] = genome.neighbours(inv, from_key(key, -1))
        pools.append([options[int(j)] for j in rng.permutation(len(options))])
    out: list[AnyCandidate] = []
    taken: set[str] = set()
    while len(out) < most and any(pools):
        for pool in pools:
            while pool:
                c = pool.pop()
                sig = ev.signature(c)
                if sig not in ev.seen and sig not in taken:
                    taken.add(sig)
                    out.append(c)
                    break
            if len(out) >= most:
                break
    return out


def run_evolution(inventory: Inventory, task: Task, db: str | os.PathLike[str],
                  settings: EvolveSettings = EvolveSettings(), *,
                  scheduler: str | None = None, workers: int | None = None,
                  single_process: bool = False, resume: bool = False, batch: int = 16,
                  progress: bool = False, report: Callable[[str], None] | None = None
                  ) -> RunSummary:
    """Search ``inventory`` for ``task`` with NSGA-II (module docstring); results go to
    ``db`` (the same file format as :func:`acdm.design.runner.run_search`).

    Raises:
        FileError: ``db`` holds another search (or the same with other settings), or
            holds one and ``resume`` is False.
    """
    from tqdm import tqdm

    say = report or (lambda _line: None)
    t0 = time.perf_counter()
    if inventory.parallel is not None:
        raise NotSupportedError("the evolutionary search's genome is a serial chain or a "
                                "tree; search parallel mechanisms exhaustively")
    check_ratings(inventory, task)
    problem = Problem.of(inventory, task)
    space = SpaceSize(count(inventory, prune=False), count(inventory))
    store = _open(db, problem, resume, space)
    if store.meta("search") not in (None, settings.describe()):
        other = store.meta("search")
        store.close()
        raise FileError(f"the results file holds a search with other settings ({other}); "
                        "resume it with those, or choose another file", path=os.fspath(db))
    store.set_meta(search=settings.describe(), census_complete=1)
    client = cluster = None
    try:
        say(f"design space: {space.raw} assemblies, {space.enumerated} after merging "
            f"symmetric surfaces; evolutionary search ({settings.describe()})")
        n = 1
        if not single_process:
            client, cluster, n = open_client(scheduler, workers)
        bar = tqdm(total=settings.evaluations, desc="evolve", unit="design",
                   disable=not progress, dynamic_ncols=True)
        ev = _Evaluator(problem, store, Pool(client, n), batch, bar.update)
        bar.update(len(ev.stored))
        if ev.stored:
            say(f"already evaluated: {len(ev.stored)} (replaying the stored generations)")
        genome = Genome.of(inventory)
        sample, crossover, mutation, dedup = _operators(inventory, genome)
        algorithm = NSGA2(pop_size=settings.population, sampling=sample, crossover=crossover,
                          mutation=mutation, eliminate_duplicates=dedup)
        objectives = task.objectives
        pp = PymooProblem(n_var=1, n_obj=len(objectives), n_ieq_constr=1, vtype=object)
        algorithm.setup(pp, termination=NoTermination(), seed=settings.seed, verbose=False)
        generation = 0
        local_rng = np.random.default_rng([settings.seed, 1])
        try:
            while generation < settings.generations and ev.evaluated < settings.evaluations:
                pop = algorithm.ask()
                X = pop.get("X")
                for j, c in enumerate(_local(inventory, genome, ev, objectives, local_rng,
                                             len(X) // 2)):
                    X[j, 0] = c
                pop.set("X", X)
                results = ev([x[0] for x in pop.get("X")], settings.evaluations)
                F, G = _costs(results, objectives)
                Evaluator().eval(StaticProblem(pp, F=F, G=G), pop)
                algorithm.tell(infills=pop)
                generation += 1
        finally:
            bar.close()
        store.set_meta(complete=1, generations=generation)
        say(f"{generation} generations, {ev.evaluated} designs evaluated")
        ev.stats.seconds = max(ev.stats.seconds, 1e-9)
        return RunSummary(SpaceSize(space.raw, space.enumerated, None), store.result_count(),
                          store.result_count(feasible=True), n, time.perf_counter() - t0,
                          {"evaluate": ev.stats})
    finally:
        close_all(store, client, cluster)
