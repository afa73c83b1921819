"""A search over trees: the space as counted, every stored solution checked by forward
kinematics on the arm that reached it, the written designs loadable trees, the refused
combinations (paths, the evolutionary search) with their reasons."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml

from acdm.design.evaluate import build_robot
from acdm.design.evolve import EvolveSettings, run_evolution
from acdm.design.inventory import load_inventory
from acdm.design.runner import run_search
from acdm.design.space import count, from_key
from acdm.design.store import Store
from acdm.design.task import load_task
from acdm.errors import NotSupportedError
from tests.cli.conftest import run_cli

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
INVENTORY = EXAMPLES / "design-tree-inventory.yaml"
TASK = EXAMPLES / "design-tree-task.yaml"


@pytest.fixture(scope="module")
def search(tmp_path_factory: pytest.TempPathFactory) -> Path:
    db = tmp_path_factory.mktemp("trees") / "trees.db"
    inv, task = load_inventory(INVENTORY), load_task(TASK)
    summary = run_search(inv, task, db, single_process=True)
    assert (summary.space.raw, summary.space.enumerated) == (count(inv, prune=False),
                                                             count(inv))
    assert summary.space.raw > summary.space.enumerated > (summary.space.distinct or 0) > 0
    assert summary.stored == summary.space.distinct
    return db


def test_feasible_trees_reach_every_target_with_an_arm(search: Path) -> None:
    inv, task = load_inventory(INVENTORY), load_task(TASK)
    with Store(search, readonly=True) as store:
        results = store.results()
    feasible = [e for e in results if e.feasible]
    assert feasible and len(feasible) < len(results)
    both = 0
    for e in feasible:
        robot = build_robot(inv, from_key(e.key))
        assert len(robot.end_effectors) == 2
        used = []
        for target, q in zip(task.targets, e.solutions, strict=True):
            errors = {arm: float(np.linalg.norm(robot.fkine(np.array(q), arm)[:3, 3]
                                                - target.pose[:3, 3]))
                      for arm in robot.end_effectors}
            arm = min(errors, key=errors.__getitem__)
            assert errors[arm] <= target.tol_position
            used.append(arm)
        both += len(set(used)) == 2
    assert both > 0  # one arm for each side


def test_written_designs_are_trees(search: Path, tmp_path: Path) -> None:
    r = run_cli("design", "show", str(search), "--robots", str(tmp_path / "best"),
                "--best", "1")
    assert r.code == 0, r.err
    path = tmp_path / "best" / "design-01.yaml"
    data = yaml.safe_load(path.read_text())
    assert "+" in data["expression"] and len(data["attach"]) == 2
    model = run_cli("model", str(path))
    assert model.code == 0, model.err


def test_paths_are_refused_for_trees(tmp_path: Path) -> None:
    inv = load_inventory(INVENTORY)
    data = yaml.safe_load(TASK.read_text())
    task = load_task({**data, "paths": [{"through": ["right", "left"], "duration": 2}]})
    with pytest.raises(NotSupportedError, match="serial chains only"):
        run_search(inv, task, tmp_path / "a.db", single_process=True)


def test_evolution_over_trees_finds_the_front(tmp_path: Path, search: Path) -> None:
    """The evolutionary search on the tree example (163 distinct trees, 2 feasible,
    both on the front) with a third of the evaluations: every tree it evaluates is an
    enumerated one (by the exhaustive census), as feasible and as heavy as that
    mechanism's exhaustive record, and the whole front is found for at least 5 of 6
    seeds (in the run that fixed this test: seeds 1-5; seed 0 found none in 54)."""
    with Store(search, readonly=True) as s:
        records = {e.key: e for e in s.results()}
        signature = {key: sig for _, key, sig in s.census_rows()}
    exhaustive = {signature[k]: e for k, e in records.items()}
    front = {sig for sig, e in exhaustive.items() if e.feasible}
    inv, task = load_inventory(INVENTORY), load_task(TASK)
    budget = len(exhaustive) // 3
    found_all = 0
    for seed in range(6):
        db = tmp_path / f"evolve-{seed}.db"
        run_evolution(inv, task, db, EvolveSettings(population=10, generations=40,
                                                    evaluations=budget, seed=seed),
                      single_process=True)
        with Store(db, readonly=True) as s:
            found = s.results()
        assert len(found) <= budget
        sigs = set()
        for e in found:
            same = exhaustive[signature[e.key]]
            assert (e.feasible, e.mass, e.dof) == (same.feasible, same.mass, same.dof), e.key
            sigs.add(signature[e.key])
        assert len(sigs) == len(found)
        found_all += front <= sigs
    assert found_all >= 5
