"""CoBRA solutions: read as Timor writes them, written back unchanged; bad files refused
with the key path."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from acdm.errors import TaskFileError
from acdm.tasks.solution import (
    Assembly,
    Solution,
    Trajectory,
    read_solution,
    solution_data,
    write_solution,
)
from tests.tasks.conftest import DATA, verdicts


@pytest.mark.parametrize("name", ["goals_valid", "ptp3_machine_hit", "empty_dq"])
def test_written_solution_reads_back_equal_and_as_timor_wrote_it(tmp_path: Path,
                                                                 name: str) -> None:
    source = DATA / "solutions" / f"{name}.json"
    original = read_solution(source)
    path = tmp_path / f"{name}.json"
    write_solution(original, path)
    assert read_solution(path) == original
    # the same JSON data as Timor's own file (every key, every number)
    assert json.loads(path.read_text()) == json.loads(source.read_text())


def test_a_solver_solution_round_trips(tmp_path: Path) -> None:
    t = np.arange(5) * 0.1
    q = np.outer(t, np.ones(6))
    sol = Solution("acdm/goals", "cyc", Assembly("IMPROV", ("1", "21", "4", "22", "5", "23",
                                                            "101")),
                   tuple(tuple(r) for r in np.eye(4)), Trajectory.of(t, q, goal2time={"1": 0.2}),
                   cost=0.4)
    path = tmp_path / "s.json"
    write_solution(sol, path)
    back = read_solution(path)
    assert back.trajectory == sol.trajectory and back.assembly == sol.assembly
    assert back.cost == 0.4 and back.task_id == "acdm/goals"
    _tt, _qq, dq, ddq = back.trajectory.arrays()
    assert np.allclose(dq, 1.0) and np.allclose(ddq, 0.0)  # gradients, as Timor
    with pytest.raises(TaskFileError, match="judge it first"):
        solution_data(Solution(sol.task_id, "", sol.assembly, sol.base_pose, sol.trajectory))


@settings(max_examples=25)
@given(st.lists(st.floats(-3, 3, allow_nan=False), min_size=6, max_size=6),
       st.integers(1, 5))
def test_round_trip_property(tmp_path_factory: Any, row: list[float], n: int) -> None:
    t = np.arange(n) * 0.01
    q = np.tile(row, (n, 1))
    sol = Solution("x", "qDist_0.5", Assembly("IMPROV", ("1", "21")),
                   tuple(tuple(r) for r in np.eye(4)), Trajectory.of(t, q, q, q), cost=1.0)
    path = tmp_path_factory.mktemp("s") / "s.json"
    write_solution(sol, path)
    assert read_solution(path) == sol


def _data() -> dict[str, Any]:
    data: dict[str, Any] = json.loads((DATA / "solutions" / "base_valid.json").read_text())
    return data


@pytest.mark.parametrize(("edit", "key_path"), [
    (lambda d: d.pop("moduleOrder"), ("moduleOrder",)),
    (lambda d: d["basePose"].append(d["basePose"][0]), ("basePose",)),
    (lambda d: d["basePose"][0][0].__setitem__(0, 2.0), ("basePose", 0)),
    (lambda d: d["trajectory"]["q"].pop(), ("trajectory",)),
    (lambda d: d["trajectory"]["t"].__setitem__(3, 0.0), ("trajectory",)),
    (lambda d: d["trajectory"]["goal2time"].update({"1": 99.0}), ("trajectory",)),
    (lambda d: d.update(speed=3), ("speed",)),
    (lambda d: d.update(costFunction="cyc,speed"), ("costFunction",)),
    (lambda d: d.update(costFunction="cyc_fast"), ("costFunction",)),
])
def test_bad_solutions_are_refused(tmp_path: Path, edit: Any, key_path: tuple[Any, ...]
                                   ) -> None:
    data = _data()
    edit(data)
    path = tmp_path / "s.json"
    path.write_text(json.dumps(data, indent=1))
    with pytest.raises(TaskFileError) as info:
        read_solution(path)
    assert info.value.key_path == key_path, info.value


def test_every_frozen_solution_reads() -> None:
    for case in verdicts():
        sol = read_solution(DATA / case["solution"])
        assert sol.assembly.module_set == "IMPROV" and len(sol.trajectory.t) > 1


@pytest.mark.parametrize("name", ["ptp3_valid", "goals_valid"])
def test_timor_loads_what_acdm_writes(tmp_path: Path, name: str) -> None:
    """tests/data/cobra/acdm-written/ holds acdm's writing of solver-made solutions (no
    connections, default metadata); tools/make_cobra_verdicts.py has Timor load and
    judge them (their verdicts are in verdicts.json, checked by test_verdicts.py)."""
    from dataclasses import replace

    from acdm.tasks.solution import DEFAULT_META

    source = read_solution(DATA / "solutions" / f"{name}.json")
    solver_made = replace(source, meta=DEFAULT_META, assembly=replace(
        source.assembly, module_connection=None, base_connection=None))
    path = tmp_path / "s.json"
    write_solution(solver_made, path)
    frozen = DATA / "acdm-written" / f"{name}.json"
    assert path.read_text() == frozen.read_text()
    case = next(c for c in verdicts() if c["case"] == f"acdm_written_{name}")
    assert case["valid"] is True and case["solution"] == f"acdm-written/{name}.json"
