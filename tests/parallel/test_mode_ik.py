"""Hybrid IK stays in the start's assembly mode (issue 30, point 3): random reachable
tool poses of a 3-UPU with a spherical wrist; every ``success`` is confirmed by the
forward kinematics of the returned actuated values followed from the reference
assembly (the platform where the IK has it, the tool on the target)."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import acdm
from acdm.errors import ModelError
from acdm.parallel.mode_track import track_fk


def upu_wrist(base: float = 200.0, platform: float = 100.0, height: float = 300.0
              ) -> dict[str, Any]:
    """A 3-UPU: base U (axis tangent, then radial), prismatic leg, platform U (radial,
    then tangent: the outer axes parallel, the inner ones parallel), then a wrist."""
    branches: dict[str, Any] = {}
    modules: dict[str, Any] = {}
    for n, deg in zip((1, 6, 11), (90, 210, 330), strict=True):
        phi = math.radians(deg)
        z = np.array([-math.sin(phi), math.cos(phi), 0.0])
        x = np.array([0.0, 0.0, 1.0])
        y = np.cross(z, x)
        rb = Rotation.from_matrix(np.column_stack([x, y, z])).as_euler("xyz").tolist()
        rp = Rotation.from_matrix(np.column_stack([-x, -y, z])).as_euler("xyz").tolist()
        c, s = math.cos(phi), math.sin(phi)
        branches[f"R{n}"] = {"base": {"xyz": [base * c, base * s, 0], "rpy": rb},
                             "platform": {"xyz": [platform * c, platform * s, 0], "rpy": rp}}
        modules.update({
            f"R{n}": {"dh": {}}, f"R{n + 1}": {"dh": {"alpha": "-pi/2", "theta": "pi/2"}},
            f"D{n + 2}": {"dh": {"alpha": "pi/2"}, "range": [50, 600]},
            f"R{n + 3}": {"dh": {"alpha": "-pi/2", "theta": "pi/2"}},
            f"R{n + 4}": {"dh": {"alpha": "-pi/2"}}})
    modules.update({"L16": {"dh": {}}, "R17": {"dh": {}},
                    "R18": {"dh": {"alpha": "-pi/2", "theta": "pi/2"}},
                    "R19": {"dh": {"alpha": "-pi/2"}}, "L20": {"dh": {"d": 80}}})
    return {"name": "upu-wrist", "units": {"length": "mm"},
            "expression": "((R1 × R2) · D3 · (R4 × R5) + (R6 × R7) · D8 · (R9 × R10) + "
                          "(R11 × R12) · D13 · (R14 × R15)) · L16 · (R17 × R18 × R19) · L20",
            "actuated": ["D3", "D8", "D13"], "branches": branches,
            "platform_home": {"xyz": [0, 0, height]}, "modules": modules}


@pytest.fixture(scope="module")
def robot() -> Any:
    """The 3-UPU with a wrist, loaded once (its reference assembly solved once)."""
    return acdm.load(upu_wrist())


def test_every_success_is_in_the_reference_mode_and_confirmed_by_fk(robot: Any) -> None:
    m = robot.mechanism.model
    ref = robot.mechanism.reference
    ee = m.end_effectors[0]
    rng = np.random.default_rng(7)
    act = list(m.actuated_joints)
    solved = tried = 0
    while tried < 6:
        qa = ref.q[act] + np.concatenate([rng.uniform(-150, 150, 3), rng.uniform(-2.5, 2.5, 3)])
        a = track_fk(m, ref.q, ref.X, qa)  # a reachable target in the reference's mode
        if a is None:
            continue
        tried += 1
        target = m.tool_pose(a.q, a.X, ee)
        ik = robot.ikine(target, seed=tried)
        if not ik.success:
            assert "mode" in ik.reason or "limit" in ik.reason or "reach" in ik.reason
            continue
        solved += 1
        back = track_fk(m, ref.q, ref.X, ik.q_actuated)
        assert back is not None
        # the reference's mode: its forward kinematics puts the platform where the IK has it
        assert np.linalg.norm(back.X[m.main][:3, 3] - ik.platform[:3, 3]) <= 1e-6 * m.scale
        assert np.allclose(back.X[m.main][:3, :3], ik.platform[:3, :3], atol=1e-6)
        tool = m.tool_pose(back.q, back.X, ee)
        # (the modes differ by 10-400 mm; 1e-5 of the scale is 2 µm)
        assert np.linalg.norm(tool[:3, 3] - target[:3, 3]) <= 1e-5 * m.scale
        assert np.allclose(tool[:3, :3], target[:3, :3], atol=1e-5)
        # and the robot's own fkine, started from the solution, gives the target (its
        # answer is the first start's mode when that start closes: no random starts needed)
        fk = robot.fkine(ik.q_actuated, q0=ik.q, seeds=0)
        assert fk.success
        assert np.allclose(fk.tool[ee.name], target, atol=1e-6 * m.scale)
    assert solved >= tried // 2


def test_a_bad_mode_is_a_clear_error(robot: Any) -> None:
    with pytest.raises(ModelError, match="mode must be 'start' or 'any'"):
        robot.ikine(np.eye(4), mode="elbow")
