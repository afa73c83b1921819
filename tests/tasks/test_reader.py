"""Reading CoBRA tasks: every goal type, tolerance projection, obstacle geometry and
constraint; bad files refused with the key path and line, before any work."""

from __future__ import annotations

import copy
import json
import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from acdm.errors import TaskFileError
from acdm.tasks import model as m
from acdm.tasks.reader import read_task
from acdm.tasks.tolerance import PROJECTIONS
from tests.tasks.conftest import DATA


def test_the_sample_tasks() -> None:
    empty = read_task(DATA / "simple" / "Empty.json")
    assert empty.id == "simple/Empty" and empty.goals == ()
    assert empty.header.time_step == 0.01 and empty.header.gravity == (0.0, 0.0, -9.81)
    ptp1 = read_task(DATA / "simple" / "PTP_1.json")
    assert [type(g) for g in ptp1.goals] == [m.At, m.Reach]
    goal = ptp1.goals[0]
    assert isinstance(goal, m.At)
    assert [(p.name, p.lower, p.upper) for p in goal.pose.projections] == [
        ("r_sph", 0.0, 0.01), ("Theta_R", 0.0, 0.1)]
    assert goal.pose.nominal[0][3] == 1.0 and goal.pose.nominal[2][3] == 3.0
    assert ptp1.constraints == (m.JointLimits(("q", "dq", "tau")), m.SelfCollisionFree(),
                                m.AllGoalsFulfilled(), ptp1.constraints[3])
    base = ptp1.base_placement()
    assert base is not None and base.pose.projections == ()  # no tolerance: any base
    ptp3 = read_task(DATA / "simple" / "PTP_3.json")
    (cnc,) = ptp3.obstacles
    assert cnc.id == "1001" and cnc.collision[0].kind == "mesh"
    assert Path(str(cnc.collision[0].mesh)).name == "QUASER_MV205_v3_compressed.stl"
    assert cnc.collision[0].size == (0.001, 0.001, 0.001)
    assert m.GoalOrder(("1", "2")) in ptp3.constraints
    assert m.CollisionFree() in ptp3.constraints
    traj = read_task(DATA / "simple" / "traj_1.json")
    (follow,) = traj.goals
    assert isinstance(follow, m.Follow) and len(follow.poses) == 1000 and follow.times is None


def test_every_goal_type_projection_and_constraint() -> None:
    goals = read_task(DATA / "acdm" / "goals.json")
    kinds = {type(g) for g in goals.goals}
    assert kinds == {m.At, m.Reach, m.Pause, m.Follow, m.ReturnTo}
    names = {p.name for g in goals.goals
             for pose in ([g.pose] if isinstance(g, m.At | m.Reach) else
                          list(g.poses) if isinstance(g, m.Follow) else [])
             for p in pose.projections}
    assert names == set(PROJECTIONS)
    reach = goals.goal("2")
    assert isinstance(reach, m.Reach) and {p.frame for p in reach.pose.projections} == {"world"}
    pause, ret = goals.goal("3"), goals.goal("6")
    assert isinstance(pause, m.Pause) and pause.duration == 0.5
    assert isinstance(ret, m.ReturnTo) and ret.target == "1"
    timed = goals.goal("4")
    assert isinstance(timed, m.Follow) and timed.times == (0.0, 0.5, 1.0)
    obstacles = read_task(DATA / "acdm" / "obstacle.json").obstacles
    assert [(o.id, o.collision[0].kind, o.collision[0].size) for o in obstacles] == [
        ("box", "box", (0.3, 0.3, 0.3)), ("post", "cylinder", (0.05, 1.0)),
        ("ball", "sphere", (0.1,))]
    speed = read_task(DATA / "acdm" / "speed.json")
    ee = speed.constraints[1]
    assert isinstance(ee, m.EndEffector) and ee.v_max == 0.3 and ee.v_min == -math.inf
    assert ee.pose is not None and ee.pose.projections[0].name == "z"
    assert speed.goals[0].constraints == (m.JointLimits(("tau",)),)


def _ptp1() -> dict[str, Any]:
    data: dict[str, Any] = json.loads((DATA / "simple" / "PTP_1.json").read_text())
    return data


def _refused(tmp_path: Path, data: dict[str, Any], name: str = "task.json") -> TaskFileError:
    path = tmp_path / name
    path.write_text(json.dumps(data, indent=1))
    with pytest.raises(TaskFileError) as info:
        read_task(path)
    return info.value


def _edit(edit: Any) -> dict[str, Any]:
    data = copy.deepcopy(_ptp1())
    edit(data)
    return data


@pytest.mark.parametrize(("edit", "key_path", "words"), [
    (lambda d: d["goals"][1].update(type="pick"), ("goals", 1, "type"), "pick"),
    (lambda d: d["goals"][0].update(type="teleport"), ("goals", 0, "type"), "supported:"),
    (lambda d: d["goals"][0].pop("goalPose"), ("goals", 0, "goalPose"), "missing"),
    (lambda d: d["header"].pop("date"), ("header", "date"), "missing"),
    (lambda d: d.pop("goals"), ("goals",), "missing"),
    (lambda d: d["goals"][0].update(colour="red"), ("goals", 0, "colour"), "colour"),
    (lambda d: d["goals"][0]["goalPose"].update(nominal=[[1, 0, 0], [0, 1, 0]]),
     ("goals", 0, "goalPose", "nominal"), "4×4"),
    (lambda d: d["goals"][0]["goalPose"]["nominal"][0].__setitem__(1, 0.5),
     ("goals", 0, "goalPose", "nominal"), "orthonormal"),
    (lambda d: d["goals"][0]["goalPose"]["nominal"][3].__setitem__(0, 1),
     ("goals", 0, "goalPose", "nominal"), "last row"),
    (lambda d: d["constraints"][3]["pose"]["nominal"][2].__setitem__(2, -1),
     ("constraints", 3, "pose", "nominal"), "reflection"),
    (lambda d: d["goals"][0]["goalPose"]["toleranceProjection"].__setitem__(1, "Yaw"),
     ("goals", 0, "goalPose", "toleranceProjection", 1), "unknown tolerance projection"),
    (lambda d: d["goals"][0]["goalPose"]["toleranceProjection"].__setitem__(1, "R"),
     ("goals", 0, "goalPose", "toleranceProjection", 1), "not evaluated by Timor"),
    (lambda d: d["goals"][0]["goalPose"]["tolerance"].__setitem__(0, [0.1, 0.0]),
     ("goals", 0, "goalPose", "tolerance", 0), "above the upper"),
    (lambda d: d["goals"][0]["goalPose"]["tolerance"].pop(),
     ("goals", 0, "goalPose"), "one [lower, upper] per projection"),
    (lambda d: d["goals"][0]["goalPose"]["tolerance"].__setitem__(1, [0, 4.0]),
     ("goals", 0, "goalPose", "tolerance", 1), "must lie in"),
    (lambda d: d["goals"][0]["goalPose"].update(nominalParent="table"),
     ("goals", 0, "goalPose", "nominalParent"), "named frames"),
    (lambda d: d["constraints"].append({"type": "goalsBySameRobot", "goals": []}),
     ("constraints", 4, "type"), "goalsBySameRobot"),
    (lambda d: d["constraints"][0].update(parts=["q", "jerk"]),
     ("constraints", 0, "parts", 1), "jerk"),
    (lambda d: d["goals"][1].update(ID="1"), ("goals", 1, "ID"), "two goals"),
    (lambda d: d["goals"][0].update(constraints=[{"type": "allGoalsFulfilled"}]),
     ("goals", 0, "constraints", 0, "type"), "task constraint"),
    (lambda d: d.update(frames=[{"ID": "table"}]), ("frames",), "not supported"),
])
def test_bad_tasks_are_refused_with_the_key_path(tmp_path: Path, edit: Any,
                                                 key_path: tuple[Any, ...],
                                                 words: str) -> None:
    error = _refused(tmp_path, _edit(edit))
    assert error.key_path == key_path, error
    assert words in error.message, error
    assert error.line is not None or key_path == ("goals",)  # a missing top-level key


def test_meshes_stay_in_the_task_folder(tmp_path: Path) -> None:
    data = json.loads((DATA / "simple" / "PTP_3.json").read_text())
    data["obstacles"][0]["collision"][0]["parameters"]["file"] = "../../../../etc/passwd"
    error = _refused(tmp_path, data)
    assert error.key_path == ("obstacles", 0, "collision", 0, "parameters", "file")
    assert "outside" in error.message
    data["obstacles"][0]["collision"][0]["parameters"]["file"] = "assets/missing.stl"
    assert "does not exist" in _refused(tmp_path, data).message


def test_a_return_to_and_an_order_must_name_goals(tmp_path: Path) -> None:
    data = _ptp1()
    data["goals"].append({"ID": "3", "type": "returnTo", "returnToGoal": "9"})
    assert _refused(tmp_path, data).key_path == ("goals", 2, "returnToGoal")
    data = _ptp1()
    data["constraints"].append({"type": "allGoalsFulfilledInOrder", "order": ["1", "5"]})
    assert _refused(tmp_path, data).key_path == ("constraints", 4, "order", 1)


def test_nothing_is_dropped_the_empty_constraint_and_valid_assembly(tmp_path: Path) -> None:
    data = _ptp1()
    data["constraints"] += [{"type": "validAssembly"}]
    path = tmp_path / "t.json"
    path.write_text(json.dumps(data))
    assert read_task(path).constraints == read_task(DATA / "simple" / "PTP_1.json").constraints
    assert np.allclose(read_task(path).goals[0].pose.matrix()[:3, 3], (1, 1, 3))  # type: ignore[union-attr]


def test_a_task_as_timor_writes_it(tmp_path: Path) -> None:
    # Task.to_json_data: "frames": {}, every goal with "constraints": [], and
    # "toleranceFrame" per projection
    data = _ptp1()
    data["frames"] = {}
    for goal in data["goals"]:
        goal["constraints"] = []
        goal["goalPose"]["toleranceFrame"] = ["nominal", "nominal"]
    path = tmp_path / "PTP_1.json"
    path.write_text(json.dumps(data))
    assert read_task(path).goals == read_task(DATA / "simple" / "PTP_1.json").goals
    data["frames"] = {"table": {"transformation": np.eye(4).tolist()}}
    assert _refused(tmp_path, data).key_path == ("frames",)
