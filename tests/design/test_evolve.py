"""The evolutionary search: genomes in the enumerated space, the hypervolume of the
exhaustive front reached with a tenth of the evaluations, resume after an interruption."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from pymoo.indicators.hv import HV

from acdm.design.enumerate import enumerate_candidates
from acdm.design.evaluate import Evaluation
from acdm.design.evolve import EvolveSettings, run_evolution
from acdm.design.genome import cross, is_valid, mutate, neighbours, random_candidate
from acdm.design.inventory import load_inventory
from acdm.design.pareto import costs
from acdm.design.store import Store
from acdm.design.task import load_task
from acdm.errors import FileError
from tests.design.helpers import SMALL

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


@pytest.mark.parametrize("name", sorted(SMALL))
def test_genomes_stay_in_the_enumerated_space(name: str) -> None:
    """Random, mutated and crossed genomes are valid and in canonical form: each is an
    enumerated candidate (symmetric surfaces merged), and they reach most of them."""
    inv = load_inventory(SMALL[name])
    keys = {c.key for c in enumerate_candidates(inv)}
    rng = np.random.default_rng(3)
    seen = set()
    for _ in range(400):
        a, b = random_candidate(inv, rng), random_candidate(inv, rng)
        for c in (a, mutate(inv, a, rng), cross(inv, a, b, rng)):
            assert is_valid(inv, c) and c.key in keys, c.key
            seen.add(c.key)
    assert len(seen) >= 0.5 * len(keys)


@pytest.mark.parametrize("name", sorted(SMALL))
def test_neighbours_are_enumerated_candidates_one_change_away(name: str) -> None:
    """The local search's neighbours: valid, in canonical form (each an enumerated
    candidate), distinct, never the design itself, and one module longer or shorter
    or of the same length."""
    inv = load_inventory(SMALL[name])
    keys = {c.key for c in enumerate_candidates(inv)}
    rng = np.random.default_rng(4)
    for _ in range(60):
        c = random_candidate(inv, rng)
        near = neighbours(inv, c)
        assert len({n.key for n in near}) == len(near) and c.key not in {n.key for n in near}
        for n in near:
            assert is_valid(inv, n) and n.key in keys, n.key
            if len(n.types) == len(c.types):
                assert (n.types, n.surfaces) != (c.types, c.surfaces), n.key
            else:
                assert abs(len(n.types) - len(c.types)) == 1


def _results(db: Path) -> list[Evaluation]:
    with Store(db, readonly=True) as s:
        return s.results()


@pytest.mark.parametrize("seed", range(6))
def test_hypervolume_with_a_tenth_of_the_evaluations(
        tmp_path: Path, exhaustive: list[Evaluation], seed: int) -> None:
    """The README example (6,240 distinct candidates, four objectives): NSGA-II with at
    most 10 % of the evaluations finds at least 95 % of the hypervolume of the
    exhaustive Pareto front (objectives scaled to [0, 1] over the exhaustive feasible
    designs, reference point 1.1 in every objective; pymoo's hypervolume)."""
    inv = load_inventory(EXAMPLES / "design-inventory.yaml")
    task = load_task(EXAMPLES / "design-task.yaml")
    budget = len(exhaustive) // 10
    db = tmp_path / "evolve.db"
    summary = run_evolution(inv, task, db, EvolveSettings(population=40, generations=500,
                                                          evaluations=budget, seed=seed),
                            single_process=True)
    found = _results(db)
    assert len(found) <= budget and summary.evaluated <= budget
    C = costs([e for e in exhaustive if e.feasible], task.objectives)
    lo, hi = C.min(axis=0), C.max(axis=0)

    def hypervolume(c: np.ndarray) -> float:  # type: ignore[type-arg]
        z = (c - lo) / np.where(hi > lo, hi - lo, 1.0)
        return float(HV(ref_point=np.full(c.shape[1], 1.1))(z))

    ours = hypervolume(costs([e for e in found if e.feasible], task.objectives))
    assert ours >= 0.95 * hypervolume(C), (ours, hypervolume(C))
    by_key = {e.key: e for e in exhaustive}  # the same records as the exhaustive search
    assert all({**e.__dict__, "seconds": 0, "index": 0}
               == {**by_key[e.key].__dict__, "seconds": 0, "index": 0} for e in found)


def test_interrupted_evolution_resumes_without_evaluating_again(tmp_path: Path) -> None:
    inv = load_inventory(EXAMPLES / "design-inventory.yaml")
    task = load_task(EXAMPLES / "design-task.yaml")
    settings = EvolveSettings(population=16, generations=6, evaluations=80, seed=5)
    whole = tmp_path / "whole.db"
    run_evolution(inv, task, whole, settings, single_process=True)
    cut = tmp_path / "cut.db"
    lines: list[str] = []

    class Stop(Exception):
        pass

    import acdm.design.evolve as evolve

    real = evolve.evaluate_batch
    calls = [0]

    def interrupted(problem, batch):  # type: ignore[no-untyped-def]
        calls[0] += 1
        if calls[0] > 3:
            raise Stop
        return real(problem, batch)

    evolve.evaluate_batch = interrupted
    try:
        with pytest.raises(Stop):
            run_evolution(inv, task, cut, settings, single_process=True, batch=8)
    finally:
        evolve.evaluate_batch = real
    stored = {e.key: e.seconds for e in _results(cut)}
    assert 0 < len(stored) < len(_results(whole))
    with pytest.raises(FileError, match="pass --resume"):
        run_evolution(inv, task, cut, settings, single_process=True)
    with pytest.raises(FileError, match="other settings"):
        run_evolution(inv, task, cut, EvolveSettings(population=16, seed=6),
                      single_process=True, resume=True)
    run_evolution(inv, task, cut, settings, single_process=True, resume=True,
                  report=lines.append)
    final = _results(cut)
    assert any(f"already evaluated: {len(stored)}" in line for line in lines)
    assert {e.key: e.seconds for e in final if e.key in stored} == stored
    a = sorted(({**e.__dict__, "seconds": 0} for e in final), key=lambda d: d["key"])
    b = sorted(({**e.__dict__, "seconds": 0} for e in _results(whole)), key=lambda d: d["key"])
    assert a == b


@pytest.mark.parametrize("seed", [0, 1])
def test_a_space_too_large_to_enumerate(tmp_path: Path, seed: int) -> None:
    """examples/design-large-inventory.yaml (about 1e9 assemblies, 19.5 million after
    merging surfaces; counted, never listed): 400 evaluations of the evolutionary
    search against 400 designs drawn at random (its first generation alone, the same
    budget). It finds over five times as many feasible designs, and a front of at
    least twice the hypervolume (scaled over both runs' feasible designs; in the run
    that fixed this test 112-146 against 9-13 feasible, 4-5 times the hypervolume)."""
    inv = load_inventory(EXAMPLES / "design-large-inventory.yaml")
    task = load_task(EXAMPLES / "design-task.yaml")

    def feasible(name: str, settings: EvolveSettings) -> list[Evaluation]:
        summary = run_evolution(inv, task, tmp_path / f"{name}.db", settings,
                                single_process=True)
        assert summary.space.raw > 10**8 and summary.stored <= 400
        return [e for e in _results(tmp_path / f"{name}.db") if e.feasible]

    ours = feasible("evolve", EvolveSettings(population=40, evaluations=400, seed=seed))
    drawn = feasible("random", EvolveSettings(population=400, generations=1,
                                              evaluations=400, seed=seed))
    assert len(ours) > 5 * len(drawn)
    C = costs(ours + drawn, task.objectives)
    lo, hi = C.min(axis=0), C.max(axis=0)

    def hypervolume(found: list[Evaluation]) -> float:
        z = (costs(found, task.objectives) - lo) / np.where(hi > lo, hi - lo, 1.0)
        return float(HV(ref_point=np.full(z.shape[1], 1.1))(z)) if len(found) else 0.0

    assert hypervolume(ours) >= 2 * hypervolume(drawn)


def test_the_evaluator_computes_each_signature_once(tmp_path: Path,
                                                    monkeypatch: pytest.MonkeyPatch) -> None:
    """The run's signature cache gives what :func:`acdm.design.runner.signature_of`
    gives, and asks it once per key (genomes met again, as the local search meets the
    front's neighbours, are not recomputed)."""
    import acdm.design.evolve as evolve
    from acdm.design.cluster import Pool
    from acdm.design.evaluate import Problem
    from acdm.design.runner import signature_of

    inv = load_inventory(SMALL["two-links-tool-offset"])
    problem = Problem.of(inv, load_task({"name": "t", "targets": [{"xyz": [100, 0, 100]}]}))
    calls: list[str] = []

    def counted(p: Problem, kit: object, c: object) -> str:
        calls.append(c.key)  # type: ignore[attr-defined]
        return signature_of(p, kit, c)  # type: ignore[arg-type]

    monkeypatch.setattr(evolve, "signature_of", counted)
    with Store(tmp_path / "s.db") as store:
        ev = evolve._Evaluator(problem, store, Pool(None, 1), 8, lambda n: None)
        rng = np.random.default_rng(2)
        genomes = [random_candidate(inv, rng) for _ in range(40)]
        first = [ev.signature(c) for c in genomes]
        again = [ev.signature(c) for c in reversed(genomes)]
    assert again == first[::-1]
    assert sorted(calls) == sorted({c.key for c in genomes}) and len(set(calls)) > 3
    kit = ev.kit
    assert first == [signature_of(problem, kit, c) for c in genomes]
    assert len(set(first)) > 1
