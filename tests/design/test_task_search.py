"""Design for a CoBRA task (issue #26, item 3): candidates as CoBRA assemblies, the
screen and the solve phases, the ranking by the task's cost, the command line."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from acdm.design.build import build_robot as build_candidate
from acdm.design.inventory import Inventory, load_inventory
from acdm.design.task_search import _candidates, _module_set, assembly_of, search_task
from acdm.errors import NotSupportedError, TaskFileError
from acdm.tasks import build_robot, judge, read_solution, read_task
from acdm.tasks.assembly import assembly_expression
from tests.cli.conftest import run_cli
from tests.sets import IMPROV_DIR

ROOT = Path(__file__).resolve().parents[2]
IMPROV = IMPROV_DIR
TASKS = ROOT / "tests" / "data" / "cobra"

#: Three equal PowerBalls, two links in the gaps, two end effectors: 40 candidates.
SMALL = """name: small
units: {length: m}
catalogs: [{modules}]
count: 0
modules: {base: 1, PB21: 3, L1: 1, L2: 1, L11: 1, L3: 1}
base: base
dof: 6
module_count: 7
"""


@pytest.fixture(scope="module")
def small(tmp_path_factory: pytest.TempPathFactory) -> Inventory:
    folder = tmp_path_factory.mktemp("inventory")
    (folder / "small.yaml").write_text(SMALL.replace("{modules}", str(IMPROV / "modules.json")))
    return load_inventory(folder / "small.yaml", allow_paths=[str(IMPROV)])


def test_candidates_are_the_same_robots_as_cobra_assemblies(small: Inventory) -> None:
    modules = _module_set(small)
    candidates = list(_candidates(small, modules))
    # L1 and L2 in the four gaps (before each PowerBall, before the end effector):
    # 4 · 2 orders in one gap + 4 · 3 in two, and two end effectors
    assert len(candidates) == 40
    assert {c.types[-1] for c in candidates} == {"L11", "L3"}
    q = np.array([0.3, -0.5, 0.8, 0.2, -1.1, 0.6])
    for c in candidates:
        assembly = assembly_of(c, modules)
        assert assembly.module_set == "IMPROV"
        assert assembly.module_order[0] == "1" and assembly.module_order[-1] in ("101", "12")
        expression, bindings = assembly_expression(assembly, modules)
        assert expression.replace(" · ", " * ") == c.expression
        assert list(bindings.values()) == list(c.types)
        a = build_robot(assembly, modules)
        b = build_candidate(small, c)  # the design search's own robot, in metres
        assert np.allclose(a.fkine(q), b.fkine(q), rtol=0, atol=1e-12)


def test_the_search_solves_and_ranks_by_the_cost(small: Inventory) -> None:
    task = read_task(TASKS / "acdm" / "goals.json")
    result = search_task(small, task, cost_function="cyc", time_limit=300,
                         single_process=True)
    assert result.screened == 40 and result.complete
    assert 0 < result.reachable <= 40 and result.solved == result.reachable
    best = result.best
    assert best is not None and best.solution is not None
    valid = [f for f in result.found if f.solution is not None]
    costs = [f.cost for f in valid if f.cost is not None]
    assert len(costs) == len(valid)
    assert costs == sorted(costs)  # ranked by the cost, valid ones first
    assert all(f.solution is None for f in result.found[len(valid):])
    modules = _module_set(small)
    for f in valid:  # every solution is valid by the judge, with the cost it states
        assert f.solution is not None
        verdict = judge(task, f.solution, build_robot(f.solution.assembly, modules))
        assert verdict.valid and verdict.cost == f.cost


def test_trees_and_unknown_costs_are_refused(small: Inventory) -> None:
    import dataclasses

    task = read_task(TASKS / "simple" / "Empty.json")
    with pytest.raises(NotSupportedError, match="serial chains"):
        search_task(dataclasses.replace(small, arms=2), task, single_process=True)
    with pytest.raises(TaskFileError, match="cost"):
        search_task(small, task, cost_function="speed", single_process=True)


def test_the_command_writes_a_solution_the_checker_accepts(
        small: Inventory, tmp_path: Path) -> None:
    inventory = Path(small.path)
    task = TASKS / "acdm" / "base.json"
    out = tmp_path / "solution.json"
    run = run_cli("design", str(inventory), str(task), "--solution", str(out),
                  "--allow-path", str(IMPROV), "--single-process", "--time-limit", "120",
                  "--format", "json")
    assert run.code == 0, run.err
    report = json.loads(run.out)
    assert report["solution"] == str(out) and report["results"][0]["valid"]
    solution = read_solution(out)
    assert solution.task_id == read_task(task).id
    assert solution.cost == report["results"][0]["cost"]
    checked = run_cli("check", str(task), "--solution", str(out), "--modules",
                      str(IMPROV / "modules.json"))
    assert checked.code == 0 and "valid" in checked.out


def test_the_command_refuses_mixed_forms(small: Inventory, tmp_path: Path) -> None:
    inventory = Path(small.path)
    task = TASKS / "acdm" / "base.json"
    run = run_cli("design", str(inventory), str(task), "-o", str(tmp_path / "r.db"),
                  "--allow-path", str(IMPROV))
    assert run.code == 2 and "--solution" in run.err
    yaml_task = ROOT / "examples" / "design-improv-task.yaml"
    run = run_cli("design", str(inventory), str(yaml_task), "--solution", "x.json",
                  "-o", str(tmp_path / "r.db"))
    assert run.code == 2 and "CoBRA task" in run.err


def test_dask_finds_what_one_process_finds(small: Inventory) -> None:
    task = read_task(TASKS / "acdm" / "obstacle.json")
    here = search_task(small, task, single_process=True)
    there = search_task(small, task, workers=2)
    assert there.workers == 2
    assert [(f.candidate.index, f.cost) for f in there.found] == [
        (f.candidate.index, f.cost) for f in here.found]


def test_the_example_solution_is_valid_with_the_cost_the_readme_states() -> None:
    task = read_task(ROOT / "examples" / "cobra" / "simple" / "PTP_3.json")
    solution = read_solution(ROOT / "examples" / "cobra" / "ptp3-solution.json")
    robot = build_robot(solution.assembly, _module_set(load_inventory(
        ROOT / "examples" / "improv-6dof-inventory.yaml")))
    verdict = judge(task, solution, robot)
    assert verdict.valid and verdict.cost == solution.cost
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    assert f"in **{verdict.cost:.2f} s**" in readme
    names = " · ".join(robot.description.instances[i].module_type.name  # type: ignore[union-attr]
                       for i in range(len(solution.assembly.module_order)))
    assert f"`{names}`" in readme


def test_a_space_of_millions_is_screened_until_the_time_limit(tmp_path: Path) -> None:
    import time

    whole = tmp_path / "whole.yaml"  # every IMPROV module once: 144 million chains
    whole.write_text(f"name: whole\nunits: {{length: m}}\ncatalogs: [{IMPROV / 'modules.json'}]\n"
                     "count: 1\nmodules: {L5: 0}\nbase: base\ndof: 6\n")
    inventory = load_inventory(whole, allow_paths=[str(IMPROV)])
    t0 = time.monotonic()
    result = search_task(inventory, read_task(TASKS / "acdm" / "base.json"),
                         time_limit=4.0, single_process=True)
    assert time.monotonic() - t0 < 60  # streamed: nothing lists the space first
    assert not result.complete and 0 < result.screened < 10_000


def test_an_inventory_of_acdm_catalogs_is_refused_for_a_cobra_task(tmp_path: Path) -> None:
    catalog = ROOT / "examples" / "catalog-user.yaml"
    inventory = tmp_path / "inventory.yaml"
    inventory.write_text(f"name: t\ncatalogs: [{catalog}]\ncount: 1\ndof: 2\n")
    run = run_cli("design", str(inventory), str(TASKS / "simple" / "Empty.json"),
                  "--solution", str(tmp_path / "s.json"), "--single-process",
                  "--allow-path", str(catalog.parent))
    assert run.code == 2
    assert "not a CoBRA module database" in run.err and "Traceback" not in run.err
    assert not (tmp_path / "s.json").exists()
