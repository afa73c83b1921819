"""acdm's solver (acdm.tasks.solve) on the vendored sample tasks with the IMPROV arm:
each task the arm can do is solved, and the file written for it is a valid solution by
acdm's judge and follows the 2022 solution schema; a task the arm cannot do gets a
reason naming a goal; what no acdm solver can honour is refused with the key path.

Each task is solved once per test session (tests.tasks.conftest.solved)."""

from __future__ import annotations

import json
import math
import re
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from acdm.errors import TaskFileError
from acdm.tasks import model as m
from acdm.tasks.judge import judge
from acdm.tasks.reader import read_task
from acdm.tasks.solution import Assembly, Solution, read_solution, write_solution
from acdm.tasks.solve import check_supported, solve
from tests.tasks.conftest import ARM, DATA, robot_for, solved, verdicts

#: The sample tasks the arm can do (simple/PTP_1 it cannot: see below).
SOLVABLE = ("simple/Empty", "simple/PTP_3", "simple/traj_1", "acdm/base", "acdm/floor",
            "acdm/goals", "acdm/obstacle", "acdm/speed")
SCHEMATA = DATA / "schemata"


@pytest.fixture(scope="module", params=SOLVABLE)
def written(request: pytest.FixtureRequest, tmp_path_factory: pytest.TempPathFactory
            ) -> tuple[m.Task, Solution, Path]:
    """(task, the solver's solution, the file it is written to)."""
    name: str = request.param
    attempt = solved(name)
    assert attempt.solution is not None, f"{name}: {attempt.reason}"
    assert attempt.verdict is not None and attempt.verdict.valid and not attempt.reason
    path = tmp_path_factory.mktemp("solved") / f"{name.replace('/', '_')}.json"
    write_solution(attempt.solution, path)
    return read_task(DATA / f"{name}.json"), attempt.solution, path


def test_the_written_solution_is_valid(written: tuple[m.Task, Solution, Path]) -> None:
    task, solution, path = written
    back = read_solution(path)
    assert back.task_id == task.id and back.assembly == Assembly("IMPROV", ARM)
    verdict = judge(task, back, robot_for(ARM))
    assert verdict.valid, verdict.failures
    assert back.cost is not None and solution.cost is not None
    assert math.isclose(verdict.cost, back.cost, rel_tol=1e-12, abs_tol=1e-12)
    assert back.cost == solution.cost


def _schema_validator() -> Any:
    """The 2022 solution schema with the two deviations Timor 1.1.1's own files make
    (string task IDs, as the 2022 tasks have; module sets outside its 2020 list, such
    as IMPROV): tests/data/cobra/solutions/ (Timor's writing) break it only there."""
    import jsonschema  # a test extra
    from referencing import Registry, Resource

    schema = json.loads((SCHEMATA / "SolutionSchema.json").read_text(encoding="utf-8"))
    pose = json.loads((SCHEMATA / "PoseSchema.json").read_text(encoding="utf-8"))
    schema["properties"]["taskID"] = {"type": ["string", "number"]}
    schema["properties"]["moduleSet"] = {"type": "string", "minLength": 1}
    registry = Registry().with_resource(pose["$id"], Resource.from_contents(pose))
    return jsonschema.Draft202012Validator(schema, registry=registry)


def test_the_relaxed_schema_still_checks() -> None:
    validator = _schema_validator()
    timor_wrote = json.loads((DATA / "solutions" / "ptp3_valid.json").read_text())
    assert not list(validator.iter_errors(timor_wrote))
    for key in ("trajectory", "basePose", "cost"):
        broken = {k: v for k, v in timor_wrote.items() if k != key}
        assert list(validator.iter_errors(broken)), key
    broken = {**timor_wrote, "basePose": [[[1.0, 0.0, 0.0]]]}
    assert list(validator.iter_errors(broken))


def test_the_written_solution_follows_the_schema(written: tuple[m.Task, Solution, Path]
                                                 ) -> None:
    data = json.loads(written[2].read_text(encoding="utf-8"))
    errors = [f"{list(e.absolute_path)}: {e.message}"
              for e in _schema_validator().iter_errors(data)]
    assert not errors


def test_every_goal_is_claimed_at_a_sample_time(written: tuple[m.Task, Solution, Path]
                                                ) -> None:
    task, _, path = written
    trajectory = read_solution(path).trajectory
    claimed = dict(trajectory.goal2time)
    assert set(claimed) == {g.id for g in task.goals}
    t = np.array(trajectory.t)
    for goal, at in claimed.items():
        assert np.any(t == at), f"goal {goal} at {at} is not a sample time"


def test_the_motion_stays_within_the_joint_limits(written: tuple[m.Task, Solution, Path]
                                                  ) -> None:
    _, _, path = written
    robot = robot_for(ARM)
    _, q, dq, _ = read_solution(path).trajectory.arrays()
    lo, hi = (np.asarray(v, dtype=np.float64) for v in robot.qlim)
    assert np.all(q >= lo) and np.all(q <= hi)
    speed = np.array([limit.max_speed for limit in robot.limits])
    assert np.all(np.abs(dq) <= speed)


def test_a_task_the_arm_cannot_do_has_a_reason_naming_a_goal() -> None:
    attempt = solved("simple/PTP_1")
    assert attempt.solution is None and attempt.bases >= 1
    goals = {g.id for g in read_task(DATA / "simple" / "PTP_1.json").goals}
    named = set(re.findall(r"\bgoal (\S+?):", attempt.reason))
    assert named and named <= goals, attempt.reason


def _speed_task(tmp_path: Path, edit: Any) -> m.Task:
    data = json.loads((DATA / "acdm" / "speed.json").read_text(encoding="utf-8"))
    edit(data)
    path = tmp_path / "task.json"
    path.write_text(json.dumps(data), encoding="utf-8")
    return read_task(path)


def _lowest_speed(key: str) -> Any:
    def edit(data: dict[str, Any]) -> None:
        data["constraints"][1][key] = 0.05
    return edit


def _goal_speed(data: dict[str, Any]) -> None:
    data["goals"][0]["constraints"] = [{"type": "endEffector", "v_min": 0.01}]


@pytest.mark.parametrize(("edit", "key_path"), [
    (_lowest_speed("v_min"), ("constraints", 1, "v_min")),
    (_lowest_speed("o_min"), ("constraints", 1, "o_min")),
    (_goal_speed, ("goals", 0, "constraints", 0, "v_min")),
])
def test_a_lowest_end_effector_speed_is_refused(tmp_path: Path, edit: Any,
                                                key_path: tuple[Any, ...]) -> None:
    task = _speed_task(tmp_path, edit)
    with pytest.raises(TaskFileError) as info:
        check_supported(task)
    assert info.value.key_path == key_path
    with pytest.raises(TaskFileError):  # before any work
        solve(task, robot_for(ARM), Assembly("IMPROV", ARM), bases=0)


def test_a_lowest_speed_of_zero_is_supported(tmp_path: Path) -> None:
    check_supported(_speed_task(tmp_path, lambda d: d["constraints"][1].update(v_min=0.0)))
    check_supported(read_task(DATA / "acdm" / "speed.json"))



# -- Timor's verdict on the solver's files (tools/make_acdm_solutions.py) ---------------

def _solver_files() -> list[Path]:
    """The solver's frozen files (tools/make_acdm_solutions.py), each judged by Timor in
    verdicts.json (tools/make_cobra_verdicts.py)."""
    return sorted((DATA / "acdm-written").glob("solve_*.json"))


def test_every_solvable_task_has_a_frozen_solver_file() -> None:
    tasks = {read_solution(p).task_id for p in _solver_files()}
    assert tasks == set(SOLVABLE)


@pytest.mark.parametrize("path", _solver_files(), ids=lambda p: p.stem)
def test_timor_judged_the_solver_file_valid_and_acdm_agrees(path: Path) -> None:
    name = path.relative_to(DATA).as_posix()
    case = next(c for c in verdicts() if c["solution"] == name)
    assert case["valid"] is True and not case["failed_goals"]
    solution = read_solution(path)
    assert case["task"] == f"{solution.task_id}.json"
    verdict = judge(read_task(DATA / case["task"]), solution, robot_for(ARM))
    assert verdict.valid, verdict.failures
    assert solution.cost is not None
    assert math.isclose(verdict.cost, case["cost"], rel_tol=1e-9, abs_tol=1e-12)
    assert math.isclose(solution.cost, case["cost"], rel_tol=1e-9, abs_tol=1e-12)
