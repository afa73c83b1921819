"""Any change to a task or solution file gives a task or a TaskFileError — never another
exception (hypothesis mutates the sample files' values and keys)."""

from __future__ import annotations

import copy
import json
from typing import Any

from hypothesis import given, settings
from hypothesis import strategies as st

from acdm.errors import TaskFileError
from acdm.tasks.model import Task
from acdm.tasks.reader import read_task
from acdm.tasks.solution import Solution, read_solution
from tests.tasks.conftest import DATA

values = st.one_of(st.none(), st.booleans(), st.integers(-5, 5), st.floats(-1e3, 1e3),
                   st.text(max_size=6), st.lists(st.integers(-2, 2), max_size=4),
                   st.dictionaries(st.text(max_size=4), st.integers(), max_size=2),
                   st.sampled_from(["pick", "joint", "r_sph", "phi", "world", "table"]))


def _paths(node: Any, at: tuple[Any, ...] = ()) -> list[tuple[Any, ...]]:
    out = [at]
    if isinstance(node, dict):
        for k, v in node.items():
            out += _paths(v, (*at, k))
    elif isinstance(node, list):
        for i, v in enumerate(node[:3]):
            out += _paths(v, (*at, i))
    return out


def _mutate(data: Any, path: tuple[Any, ...], value: Any, drop: bool) -> Any:
    data = copy.deepcopy(data)
    if not path:
        return value
    parent = data
    for key in path[:-1]:
        parent = parent[key]
    if drop and isinstance(parent, dict):
        del parent[path[-1]]
    else:
        parent[path[-1]] = value
    return data


TASKS = [json.loads((DATA / name).read_text())
         for name in ("acdm/goals.json", "acdm/obstacle.json", "acdm/speed.json")]
TASK_PATHS = [(i, p) for i, task in enumerate(TASKS) for p in _paths(task)]
SOLUTION = json.loads((DATA / "solutions" / "base_valid.json").read_text())
SOLUTION["trajectory"] = {k: v[:3] if isinstance(v, list) else v
                          for k, v in SOLUTION["trajectory"].items()}
SOLUTION["trajectory"]["goal2time"] = {"1": 0.0}
SOLUTION_PATHS = _paths(SOLUTION)


@settings(max_examples=150)
@given(st.sampled_from(TASK_PATHS), values, st.booleans())
def test_a_mutated_task(where: tuple[int, tuple[Any, ...]], value: Any, drop: bool) -> None:
    data = _mutate(TASKS[where[0]], where[1], value, drop)
    try:
        task = read_task(data if isinstance(data, dict) else {"header": data})
    except TaskFileError as exc:
        assert exc.message and exc.path == "<mapping>"
    else:
        assert isinstance(task, Task) and task.id


@settings(max_examples=100)
@given(st.sampled_from(SOLUTION_PATHS), values, st.booleans())
def test_a_mutated_solution(path: tuple[Any, ...], value: Any, drop: bool) -> None:
    data = _mutate(SOLUTION, path, value, drop)
    try:
        solution = read_solution(data if isinstance(data, dict) else {"taskID": data})
    except TaskFileError as exc:
        assert exc.message and exc.path == "<mapping>"
    else:
        assert isinstance(solution, Solution) and solution.trajectory.t
