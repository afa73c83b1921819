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


def _ups(**mounts: object):
    inv = load_inventory({"modules": {"Type3": {"count": 30, "surfaces": [2, 3]},
                                      "Linear300": {"count": 6, "surfaces": [1]}},
                          "dof": 6,
                          "parallel": {"legs": 6, "leg_modules": 6, "cross": [2, 3],
                                       "base_radius": 500, "platform_radius": 250,
                                       "identical_legs": True, **mounts}})
    [ups] = [c for c in enumerate_parallel(inv)
             if tuple(len(g) for g in c.legs[0]) == (2, 1, 3) and c.legs[0][1][0][1] == "D"]
    return inv, ups


def test_a_6ups_of_catalog_modules() -> None:
    """U = R × R and S = R × R × R from Type3 modules, a Linear300 between: on the
    Stewart example's mount angles it assembles, has mobility 6 and holds its weight; on
    two similar regular hexagons (architecturally singular) it is rejected as singular."""
    task = load_task({"targets": [{"xyz": [0, 0, 900], "rpy": [0, 0, 0.2]},
                                  {"xyz": [40, -30, 880], "rpy": [0.05, 0, 0.1]}],
                      "payload": {"mass": 5.0}, "ik": {"restarts": 2}})
    inv, ups = _ups(base_angles=[f"{a} deg" for a in (-10, 10, 110, 130, 230, 250)],
                    platform_angles=[f"{a} deg" for a in (-50, 50, 70, 170, 190, 290)])
    assert ups.expression.startswith("((R1_2 x R2_2) * D3_1 * (R4_2 x R5_2 x R6_2) + ")
    e = evaluate_parallel(Problem.of(inv, task), ups)
    assert e.feasible, e.reason
    assert e.dof == 6 and e.modules == 36 and 0 < e.torque_margin < 1
    inv, ups = _ups(platform_offset=0)
    e = evaluate_parallel(Problem.of(inv, task), ups)
    assert e.stage == "singular" and "type II" in e.reason


def test_an_under_actuated_family_is_rejected_by_its_mobility() -> None:
    """Two R·D·R legs: assembled at the target, the planar platform keeps 3 DOF by
    rank with only 2 actuated joints."""
    inv = load_inventory({**INVENTORY, "dof": 2,
                          "parallel": {**INVENTORY["parallel"], "legs": 2}})
    rdr = next(c for c in enumerate_parallel(inv) if c.legs[0][1][0][1] == "D")
    fk = acdm.load(rdr.robot_mapping()).fkine([100.0, 100.0])  # one pose of many
    assert fk.success
    task = load_task({"targets": [{"xyz": fk.platform[:3, 3].tolist(),
                                   "rpy": list(matrix_to_rpy(fk.platform[:3, :3]))}]})
    e = evaluate_parallel(Problem.of(inv, task), rdr)
    assert e.stage == "mobility" and "mobility by rank is 3, not the 2" in e.reason


def test_a_serial_arm_on_a_platform_module() -> None:
    """(C1 + C2 + C3) · P · A with P a Link100 and A one Type2: the tool pose of its own
    forward kinematics is reached (mobility 4 by rank), the arm's joint actuated; legs
    mixing in the Type2 (the stock allows it) cannot close their loops: ``ik``."""
    inv = load_inventory({**INVENTORY, "dof": 4,
                          "modules": {**INVENTORY["modules"],
                                      "Type2": {"count": 1, "surfaces": [2]},
                                      "Link100": {"count": 1, "surfaces": [1]}},
                          "parallel": {**INVENTORY["parallel"], "platform": "Link100",
                                       "arm_modules": 1}})
    rdr = [c for c in enumerate_parallel(inv) if c.legs[0][1][0][1] == "D"]
    hybrid = next(c for c in rdr if c.arm == (("Type2", "R", 1),))
    robot = acdm.load(hybrid.robot_mapping())
    assert robot.actuated == ("D2", "D5", "D8", "R11") and hybrid.modules == 11
    fk = robot.fkine([100.0, 100.0, 100.0, 0.5])
    assert fk.success
    task = load_task({"targets": [{"xyz": fk.pose[:3, 3].tolist(),
                                   "rpy": list(matrix_to_rpy(fk.pose[:3, :3]))}],
                      "payload": {"mass": 1.0}, "ik": {"restarts": 2}})
    e = evaluate_parallel(Problem.of(inv, task), hybrid)
    assert e.feasible, e.reason
    # the arm's axis is parallel to the legs' (a redundant turn): any solution will do,
    # as long as its frames close the loops and put the tool on the target
    frames = robot.fkine_all(np.array(e.solutions[0]))
    np.testing.assert_allclose(frames[-1], fk.pose, atol=1e-6)
    mixed = next(c for c in rdr if c.arm != (("Type2", "R", 1),))
    assert evaluate_parallel(Problem.of(inv, task), mixed).stage == "ik"
