"""URDF import: the example-robot-data robots against pinocchio, round trips, errors."""

from __future__ import annotations

import re
import warnings
from pathlib import Path

import numpy as np
import pytest

import acdm
from acdm.errors import NotSupportedError, UrdfError
from acdm.io.robot_writer import write_robot_files
from acdm.io.urdf_import import import_urdf
from acdm.robot import Robot
from tests.io.interop import ROBOT_FILES, link_frames, random_q, robot_data_urdfs, si_scale

pin = pytest.importorskip("pinocchio")

URDFS = [pytest.param(p, id=f"{p.parent.parent.name}/{p.name}") for p in robot_data_urdfs()]
MIMIC = re.compile(r"<mimic\b[^>]*/>")


def _pin_q(model, names: list[str], q: np.ndarray) -> np.ndarray:  # type: ignore[no-untyped-def]
    qp = pin.neutral(model)
    for k, name in enumerate(names):
        joint = model.joints[model.getJointId(name)]
        if joint.nq == 2:  # continuous joint: (cos, sin)
            qp[joint.idx_q:joint.idx_q + 2] = [np.cos(q[k]), np.sin(q[k])]
        else:
            qp[joint.idx_q] = q[k]
    return qp


def _compare(result, model, n: int = 40) -> float:  # type: ignore[no-untyped-def]
    """Largest difference of every link frame, acdm vs pinocchio, at n random q."""
    robot = Robot(result.description)
    data = model.createData()
    Q = random_q(robot, n, seed=5)
    F = link_frames(robot, Q)
    names = [result.joints[j] for j in robot.joint_names]
    ids = [model.getFrameId(result.links[s.instance], pin.BODY) for s in robot.model.segments]
    worst = 0.0
    for i, q in enumerate(Q):
        pin.framesForwardKinematics(model, data, _pin_q(model, names, q))
        for s, fid in enumerate(ids):
            worst = max(worst, float(np.abs(data.oMf[fid].homogeneous - F[i, s]).max()))
    return worst


@pytest.mark.skipif(not URDFS, reason="example-robot-data is not installed")
@pytest.mark.parametrize("path", URDFS)
def test_example_robot_data_fk_equals_pinocchio(path: Path) -> None:
    text = path.read_text(encoding="utf-8")
    if "<link" not in text:
        with pytest.raises(UrdfError, match="no <link>"):
            import_urdf(path)
        pytest.skip(f"{path.name} holds no robot (only comments)")
    if MIMIC.search(text):
        with pytest.raises(NotSupportedError, match="mimics joint"):
            import_urdf(path)
        # mimic joints skipped (made independent), compared with the URDF without them
        result = import_urdf(path, mimic="free")
        assert any("mimics" in note for note in result.notes)
        model = pin.buildModelFromXML(MIMIC.sub("", text))
    else:
        result = import_urdf(path)
        model = pin.buildModelFromUrdf(str(path))
    assert Robot(result.description).dof == model.njoints - 1
    assert _compare(result, model) <= 1e-12


def _ur5() -> Path:
    found = [p for p in robot_data_urdfs() if p.name == "ur5_robot.urdf"]
    if not found:
        pytest.skip("example-robot-data is not installed")
    return found[0]


def test_urdf_to_acdm_to_urdf_round_trip() -> None:
    path = _ur5()
    result = import_urdf(path)
    robot = Robot(result.description)
    # world, base_link, the arm and ee_link; the ROS-Industrial frames base (beside the
    # arm on base_link) and tool0 (beside ee_link) are frames: a serial chain
    assert str(robot.expression) == "L⁰ · L¹ · R² · R³ · R⁴ · R⁵ · R⁶ · R⁷ · L⁸"
    assert {f.name for f in result.frames} == {"base", "tool0"}
    again = pin.buildModelFromXML(robot.to_urdf())
    original = pin.buildModelFromUrdf(str(path))
    assert list(again.names) == list(original.names)  # the URDF's joint names, in order
    d0, d1 = original.createData(), again.createData()
    bodies = [f.name for f in original.frames if f.type == pin.BODY]
    assert sorted(bodies) == sorted(f.name for f in again.frames if f.type == pin.BODY)
    for q in random_q(robot, 200, seed=6):
        qp = _pin_q(original, [result.joints[j] for j in robot.joint_names], q)
        pin.framesForwardKinematics(original, d0, qp)
        pin.framesForwardKinematics(again, d1, qp)
        for link in bodies:
            a = d0.oMf[original.getFrameId(link, pin.BODY)].homogeneous
            b = d1.oMf[again.getFrameId(link, pin.BODY)].homogeneous
            assert np.abs(a - b).max() <= 1e-12
    masses = {original.names[i]: original.inertias[i].mass for i in range(1, original.njoints)}
    assert masses["shoulder_pan_joint"] == pytest.approx(3.7)


@pytest.mark.parametrize("path", [pytest.param(p, id=p.stem) for p in ROBOT_FILES])
def test_acdm_to_urdf_to_acdm_round_trip(path: Path) -> None:
    robot = acdm.load(path)
    back = import_urdf(f"{robot.name}.urdf", text=robot.to_urdf())
    back_robot = Robot(back.description)
    assert back_robot.dof == robot.dof
    order = [back_robot.joint_names.index(back.instance_of_link(f"{n}_link"))
             for n in robot.joint_names]
    Q = random_q(robot, 300, seed=7)
    Qb = np.empty_like(Q)
    Qb[:, order] = Q * si_scale(robot)
    m = {"mm": 1e-3, "cm": 1e-2, "m": 1.0}[robot.units.length]
    ends = ["tool"] if robot.model.is_serial else [f"tool_{e}" for e in robot.end_effectors]
    for k, end in enumerate(ends):
        T = robot.fkine(Q, None if robot.model.is_serial else k)
        Tb = back_robot.fkine(Qb, back.instance_of_link(end))
        assert np.abs(Tb[:, :3, 3] - T[:, :3, 3] * m).max() <= 1e-12
        assert np.abs(Tb[:, :3, :3] - T[:, :3, :3]).max() <= 1e-12


def test_written_robot_and_catalog_files_load_back(tmp_path: Path) -> None:
    result = import_urdf(_ur5())
    files = write_robot_files(result.description, result.catalog.types, tmp_path)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        loaded = acdm.load(files.robot)
    assert loaded.expression == Robot(result.description).expression
    Q = random_q(loaded, 50, seed=8)
    assert np.abs(loaded.fkine_all(Q) - Robot(result.description).fkine_all(Q)).max() == 0.0
    assert loaded.limits == Robot(result.description).limits


BASE = """<robot name="r">
  <link name="a"/><link name="b"/>
  <joint name="j" type="revolute"><parent link="a"/><child link="b"/>
    <axis xyz="{axis}"/><origin xyz="{xyz}"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>"""


@pytest.mark.parametrize(("text", "error", "pattern"), [
    ("<robot><link name='a'>", UrdfError, "malformed XML"),
    (BASE.format(axis="0 0 0", xyz="0 0 0"), UrdfError, r"joint\[j\]\.axis.*zero axis"),
    (BASE.format(axis="0 0 1", xyz="0 nan 0"), UrdfError, r"joint\[j\].*not a finite number"),
    (BASE.format(axis="0 0 1", xyz="0 0").replace("", ""), UrdfError, "needs 3 numbers"),
    (BASE.replace('<child link="b"/>', '<child link="c"/>').format(axis="0 0 1", xyz="0 0 0"),
     UrdfError, "names link 'c', which is not defined"),
    ('<robot name="c"><link name="a"/><link name="b"/>'
     '<joint name="j1" type="fixed"><parent link="a"/><child link="b"/></joint>'
     '<joint name="j2" type="fixed"><parent link="b"/><child link="a"/></joint></robot>',
     UrdfError, "cycle"),
    ('<robot name="d"><link name="a"/><link name="a"/></robot>', UrdfError, "defined twice"),
    ('<robot name="p"><link name="a"/><link name="b"/><joint name="j" type="planar">'
     '<parent link="a"/><child link="b"/></joint></robot>', NotSupportedError, "planar"),
    ('<?xml version="1.0"?><!DOCTYPE r [<!ENTITY x "y">]><robot name="&x;"/>', UrdfError,
     "refused"),
])
def test_bad_urdfs_give_clear_errors(text: str, error: type[Exception], pattern: str) -> None:
    with pytest.raises(error, match=pattern):
        import_urdf("bad.urdf", text=text)


def test_error_names_the_line() -> None:
    text = BASE.format(axis="0 0 0", xyz="0 0 0")
    with pytest.raises(UrdfError) as info:
        import_urdf("bad.urdf", text=text)
    assert info.value.line == 4 and info.value.path == "bad.urdf"   # the <axis> element


def test_acdm_load_and_import_urdf_give_the_robot(tmp_path: Path) -> None:
    text = ('<robot name="p"><link name="base"/><link name="arm"/>'
            '<joint name="swing" type="revolute"><parent link="base"/><child link="arm"/>'
            '<origin xyz="0 0 1"/><axis xyz="0 1 0"/>'
            '<limit lower="-1" upper="1" effort="10" velocity="2"/></joint></robot>')
    path = tmp_path / "p.urdf"
    path.write_text(text, encoding="utf-8")
    robot = acdm.load(path)
    assert isinstance(robot, Robot) and robot.joint_names == ("R1",)
    assert robot.fkine([0.3])[:3, 3].tolist() == pytest.approx([0.0, 0.0, 1.0])
    result = import_urdf(path)  # the format reader: a description, no robot
    assert result.description == robot.description
    with pytest.raises(AttributeError, match=r"acdm\.import_urdf\(path\) \(\.robot\)"):
        result.robot  # noqa: B018 - the field of earlier versions says where it went
    imported = acdm.import_urdf(path)
    assert imported.robot is not None and imported.robot.description == robot.description
    assert imported.joints == result.joints and imported.notes == result.notes
