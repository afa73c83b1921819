"""The design objective ``changes``: the cost of the build plan from the robot assembled
now (``task.current``) to each feasible candidate."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

import acdm
from acdm.design.evaluate import build_robot
from acdm.design.pareto import rank
from acdm.design.report import ranked_table
from acdm.design.runner import run_search
from acdm.design.store import Store
from acdm.design.task import load_task
from acdm.errors import FileError
from tests.design.helpers import SEARCH_TASK, search_problem

CURRENT = {"name": "bench", "expression": "R1_2 * L2_1 * R3_2 * R4",
           "modules": {"R1": {"type": "Type3"}, "L2": {"type": "Link100"},
                       "R3": {"type": "Type2"}, "R4": {"type": "Type3"}}}


@pytest.fixture(scope="module")
def searched(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, list[object]]:
    folder = tmp_path_factory.mktemp("changes")
    (folder / "bench.yaml").write_text(yaml.safe_dump(CURRENT), "utf-8")
    task_file = folder / "task.yaml"
    task_file.write_text(yaml.safe_dump({**SEARCH_TASK, "current": "bench.yaml",
                                         "objectives": ["changes", "modules"]}), "utf-8")
    inv, _ = search_problem()
    db = folder / "r.db"
    run_search(inv, load_task(task_file), db, single_process=True)
    with Store(db, readonly=True) as s:
        results = s.results()
    return task_file, results


def test_changes_is_the_plan_cost_from_the_current_robot(searched: tuple[Path, list]) -> None:
    _, results = searched
    inv, _ = search_problem()
    feasible = [e for e in results if e.feasible]
    assert feasible and all(e.changes is not None for e in feasible)
    assert all(e.changes is None for e in results if not e.feasible)
    from acdm.design.enumerate import candidate_from_key

    for e in feasible[:8]:
        robot = build_robot(inv, candidate_from_key(e.key, e.index))
        assert e.changes == acdm.reconfiguration(CURRENT, robot).cost


def test_the_quickest_to_build_ranks_first(searched: tuple[Path, list]) -> None:
    _, results = searched
    ranked = rank(results, ["changes", "modules"])
    best = ranked[0][1]
    assert best.changes == min(e.changes for e in results if e.feasible)
    assert "changes (min)" in ranked_table(ranked, ["changes", "modules"])


def test_changes_needs_a_current_robot(tmp_path: Path) -> None:
    with pytest.raises(FileError, match="'changes' needs the robot assembled now"):
        load_task({**SEARCH_TASK, "objectives": ["changes"]})
    with pytest.raises(FileError, match="does not exist"):
        load_task({**SEARCH_TASK, "current": str(tmp_path / "none.yaml")})


def test_a_file_without_the_changes_column_still_reads(tmp_path: Path) -> None:
    import sqlite3

    db = tmp_path / "old.db"
    with Store(db):
        pass
    conn = sqlite3.connect(db)
    conn.execute("ALTER TABLE results DROP COLUMN changes")
    conn.commit()
    conn.close()
    with Store(db, readonly=True) as s:
        assert s.results() == []
    with Store(db) as s:  # writing adds the column
        assert "changes" in {r[1] for r in s.conn.execute("PRAGMA table_info(results)")}
