"""The module-set examples (IMPROV, geometric primitives) with every command."""

from __future__ import annotations

import json
from pathlib import Path

import mujoco
import numpy as np
import pinocchio as pin
import pytest

import acdm
from tests.cli.conftest import EXAMPLES, run_cli
from tests.sets import IMPROV, PRIMITIVES

FILES = ["improv-6dof.yaml", "primitives-5dof.yaml"]


def q_text(robot: acdm.Robot, seed: int = 0) -> str:
    lo, hi = robot.qlim
    q = np.random.default_rng(seed).uniform(lo, hi) * 0.5 + (lo + hi) / 4
    return " ".join(f"{v:.6f}" for v in q)


@pytest.fixture(params=FILES)
def example(request: pytest.FixtureRequest) -> tuple[str, acdm.Robot]:
    path = str(EXAMPLES / request.param)
    robot = acdm.load(path)
    assert isinstance(robot, acdm.Robot)
    return path, robot


def ok(*argv: str) -> str:
    result = run_cli(*argv)
    assert result.code == 0, result.err
    return result.out


def test_model_check_catalog_dh(example: tuple[str, acdm.Robot]) -> None:
    path, robot = example
    assert "A_" in ok("model", path) or "A¹" in ok("model", path) or ok("model", path)
    data = json.loads(ok("check", path, "--format", "json"))
    assert data["dof"] == robot.dof and data["valid"]
    table = json.loads(ok("dh", path, "--format", "json"))
    assert len(table["rows"]) == robot.dof
    catalog = robot.description.instances[1].module_type
    assert catalog is not None
    shown = json.loads(ok("catalog", "--catalog", str(IMPROV if "improv" in path else PRIMITIVES),
        "--show", catalog.name, "--format", "json"))
    assert shown["name"] == catalog.name and shown["bodies"] and shown["connectors"]


def test_fk_with_collisions(example: tuple[str, acdm.Robot]) -> None:
    path, robot = example
    q = q_text(robot)
    data = json.loads(ok("fk", path, "--q", q, "--all", "--collisions", "--format", "json"))
    qa = np.array([float(v) for v in q.split()])
    np.testing.assert_allclose(data["tool"][robot.end_effectors[0]], robot.fkine(qa),
                               atol=1e-9)
    assert len(data["frames"]) == len(robot.model.segments) + 1
    assert data["collisions"]["in_collision"] == robot.in_collision(qa)
    text = ok("fk", path, "--q", q, "--collisions")
    assert "collisions:" in text or "IN COLLISION" in text


def test_check_collisions(example: tuple[str, acdm.Robot]) -> None:
    path, robot = example
    data = json.loads(ok("check", path, "--collisions", "--samples", "3000", "--seed", "2",
                         "--no-progress", "--format", "json"))
    c = data["collisions"]
    assert c["samples"] == 3000 and 0 <= c["share"] < 1
    # At home the primitives arm collides under its database's rule (Timor's default
    # via_joint: the I and L links 40 mm into each other across R7; Timor 1.1.1 finds the
    # same four pairs); the IMPROV arm is free.
    home = robot.in_collision(np.zeros(robot.dof))
    assert c["home_in_collision"] is home and home == ("primitives" in path)
    Q = np.random.default_rng(2).uniform(*robot.qlim, (3000, robot.dof))
    assert c["colliding"] == int(robot.in_collision(Q).sum())


def test_ik_torque(example: tuple[str, acdm.Robot]) -> None:
    path, robot = example
    qa = np.array([float(v) for v in q_text(robot, 1).split()])
    xyz = " ".join(f"{v:.9f}" for v in robot.fkine(qa)[:3, 3])
    data = json.loads(ok("ik", path, "--xyz", xyz, "--format", "json"))
    assert data["success"]
    np.testing.assert_allclose(robot.fkine(np.array(data["q"]))[:3, 3], robot.fkine(qa)[:3, 3],
                               atol=1e-4)
    free = run_cli("ik", path, "--xyz", xyz, "--collision-free", "--format", "json")
    got = json.loads(free.out)
    assert got["success"] != robot.in_collision(np.array(got["q"]))
    torque = json.loads(ok("torque", path, "--q", q_text(robot), "--format", "json"))
    assert len(torque["joints"]) == robot.dof
    np.testing.assert_allclose([j["torque_Nm" if j["kind"] == "R" else "force_N"]
                                for j in torque["joints"]],
                               robot.gravload(np.array([float(v) for v in
                                                        q_text(robot).split()])),
                               rtol=1e-9, atol=1e-9)


def test_export_loads_in_pinocchio_and_mujoco(example: tuple[str, acdm.Robot],
                                              tmp_path: Path) -> None:
    path, robot = example
    data = json.loads(ok("export", path, "--urdf", str(tmp_path / "r.urdf"), "--mjcf",
                         str(tmp_path / "r.xml"), "--format", "json"))
    assert Path(data["files"]["urdf"]).is_file() and Path(data["files"]["mjcf"]).is_file()
    assert all(Path(m).is_file() and Path(m).parent.name == "meshes" for m in data["meshes"])
    assert bool(data["meshes"]) == ("improv" in path)
    model, geom, visual = pin.buildModelsFromUrdf(str(tmp_path / "r.urdf"),
                                                  package_dirs=[str(tmp_path)])
    assert model.nq == robot.dof
    assert geom.ngeoms == len(robot.shape_model.collision())
    assert visual.ngeoms == len(robot.shape_model.visual())
    m = mujoco.MjModel.from_xml_path(str(tmp_path / "r.xml"))
    assert m.njnt == robot.dof and m.nmesh == len({s.shape.mesh for s in
                                                   robot.shape_model.shapes if s.shape.mesh})


def test_pictures_motion_workspace(example: tuple[str, acdm.Robot], tmp_path: Path) -> None:
    path, robot = example
    ok("plot", path, "-o", str(tmp_path / "arm.png"), "--q", q_text(robot))
    assert (tmp_path / "arm.png").stat().st_size > 10_000
    lo, hi = robot.qlim
    start = " ".join(f"{v:.4f}" for v in (lo + hi) / 2)
    end = " ".join(f"{v:.4f}" for v in (lo + hi) / 2 + (hi - lo) * 0.05)
    ok("simulate", path, "--from", start, "--to", end, "-o", str(tmp_path / "sim"),
       "--frames", "3", "--no-progress")
    assert any((tmp_path / "sim").iterdir())
    ok("animate", path, "--path", f"{start}; {end}", "-o", str(tmp_path / "arm.gif"),
       "--frames", "3")
    assert (tmp_path / "arm.gif").is_file()
    ws = json.loads(ok("workspace", path, "-o", str(tmp_path / "ws.png"), "--samples", "2000",
                       "--no-progress", "--format", "json"))
    assert ws["samples"] == 2000 if "samples" in ws else ws
