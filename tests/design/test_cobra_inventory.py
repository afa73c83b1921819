"""Design search over CoBRA module databases (issue #26): names with spaces end to end,
multi-joint PowerBalls as one term, joins enumerated only where connectors fit (against
brute force), unknown rated torques skipped and reported, margins on them refused."""

from __future__ import annotations

import dataclasses
import json
import shutil
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st

from acdm.design.enumerate import (
    candidate_dof,
    candidate_from_key,
    count_space,
    enumerate_candidates,
)
from acdm.design.evaluate import build_robot
from acdm.design.genome import cross, is_valid, mutate, random_candidate
from acdm.design.inventory import Inventory, load_inventory
from acdm.design.keys import bound_text, split_key
from acdm.design.report import write_robots
from acdm.design.runner import run_search
from acdm.design.signature import mechanism_signature
from acdm.design.space import from_key
from acdm.design.store import Store
from acdm.design.task import load_task
from acdm.errors import FileError
from acdm.io.robot_file import load_description
from tests.cli.conftest import run_cli
from tests.sets import SETS

ROOT = Path(__file__).resolve().parents[2]
MODULES = SETS
IMPROV = str(MODULES / "improv" / "modules.json")
PRIMITIVES = str(MODULES / "geometric-primitives" / "modules.json")

#: A tiny search of the primitive modules (every name but Base has a space).
PRIM_INVENTORY: dict[str, Any] = {
    "name": "primitives", "catalogs": ["modules/geometric-primitives/modules.json"],
    "modules": {"Base": 1, "Revolute Joint": 2, "L shaped link 0.1-0.08-30": 1,
                "I shaped link 0.08-0.08-15": 1},
    "base": "Base", "dof": 2, "module_count": {"min": 4, "max": 4}}
PRIM_TASK: dict[str, Any] = {
    "name": "one point", "targets": [{"xyz": [45, -275.4, 120.5]}], "tolerance": {"position": 1},
    "payload": {"mass": 0.1}, "objectives": ["modules", "mass", "manipulability"],
    "ik": {"restarts": 6, "attempts": 1}}

#: A small IMPROV search: base, two PowerBalls, a link between, a link at the tool.
IMPROV_INVENTORY: dict[str, Any] = {
    "name": "improv small", "catalogs": ["modules/improv/modules.json"], "count": 0,
    "modules": {"base": 1, "PB21": 1, "PB23": 1, "L1": 1, "L2": 1, "L11": 1},
    "base": "base", "dof": 4, "module_count": 5}


def _files(folder: Path, inventory: dict[str, Any], task: dict[str, Any]) -> tuple[Path, Path]:
    shutil.copytree(MODULES, folder / "modules", dirs_exist_ok=True)
    inv, tsk = folder / "inv.yaml", folder / "task.yaml"
    inv.write_text(yaml.safe_dump(inventory, sort_keys=False), "utf-8")
    tsk.write_text(yaml.safe_dump(task, sort_keys=False), "utf-8")
    return inv, tsk


@given(st.lists(st.text(min_size=1, max_size=12), min_size=1, max_size=4))
@settings(max_examples=200, deadline=None)
def test_keys_round_trip_any_type_name(types: list[str]) -> None:
    names = tuple(f"L{i + 1}" for i in range(len(types)))
    key = f"{' * '.join(f'{n}_1' for n in names)} | {bound_text(names, types)}"
    assert split_key(key)[0] == " * ".join(f"{n}_1" for n in names)
    _, bound, tail = split_key(key)
    assert bound == tuple(zip(names, types, strict=True)) and tail == ""
    c = candidate_from_key(key, 3)
    assert c.types == tuple(types) and c.key == key and c.surfaces == (1,) * len(types)


def test_plain_keys_are_unchanged() -> None:
    assert bound_text(("R1", "L2"), ("Type1", "Link100")) == "R1=Type1 L2=Link100"


def test_names_with_spaces_end_to_end(tmp_path: Path) -> None:
    inv_file, task_file = _files(tmp_path, PRIM_INVENTORY, PRIM_TASK)
    inv, task = load_inventory(inv_file), load_task(task_file)
    db = tmp_path / "r.db"
    summary = run_search(inv, task, db, single_process=True)
    assert summary.stored == summary.space.distinct and summary.feasible > 0
    with Store(db, readonly=True) as store:
        results = store.results()
    assert any('"Revolute Joint"' in e.key for e in results)
    for e in results:
        assert from_key(e.key).types == e.types  # the stored keys read back
    from acdm.design.pareto import rank

    ranked = rank([e for e in results if e.feasible], ["modules", "mass", "manipulability"])
    written = write_robots(ranked, tmp_path / "best", 2, {"length_unit": "mm", "catalogs": [
        str(tmp_path / "modules/geometric-primitives/modules.json")]}, ["modules"])
    robot = load_description(written[0], allow_paths=(str(tmp_path),))
    assert "Revolute Joint" in {i.module_type.name for i in robot.instances
                                if getattr(i, "module_type", None) is not None}
    r = run_cli("design", "show", str(db), "--top", "3")
    assert r.code == 0 and "R2=Revolute Joint" in r.out, r.err


def _improv(tmp_path: Path) -> tuple[Inventory, Path]:
    inv_file, task_file = _files(tmp_path, IMPROV_INVENTORY, json.loads(
        json.dumps(yaml.safe_load((ROOT / "examples/design-improv-task.yaml").read_text()))))
    return load_inventory(inv_file), task_file


def test_improv_powerballs_are_one_term_and_feasible_designs_are_found(tmp_path: Path) -> None:
    inv, task_file = _improv(tmp_path)
    assert {s.type: (s.kind, s.dof) for s in inv.stock if s.count} == {
        "base": ("L", 0), "PB21": ("N", 2), "PB23": ("N", 2), "L1": ("L", 0),
        "L2": ("L", 0), "L11": ("L", 0)}
    cands = list(enumerate_candidates(inv))
    assert cands and all(candidate_dof(inv, c) == 4 for c in cands)
    assert all(c.expression.count("N") == 2 for c in cands)
    db = tmp_path / "r.db"
    summary = run_search(inv, load_task(task_file), db, single_process=True)
    assert summary.feasible > 0
    with Store(db, readonly=True) as store:
        feasible = store.results(feasible=True)
        assert "torque check skipped for the joints of 'PB21', 'PB23'" in (
            store.meta("skipped") or "")
    assert all(e.dof == 4 and len(e.solutions[0]) == 4 for e in feasible)
    assert all(e.torque_margin is None for e in feasible)  # no rated torque known
    r = run_cli("design", "show", str(db))
    assert r.code == 0 and "skipped: torque check skipped" in r.out


def test_census_of_powerballs_merges_only_equal_mechanisms(tmp_path: Path) -> None:
    inv = load_inventory({"catalogs": [IMPROV], "modules": {
        "base": 1, "PB21": 1, "PB22": 1, "PB23": 1, "L1": 1, "L11": 1}, "base": "base",
        "dof": 4, "module_count": 5})
    rng = np.random.default_rng(1)
    by_sig: dict[str, list[Any]] = {}
    for c in enumerate_candidates(inv):
        robot = build_robot(inv, c)
        by_sig.setdefault(mechanism_signature(robot), []).append(robot)
    merged = [group for group in by_sig.values() if len(group) > 1]
    assert merged  # PB21 and PB22 are twins
    for group in merged:
        q = rng.uniform(-1.5, 1.5, (5, 4))
        for robot in group[1:]:
            np.testing.assert_allclose(robot.fkine(q), group[0].fkine(q), atol=1e-9)


def test_margin_on_unknown_rating_is_refused_before_any_work(tmp_path: Path) -> None:
    inv_file, task_file = _files(tmp_path, PRIM_INVENTORY, {**PRIM_TASK, "torque_margin": 0.2})
    db = tmp_path / "r.db"
    with pytest.raises(FileError, match="rated torque of 'Revolute Joint' is unknown"):
        run_search(load_inventory(inv_file), load_task(task_file), db, single_process=True)
    assert not db.exists()
    r = run_cli("design", str(inv_file), str(task_file), "-o", str(db), "--single-process",
                "--no-progress")
    assert r.code == 2 and "torque_margin" in r.err and "torque_margin: 0" in r.err
    assert "design space" not in r.err and not db.exists()
    task_file.write_text(yaml.safe_dump({**PRIM_TASK, "objectives": ["modules",
                                                                      "torque_margin"]}))
    r = run_cli("design", str(inv_file), str(task_file), "-o", str(db), "--single-process")
    assert r.code == 2 and "objective 'torque_margin'" in r.err and not db.exists()


def _unpruned(inv: Inventory) -> Inventory:
    """The same inventory without connector data: every join allowed."""
    return dataclasses.replace(inv, stock=tuple(
        dataclasses.replace(s, mount=None, outputs=()) for s in inv.stock))


def _fit(inv: Inventory, key: str) -> bool:
    """The join rule of the robot files, written out here: every join's connectors."""
    c = candidate_from_key(key)
    stock = [inv.stock[inv.index(t)] for t in c.types]
    for a, code, b in zip(stock, c.surfaces, stock[1:], strict=False):
        out, mount = a.output(code), b.mount
        if out is not None and mount is not None and not out.joins(mount):
            return False
    return True


IMPROV_TYPES = ["base", "L1", "L2", "L4", "L8", "L11", "L3", "PB21", "PB23"]
PRIM_TYPES = ["Base", "Revolute Joint", "Prismatic Joint", "Demo EEF",
              "I shaped link 0.08-0.08-15", "L shaped link 0.1-0.08-15"]


@given(st.sampled_from(["improv", "primitives"]), st.data())
@settings(max_examples=12, deadline=None)
def test_pruned_enumeration_equals_brute_force_filtered_by_the_fit_rule(
        which: str, data: st.DataObject) -> None:
    path, names = (IMPROV, IMPROV_TYPES) if which == "improv" else (PRIMITIVES, PRIM_TYPES)
    counts = {n: data.draw(st.integers(0, 2), label=n) for n in names}
    joints = sum(v * (2 if n.startswith("PB") else 1) for n, v in counts.items()
                 if n.startswith(("PB", "Revolute", "Prismatic")))
    if joints == 0:
        return
    top = data.draw(st.integers(1, 4), label="module_count max")
    inv = load_inventory({"catalogs": [path], "modules": counts, "dof": {"min": 1,
                          "max": joints}, "module_count": {"min": 1, "max": top}})
    pruned = [c.key for c in enumerate_candidates(inv)]
    brute = [k for k in (c.key for c in enumerate_candidates(_unpruned(inv))) if _fit(inv, k)]
    assert pruned == brute and count_space(inv) == len(pruned)
    assert count_space(inv, prune=False) == len(
        [c for c in enumerate_candidates(inv, prune=False)])


def test_genome_keeps_to_fitting_joins_and_counts_powerball_joints(tmp_path: Path) -> None:
    inv = load_inventory({"catalogs": [IMPROV], "count": 1, "modules": {"L5": 0},
                          "base": "base", "dof": {"min": 4, "max": 6},
                          "module_count": {"min": 4, "max": 7}})
    rng = np.random.default_rng(0)
    keys = {c.key for c in enumerate_candidates(inv)} if count_space(inv) < 50_000 else None
    c = random_candidate(inv, rng)
    for _ in range(60):
        d = mutate(inv, c, rng) if rng.random() < 0.7 else cross(inv, c, random_candidate(
            inv, rng), rng)
        assert is_valid(inv, d) and _fit(inv, d.key)
        assert inv.dof[0] <= candidate_dof(inv, d) <= inv.dof[1]
        if keys is not None:
            assert d.key in keys
        c = d


def test_count_lists_every_database_type() -> None:
    inv = load_inventory({"catalogs": [IMPROV], "count": 2, "modules": {"L5": 0, "PB21": 1},
                          "dof": 4, "module_count": 3})
    names = [s.type for s in inv.stock]
    assert "Type1" not in names and "PB24" in names and len(names) == 16
    assert {s.type: s.count for s in inv.stock}["PB21"] == 1
    with pytest.raises(FileError, match="names none"):
        load_inventory({"count": 1, "dof": 1})


def test_evolutionary_search_over_powerballs(tmp_path: Path) -> None:
    from acdm.design.evolve import EvolveSettings, run_evolution

    inv, task_file = _improv(tmp_path)
    task = load_task(task_file)
    run_search(inv, task, tmp_path / "all.db", single_process=True)
    with Store(tmp_path / "all.db", readonly=True) as store:
        exhaustive = {e.key: e.stage for e in store.results()}
    db = tmp_path / "evolve.db"
    summary = run_evolution(inv, task, db, EvolveSettings(
        population=8, generations=10, evaluations=40, seed=0), single_process=True)
    with Store(db, readonly=True) as store:
        results = store.results()
    keys = {c.key for c in enumerate_candidates(inv)}
    assert results and all(e.key in keys and e.dof == 4 for e in results)
    assert all(exhaustive[e.key] == e.stage for e in results if e.key in exhaustive)
    assert summary.feasible > 0


def test_check_reads_an_inventory_of_count_only(tmp_path: Path) -> None:
    inv, _ = _files(tmp_path, {"catalogs": ["modules/improv/modules.json"], "count": 1,
                               "dof": 2, "module_count": 2}, PRIM_TASK)
    r = run_cli("check", str(inv))
    assert r.code == 0 and "ok: design inventory" in r.out and "1× PB21" in r.out, r.err


def test_a_module_with_inconsistent_data_is_used_with_a_warning() -> None:
    """IMPROV's L5 (an inertia breaking the triangle inequality) is the vendor's data:
    in an inventory it is used as given with a ModuleDataWarning, as in a robot file;
    with such warnings as errors (--strict) the inventory is refused at its key."""
    import warnings

    from acdm.errors import FileError, ModuleDataWarning

    spec = {"catalogs": [IMPROV], "count": 1, "base": "base", "dof": {"min": 4, "max": 6},
            "module_count": {"min": 4, "max": 7}}
    with pytest.warns(ModuleDataWarning, match=r"'L5' has physically inconsistent data"):
        inv = load_inventory(spec)
    assert "L5" in {s.type for s in inv.stock}
    with warnings.catch_warnings():
        warnings.simplefilter("error", ModuleDataWarning)
        with pytest.raises(FileError, match="--strict") as info:
            load_inventory(spec)
    assert info.value.key_path == ("modules", "L5")
