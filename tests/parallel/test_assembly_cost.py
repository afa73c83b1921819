"""The assembly search of a closed chain that cannot be assembled is bounded: the stacked
3-RPR with R3's twist set to 0 (its first leg then leaves the plane) is refused with a
reason, in about a second of CPU time (issue #29: `acdm model` took 34 s, `home()`
9–16 s on an older main)."""

from __future__ import annotations

import time
from pathlib import Path

import yaml

import acdm
from acdm.robots.closed import ParallelRobot
from acdm.web import jobs
from acdm.web.api import WebConfig

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "stacked-3rpr.yaml"
#: CPU seconds allowed for each step: the aim is an answer within 2 s; about 1 s is
#: measured (CPU time, so that a loaded machine does not count).
CPU = 2.0


def unassemblable(tmp_path: Path) -> Path:
    data = yaml.safe_load(EXAMPLE.read_text("utf-8"))
    data["modules"]["R3"] = {"dh": {"alpha": 0}}
    path = tmp_path / "stacked-3rpr-flat-r3.yaml"
    path.write_text(yaml.safe_dump(data), encoding="utf-8")
    return path


def cpu(step: object) -> float:
    start = time.process_time()
    assert callable(step)
    step()
    return time.process_time() - start


def test_an_unassemblable_chain_is_refused_with_a_reason_quickly(tmp_path: Path) -> None:
    path = unassemblable(tmp_path)
    robot = acdm.load(path)
    assert isinstance(robot, ParallelRobot)
    home = robot.home
    spent = cpu(home)
    result = robot.home()
    assert not result.success and result.reason == "the legs cannot be assembled"
    assert spent < CPU, f"home() took {spent:.2f} s of CPU"
    mobility = robot.mobility()
    assert mobility.rank is None and "no configuration closing every loop" in mobility.note
    search = robot.fkine(result.q_actuated, seeds=12)
    assert not search.success
    spent = cpu(lambda: robot.fkine(result.q_actuated, seeds=12))
    assert spent < CPU, f"fkine with 12 starts took {spent:.2f} s of CPU"


def test_the_web_model_of_it_is_answered_quickly(tmp_path: Path) -> None:
    mapping = yaml.safe_load(unassemblable(tmp_path).read_text("utf-8"))
    out: dict[str, object] = {}
    spent = cpu(lambda: out.update(jobs.model(WebConfig(), mapping)))
    assert out["kind"] == "closed chain"
    home = out["home"]
    assert isinstance(home, dict) and home["success"] is False and home["reason"]
    assert spent < 2 * CPU, f"the web model took {spent:.2f} s of CPU"
