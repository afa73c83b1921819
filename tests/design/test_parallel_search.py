"""A search over parallel mechanisms end to end: the runner, the store, every rejection
with its stage and reason, the feasible design's stored assembly checked on the robot
built again (loop closure, the target, the actuator forces), the written robot files
loadable closed chains, and the tasks the search refuses."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml

import acdm
from acdm.catalog.types import matrix_to_rpy
from acdm.design.evaluate import Problem
from acdm.design.inventory import load_inventory
from acdm.design.parallel_eval import evaluate_parallel
from acdm.design.parallel_families import enumerate_parallel
from acdm.design.runner import run_search
from acdm.design.space import count, from_key
from acdm.design.store import Store
from acdm.design.task import load_task
from acdm.errors import NotSupportedError
from tests.cli.conftest import run_cli

INVENTORY = {"name": "tiny", "modules": {"Type3": {"count": 6, "surfaces": [2]},
                                         "Linear300": {"count": 3, "surfaces": [2]}},
             "dof": 3,
             "parallel": {"legs": 3, "leg_modules": 3, "base_radius": 400,
                          "platform_radius": 120, "base_rpy": [0, 0, "pi"],
                          "platform_rpy": [0, "-pi/2", 0]}}
STROKES = ([100.0, 100.0, 100.0], [150.0, 120.0, 90.0])


def _task(inv) -> dict:
    """Targets: the platform poses of the R·D·R candidate at two sets of strokes."""
    rdr = next(c for c in enumerate_parallel(inv) if c.legs[0][1][0][1] == "D")
    robot = acdm.load(rdr.robot_mapping())
    targets = []
    for i, qa in enumerate(STROKES):
        fk = robot.fkine(qa)
        assert fk.success
        targets.append({"name": f"p{i}", "xyz": [float(v) for v in fk.platform[:3, 3]],
                        "rpy": [float(v) for v in matrix_to_rpy(fk.platform[:3, :3])]})
    return {"name": "two-poses", "targets": targets, "payload": {"mass": 1.0},
            "gravity": [0, -9.80665, 0], "ik": {"restarts": 2}}


@pytest.fixture(scope="module")
def search(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, object, object]:
    db = tmp_path_factory.mktemp("parallel") / "p.db"
    inv = load_inventory(INVENTORY)
    task = load_task(_task(inv))
    summary = run_search(inv, task, db, single_process=True)
    assert summary.space.enumerated == count(inv) == 3
    assert summary.stored == 3 and summary.feasible == 1
    return db, inv, task


def test_every_candidate_has_a_verdict_and_the_feasible_one_is_checked(search) -> None:
    db, _, task = search
    with Store(db, readonly=True) as store:
        results = store.results()
    for e in results:
        assert e.stage == "ok" if e.feasible else e.reason and e.stage != "ok"
    [ok] = [e for e in results if e.feasible]
    assert "R1_2 * D2_2 * R3_2" in ok.expression and ok.dof == 3 and ok.modules == 9
    assert 0 < ok.manipulability <= 1 and 0 < ok.torque_margin < 1
    robot = acdm.load(from_key(ok.key).robot_mapping())
    for target, q, qa in zip(task.targets, ok.solutions, STROKES, strict=True):
        fk = robot.fkine_all(np.array(q))  # raises unless the loops close
        assert fk.shape == (11, 4, 4)
        np.testing.assert_allclose(robot.ikine(target.pose, frame="platform").q_actuated,
                                   qa, atol=1e-6)
        report = robot.torque_report(np.array(q), payload=robot.dynamics.payload(1.0),
                                     gravity=[0, -9.80665, 0])
        assert max(abs(j.torque) for j in report.joints if j.name in robot.actuated) > 1


def test_written_designs_are_closed_chains(search, tmp_path: Path) -> None:
    db, _, _ = search
    r = run_cli("design", "show", str(db), "--robots", str(tmp_path / "best"), "--best", "1")
    assert r.code == 0, r.err
    path = tmp_path / "best" / "design-01.yaml"
    data = yaml.safe_load(path.read_text())
    assert data["actuated"] == ["D2", "D5", "D8"] and len(data["branches"]) == 3
    robot = acdm.load(path)
    assert type(robot).__name__ == "ParallelRobot" and robot.dof == 3
    model = run_cli("model", str(path))
    assert model.code == 0, model.err


def test_rejections_name_their_stage() -> None:
    inv = load_inventory({**INVENTORY, "parallel": {**INVENTORY["parallel"],
                                                    "platform_rpy": [0, 0, 0]}})
    task = load_task(_task(load_inventory(INVENTORY)))
    stages = {evaluate_parallel(Problem.of(inv, task), c).stage
              for c in enumerate_parallel(inv)}
    assert stages == {"ik"}  # the end frames cannot meet a platform turned this way
    heavy = load_task({**_task(load_inventory(INVENTORY)), "payload": {"mass": 400.0}})
    rdr = next(c for c in enumerate_parallel(load_inventory(INVENTORY))
               if c.legs[0][1][0][1] == "D")
    e = evaluate_parallel(Problem.of(load_inventory(INVENTORY), heavy), rdr)
    assert e.stage == "torque" and "rated 800 N" in e.reason


def test_paths_and_boxes_are_refused(tmp_path: Path) -> None:
    inv = load_inventory(INVENTORY)
    data = _task(inv)
    data["workspace"] = {"min": [-1000, -1000, -1000], "max": [1000, 1000, 1000]}
    with pytest.raises(NotSupportedError, match="poses only"):
        run_search(inv, load_task(data), tmp_path / "x.db", single_process=True)
