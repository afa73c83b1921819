"""MJCF export of closed chains, checked with MuJoCo on every closed-chain example."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import acdm
from acdm.kinematics.model import length_factor
from acdm.robots.closed import ParallelRobot
from tests.cli.conftest import run_cli

mujoco = pytest.importorskip("mujoco")

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
CLOSED = ["five-bar", "planar-3rpr", "stewart-6ups", "delta", "hybrid-3rpr-arm",
          "delta-parallelograms", "stacked-3rpr", "arm-parallel-wrist"]
TOL = 1e-12  # m and rad


def _load(name: str) -> ParallelRobot:
    robot = acdm.load(EXAMPLES / f"{name}.yaml")
    assert isinstance(robot, ParallelRobot)
    return robot


def _pose(data, kind: str, index: int) -> np.ndarray:  # type: ignore[no-untyped-def]
    T = np.eye(4)
    xpos, xmat = (data.xpos, data.xmat) if kind == "body" else (data.site_xpos, data.site_xmat)
    T[:3, :3] = xmat[index].reshape(3, 3)
    T[:3, 3] = xpos[index]
    return T


def _si(T: np.ndarray, metres: float) -> np.ndarray:
    out = np.array(T, dtype=np.float64)
    out[:3, 3] *= metres
    return out


def _pose_error(A: np.ndarray, B: np.ndarray) -> float:
    return float(max(np.abs(A[:3, 3] - B[:3, 3]).max(), np.abs(A[:3, :3] - B[:3, :3]).max()))


@pytest.mark.parametrize("name", CLOSED)
def test_mujoco_closes_the_loops_at_acdm_assemblies(name: str) -> None:
    robot = _load(name)
    m = robot.model
    model = mujoco.MjModel.from_xml_string(robot.to_mjcf())
    data = mujoco.MjData(model)
    metres = float(length_factor(robot.units.length, "m"))
    assert model.nq == len(robot.joint_names)
    welds = [leg for a, leg in enumerate(robot.legs) if a not in m.hangs]
    assert model.neq == len(welds) == len(m.arcs) - len(m.platforms)  # one per loop
    motors = {mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, int(model.actuator_trnid[k, 0]))
              for k in range(model.nu)}
    assert motors == set(robot.actuated)
    adr = [int(model.jnt_qposadr[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, n)])
           for n in robot.joint_names]
    scale = np.array([1.0 if k == "R" else metres for k in m.joint_kinds])
    body = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, f"{robot.platform}_link")
    site = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, "platform")
    pairs = [(mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, f"leg_end_{leg}"),
              mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, f"anchor_{leg}"))
             for leg in welds]
    assert min((body, site, *(i for p in pairs for i in p))) >= 0
    home = robot.home()
    rng = np.random.default_rng(7)
    worst = 0.0
    for k in range(3):
        q_act = home.q_actuated + (0.0 if k == 0 else 0.02) * rng.standard_normal(robot.dof) \
            * np.where(np.array([m.joint_kinds[j] for j in m.actuated_joints]) == "R", 1.0,
                       10.0)
        fk = robot.fkine(q_act, q0=home.q, tol=1e-12, seeds=0)
        assert fk.success, fk.reason
        data.qpos[:] = 0.0
        data.qpos[adr] = fk.q * scale
        mujoco.mj_kinematics(model, data)
        mujoco.mj_fwdPosition(model, data)
        platform = _si(fk.platform, metres)
        worst = max(worst, _pose_error(_pose(data, "site", site), platform))
        # every platform module of the examples has its body frame at its mount frame
        worst = max(worst, _pose_error(_pose(data, "body", body), platform))
        for name, T in fk.platforms.items():  # every platform where acdm has it
            b = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, f"{name}_link")
            worst = max(worst, _pose_error(_pose(data, "body", b), _si(T, metres)))
        for a, b in pairs:
            worst = max(worst, _pose_error(_pose(data, "site", a), _pose(data, "site", b)))
        equality = int(mujoco.mjtConstraint.mjCNSTR_EQUALITY)
        eq = [i for i in range(data.nefc) if int(data.efc_type[i]) == equality]
        assert len(eq) == 6 * len(pairs)  # a weld per leg but the first: 6 rows each
        worst = max(worst, float(np.abs(data.efc_pos[eq]).max(initial=0.0)))
    assert worst <= TOL


@pytest.mark.parametrize("name", ["five-bar", "stewart-6ups"])
def test_export_is_deterministic(name: str) -> None:
    first, again = _load(name).to_mjcf(), _load(name).to_mjcf()
    assert first.encode() == again.encode()


def test_cli_writes_mjcf_and_refuses_urdf_of_a_closed_chain(tmp_path: Path) -> None:
    target = tmp_path / "five-bar.xml"
    ok = run_cli("export", str(EXAMPLES / "five-bar.yaml"), "--mjcf", str(target))
    assert ok.code == 0, ok.err
    assert target.read_text(encoding="utf-8") == _load("five-bar").to_mjcf()
    urdf = tmp_path / "five-bar.urdf"
    refused = run_cli("export", str(EXAMPLES / "five-bar.yaml"), "--urdf", str(urdf),
                      "--mjcf", str(tmp_path / "both.xml"))
    assert refused.code != 0 and "URDF holds kinematic trees only" in refused.err
    assert not urdf.exists() and not (tmp_path / "both.xml").exists()


def _robot_files() -> list[Path]:
    import yaml

    return sorted(p for p in EXAMPLES.glob("*.yaml")
                  if "expression" in (yaml.safe_load(p.read_text(encoding="utf-8")) or {}))


@pytest.mark.parametrize("path", _robot_files(), ids=lambda p: p.stem)
def test_every_example_exports_and_loads_in_mujoco(path: Path, tmp_path: Path) -> None:
    from acdm.io.mjcf_files import write_mjcf

    robot = acdm.load(path)
    target = tmp_path / f"{path.stem}.xml"  # with its meshes beside it, when it has any
    write_mjcf(robot.description, target)
    assert target.read_text(encoding="utf-8") == robot.to_mjcf()
    model = mujoco.MjModel.from_xml_path(str(target))
    data = mujoco.MjData(model)
    assert model.nq == len(robot.joint_names)
    if not isinstance(robot, ParallelRobot):
        assert model.neq == 0
        return
    home = robot.home()
    assert home.success
    metres = float(length_factor(robot.units.length, "m"))
    for name, value in zip(robot.joint_names, home.q, strict=True):
        j = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, name)
        kind = robot.model.joint_kinds[robot.joint_names.index(name)]
        data.qpos[model.jnt_qposadr[j]] = value * (1.0 if kind == "R" else metres)
    mujoco.mj_fwdPosition(model, data)
    eq = [i for i in range(data.nefc)
          if int(data.efc_type[i]) == int(mujoco.mjtConstraint.mjCNSTR_EQUALITY)]
    assert len(eq) == 6 * model.neq and model.neq == len(robot.model.arcs) - len(robot.platforms)
    assert float(np.abs(data.efc_pos[eq]).max()) <= 1e-9


@pytest.mark.parametrize("name", ["stewart-6ups", "planar-3rpr", "delta"])
def test_mujoco_steps_a_second_from_the_assembled_keyframe(name: str) -> None:
    """The MJCF's keyframe ``assembled`` closes every weld, and MuJoCo steps 1 s from
    it without a warning or a non-finite value (from ``qpos0`` the Stewart platform's
    welds pulled it apart at once: "Nan, Inf or huge value in QACC" at 0.014 s)."""
    robot = _load(name)
    model = mujoco.MjModel.from_xml_string(robot.to_mjcf())
    data = mujoco.MjData(model)
    assert model.nkey == 1 and model.key(0).name == "assembled"
    mujoco.mj_resetDataKeyframe(model, data, 0)
    mujoco.mj_fwdPosition(model, data)
    eq = data.efc_type == mujoco.mjtConstraint.mjCNSTR_EQUALITY
    assert float(np.abs(data.efc_pos[eq]).max()) <= 1e-9
    for _ in range(round(1.0 / model.opt.timestep)):
        mujoco.mj_step(model, data)
    assert all(w.number == 0 for w in data.warning)
    assert np.isfinite(data.qpos).all() and np.isfinite(data.qacc).all()
    assert data.time == pytest.approx(1.0)
