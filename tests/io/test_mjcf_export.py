"""MJCF export, checked with MuJoCo on every example robot."""

from __future__ import annotations

import numpy as np
import pytest

import acdm
from acdm.errors import NotSupportedError
from acdm.io.robot_file import load_description
from tests.io.interop import ROBOT_FILES, metres, random_q, si_scale, tools

mujoco = pytest.importorskip("mujoco")

ROBOTS = [pytest.param(p, id=p.stem) for p in ROBOT_FILES]


def _model(robot: acdm.Robot):  # type: ignore[no-untyped-def]
    model = mujoco.MjModel.from_xml_string(robot.to_mjcf())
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
        assert model.jnt_actfrcrange[j][1] == lim.peak_effort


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


def test_moving_body_without_mass_is_refused() -> None:
    robot = acdm.load({"name": "bare", "expression": "R1 · R2",
                       "modules": {"R1": {"kind": "R", "dh": {"d": 100}},
                                   "R2": {"type": "Type3", "dh": {"a": 100}}}})
    with pytest.raises(NotSupportedError, match="R1 has no module type"):
        robot.to_mjcf()
