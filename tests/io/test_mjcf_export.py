"""MJCF export, checked with MuJoCo on every example robot."""

from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np
import pytest

import acdm
from acdm.errors import NotSupportedError
from acdm.io.mjcf_files import write_mjcf
from acdm.io.robot_file import load_description
from tests.io.interop import ROBOT_FILES, metres, random_q, si_scale, tools

mujoco = pytest.importorskip("mujoco")

ROBOTS = [pytest.param(p, id=p.stem) for p in ROBOT_FILES]


def _model(robot: acdm.Robot):  # type: ignore[no-untyped-def]
    with tempfile.TemporaryDirectory() as folder:  # the MJCF and its meshes
        path = Path(folder) / f"{robot.name}.xml"
        write_mjcf(robot.description, path, robot.model)
        model = mujoco.MjModel.from_xml_path(str(path))
    adr = [int(model.jnt_qposadr[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, n)])
           for n in robot.joint_names]
    return model, adr


@pytest.mark.parametrize("path", ROBOTS)
def test_mujoco_fk_matches_at_1000_random_q(path) -> None:  # type: ignore[no-untyped-def]
    robot = acdm.load(path)
    model, adr = _model(robot)
    assert model.nq == robot.dof
    data = mujoco.MjData(model)
    Q = random_q(robot, 1000, seed=2)
    scale, m = si_scale(robot), metres(robot)
    sites = {name: (mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, name), robot.fkine(Q, ee))
             for name, ee in tools(robot)}
    worst = 0.0
    for i, q in enumerate(Q):
        data.qpos[:] = 0.0
        data.qpos[adr] = q * scale
        mujoco.mj_kinematics(model, data)
        for site, T in sites.values():
            worst = max(worst, float(np.abs(data.site_xpos[site] - T[i, :3, 3] * m).max()),
                        float(np.abs(data.site_xmat[site].reshape(3, 3) - T[i, :3, :3]).max()))
    assert worst <= 1e-12


@pytest.mark.parametrize("path", ROBOTS)
def test_mujoco_gravity_and_limits_match(path) -> None:  # type: ignore[no-untyped-def]
    robot = acdm.load(path)
    model, adr = _model(robot)
    data = mujoco.MjData(model)
    for q in random_q(robot, 10, seed=4):
        data.qpos[:] = 0.0
        data.qpos[adr] = q * si_scale(robot)
        data.qvel[:] = 0.0
        mujoco.mj_forward(model, data)
        np.testing.assert_allclose(data.qfrc_bias[adr], robot.gravload(q), rtol=1e-12,
                                   atol=1e-9)
    for k, lim in enumerate(robot.limits):
        j = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, lim.name)
        s = si_scale(robot)[k]
        np.testing.assert_allclose(model.jnt_range[j], [lim.lower * s, lim.upper * s],
                                   rtol=1e-15)
        # No force range when the peak effort is unknown (a CoBRA database's Infinity).
        assert model.jnt_actfrcrange[j][1] == (0.0 if lim.peak_effort is None
                                               else lim.peak_effort)


def test_mjcf_is_deterministic_and_in_metres() -> None:
    robot = acdm.load(ROBOT_FILES[0])
    text = robot.to_mjcf()
    assert text == acdm.load(ROBOT_FILES[0]).to_mjcf()
    model = mujoco.MjModel.from_xml_string(text)
    total = float(model.body_mass.sum())
    assert total == pytest.approx(sum(i.module_type.mass.mass_kg for i in robot.instances
                                      if i.module_type is not None), rel=1e-12)


def test_the_tree_writer_refuses_a_closed_chain() -> None:
    """A closed chain reaches MJCF through its own writer (acdm.io.mjcf_closed); the tree
    writer refuses one rather than dropping its loop closures."""
    from acdm.io.mjcf_export import to_mjcf

    description = load_description(
        {"name": "loop", "expression": "L1 · (R2 · R3 + R4 · R5) · L6",
         "modules": {n: {"type": "Type3"} for n in ("R2", "R3", "R4", "R5")}
         | {"L1": {"type": "Link100"}, "L6": {"type": "Link100"}}})
    with pytest.raises(NotSupportedError, match=r"closed chain.*MJCF holds kinematic trees"):
        to_mjcf(description)


def test_a_kinematics_only_robot_exports_with_token_masses_that_mujoco_loads() -> None:
    """A D-H-only instance has no mass: the MJCF gives it MuJoCo's token bound mass (a
    kinematics-only model, said in the file), MuJoCo loads it, and its FK is acdm's."""
    mujoco = pytest.importorskip("mujoco")
    robot = acdm.load({"name": "bare", "expression": "R1 · R2",
                       "modules": {"R1": {"kind": "R", "dh": {"d": 100}},
                                   "R2": {"type": "Type3", "dh": {"a": 100}}}})
    text = robot.to_mjcf()
    assert 'boundmass="1e-06"' in text and "kinematics only" in text
    model = mujoco.MjModel.from_xml_string(text)
    data = mujoco.MjData(model)
    q = np.array([0.4, -1.1])
    data.qpos[:] = q
    mujoco.mj_kinematics(model, data)
    tool = data.site("tool")
    assert np.allclose(tool.xpos * 1000, robot.fkine(q)[:3, 3], atol=1e-9)


def test_meshes_are_written_beside_the_mjcf_and_placed_as_in_acdm(tmp_path: Path) -> None:
    """MuJoCo loads the IMPROV arm's MJCF with its mesh files (relative paths, meshes/),
    and every mesh's vertices are where acdm puts them (bounds of the world vertices,
    MuJoCo's re-centred mesh frames included), at random q."""
    from acdm.catalog.meshes import read_mesh
    from tests.io.interop import EXAMPLES

    robot = acdm.load(EXAMPLES / "improv-6dof.yaml")
    written = write_mjcf(robot.description, tmp_path / "arm.xml", robot.model)
    assert any(Path(f).parent.name == "meshes" and f.endswith(".stl") for f in written)
    model = mujoco.MjModel.from_xml_path(str(tmp_path / "arm.xml"))
    data = mujoco.MjData(model)
    adr = [int(model.jnt_qposadr[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, n)])
           for n in robot.joint_names]
    sm = robot.shape_model
    meshes = [(k, s) for k, s in enumerate(sm.shapes) if s.shape.kind == "mesh"]
    assert len(meshes) >= 6
    geoms = {}
    for g in range(model.ngeom):
        name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_GEOM, g)
        role, shape_name = name.split(":", 1)[0], name.split(":", 1)[1].rsplit(":", 1)[0]
        geoms[(role, shape_name)] = g
    for q in random_q(robot, 3, seed=5):
        data.qpos[adr] = q * si_scale(robot)
        mujoco.mj_kinematics(model, data)
        poses = sm.world_poses(robot.model, q)
        for k, s in meshes:
            g = geoms[(s.role, s.name)]
            mesh = model.geom_dataid[g]
            v0, n = model.mesh_vertadr[mesh], model.mesh_vertnum[mesh]
            theirs = (data.geom_xpos[g] + model.mesh_vert[v0:v0 + n]
                      @ data.geom_xmat[g].reshape(3, 3).T)
            local = read_mesh(s.shape.mesh).vertices * np.array(s.shape.dims) * 1e-3
            T = poses[k]
            ours = local @ T[:3, :3].T + T[:3, 3] * 1e-3
            # MuJoCo keeps re-centred mesh vertices in single precision (~1e-8 m here).
            np.testing.assert_allclose(theirs.min(axis=0), ours.min(axis=0), atol=1e-6)
            np.testing.assert_allclose(theirs.max(axis=0), ours.max(axis=0), atol=1e-6)


def test_an_inertia_that_breaks_the_triangle_inequality_is_written_as_given(
        tmp_path: Path) -> None:
    """IMPROV's L5 (Izz > Ixx + Iyy, used as given with a warning): the MJCF keeps its
    numbers and asks MuJoCo to balance it (MuJoCo refuses it otherwise)."""
    import xml.etree.ElementTree as ET

    from tests.catalog.test_cobra_inertia import l5_robot

    robot, _ = l5_robot()
    path = tmp_path / "l5.xml"
    write_mjcf(robot.description, path, robot.model)
    root = ET.parse(path).getroot()
    assert root.find("compiler").get("balanceinertia") == "true"  # type: ignore[union-attr]
    inertias = [e.get("fullinertia") for e in root.iter("inertial")]
    assert "0.000328 0.000328 0.000743 0 0 0" in inertias
    model = mujoco.MjModel.from_xml_path(str(path))
    assert model.nq == robot.dof
    # Without balanceinertia MuJoCo refuses the same file; robots without such an
    # inertia do not get it.
    path.write_text(path.read_text().replace(' balanceinertia="true"', ""))
    with pytest.raises(ValueError, match="A \\+ B >= C"):
        mujoco.MjModel.from_xml_path(str(path))
    arm = acdm.load(Path(__file__).resolve().parents[2] / "examples" / "improv-6dof.yaml")
    write_mjcf(arm.description, tmp_path / "arm.xml", arm.model)
    assert "balanceinertia" not in (tmp_path / "arm.xml").read_text()
