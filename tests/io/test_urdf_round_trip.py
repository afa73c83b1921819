"""A ROS URDF through acdm and back: names, package:// meshes, frames (issues 30, 31).

The fixture ``examples/ros/tiny_arm_description`` is a small ROS package in the
ROS-Industrial layout (KUKA-style names, STL meshes by ``package://`` and by a relative
path, a COLLADA mesh and a mesh of a missing package)."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

import acdm
from acdm.io.mjcf_files import write_mjcf
from acdm.io.robot_writer import write_robot_files
from acdm.io.urdf_export import write_urdf
from acdm.io.urdf_import import import_urdf
from acdm.robot import Robot

pin = pytest.importorskip("pinocchio")

DATA = Path(__file__).resolve().parents[2] / "examples" / "ros"
URDF = DATA / "tiny_arm_description" / "urdf" / "tiny_arm.urdf"
NAMES = re.compile(r'<(link|joint) name="([^"]*)"')


def _names(text: str) -> tuple[set[str], set[str]]:
    found = NAMES.findall(text)
    return {n for k, n in found if k == "link"}, {n for k, n in found if k == "joint"}


def _imported(tmp_path: Path) -> Robot:
    """The fixture imported and written as robot files, loaded back."""
    result = import_urdf(URDF, package_paths=[DATA])
    files = write_robot_files(result.description, result.catalog.types, tmp_path / "robot")
    robot = acdm.load(files.robot)
    assert isinstance(robot, Robot)
    return robot


def _fk_all(model, q: np.ndarray) -> dict[str, np.ndarray]:  # type: ignore[no-untyped-def]
    data = model.createData()
    pin.framesForwardKinematics(model, data, q)
    return {f.name: data.oMf[i].homogeneous.copy() for i, f in enumerate(model.frames)
            if f.type in (pin.BODY, pin.FIXED_JOINT, pin.JOINT)}


def test_names_and_fk_survive_import_and_export(tmp_path: Path) -> None:
    robot = _imported(tmp_path)
    assert str(robot.expression) == "L⁰ · R¹ · R² · R³ · L⁴"  # serial: no --ee needed
    write_urdf(robot.description, tmp_path / "out" / "tiny_arm.urdf")
    exported = (tmp_path / "out" / "tiny_arm.urdf").read_text(encoding="utf-8")
    assert _names(exported) == _names(URDF.read_text(encoding="utf-8"))
    original = pin.buildModelFromUrdf(str(URDF))
    again = pin.buildModelFromUrdf(str(tmp_path / "out" / "tiny_arm.urdf"))
    assert list(again.names) == list(original.names)  # joints, in the same order
    rng = np.random.default_rng(31)
    for _ in range(50):
        q = rng.uniform(original.lowerPositionLimit, original.upperPositionLimit)
        a, b = _fk_all(original, q), _fk_all(again, q)
        assert set(a) == set(b)
        for name, T in a.items():
            assert np.abs(b[name] - T).max() <= 1e-12 * max(1.0, float(np.abs(T).max())), name


def test_mjcf_has_the_names_and_a_geom_per_kept_shape(tmp_path: Path) -> None:
    mujoco = pytest.importorskip("mujoco")
    robot = _imported(tmp_path)
    path = tmp_path / "out" / "tiny_arm.xml"
    files = write_mjcf(robot.description, path)
    model = mujoco.MjModel.from_xml_path(str(path))
    # base_link mesh (visual + collision), link_1 mesh + cylinder, link_2 collision mesh
    # (its .dae visual dropped), link_3 visual mesh (its collision's package is missing)
    assert model.ngeom == 6
    assert model.nmesh == 4 and len(files) == 1 + 4
    bodies = {model.body(i).name for i in range(1, model.nbody)}
    assert bodies == {"base_link", "link_1", "link_2", "link_3", "tool0", "base", "flange"}
    joints = {model.joint(i).name for i in range(model.njnt)}
    assert joints == {"joint_a1", "joint_a2", "joint_a3"}
    data = mujoco.MjData(model)
    q = np.array([0.3, -0.7, 1.1])
    data.qpos[:] = q
    mujoco.mj_kinematics(model, data)
    T = robot.fkine(q)
    assert np.abs(data.body("tool0").xpos - T[:3, 3]).max() <= 1e-12


def test_meshes_are_copied_and_dropped_ones_are_said(tmp_path: Path) -> None:
    result = import_urdf(URDF, package_paths=[DATA])
    kept = sorted(Path(m).name for m in result.meshes)
    assert kept == ["base.stl", "link_1.stl", "link_2.stl", "link_3.stl"]
    dropped = {(d.link, d.role): d.reason for d in result.dropped}
    assert set(dropped) == {("link_2", "visual"), ("link_3", "collision")}
    assert "COLLADA (.dae) meshes are not supported" in dropped[("link_2", "visual")]
    assert "package 'missing_description' was not found" in dropped[("link_3", "collision")]
    notes = " ".join(result.notes)
    assert "link_2: visual link_2.dae" in notes and "link_3: collision link_3.stl" in notes
    files = write_robot_files(result.description, result.catalog.types, tmp_path)
    assert sorted(p.parent.name for p in files.meshes) == ["meshes"] * 4
    text = files.catalog.read_text(encoding="utf-8")
    assert all(f"file: meshes/{p.name}" in text for p in files.meshes)


def test_without_the_package_path_every_package_mesh_is_dropped_with_a_note(
        monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("ROS_PACKAGE_PATH", raising=False)
    result = import_urdf(URDF)
    assert [Path(m).name for m in result.meshes] == ["link_3.stl"]  # the relative path
    assert any("package 'tiny_arm_description' was not found" in n and "--package-path" in n
               for n in result.notes)
    monkeypatch.setenv("ROS_PACKAGE_PATH", str(DATA))
    assert len(import_urdf(URDF).meshes) == 4


def test_ros_industrial_frames_are_not_end_effectors() -> None:
    result = import_urdf(URDF, package_paths=[DATA])
    robot = Robot(result.description)
    assert robot.model.is_serial and result.links["L4"] == "tool0"
    frames = {f.name: (f.parent, f.joint) for f in result.frames}
    assert frames == {"base": ("L0", "base_link-base"), "flange": ("R3", "joint_a3-flange")}
    assert any("'base' (on 'base_link')" in n and "frames, not end effectors" in n
               for n in result.notes)
    assert any("'tool0' stays the end effector of the frames 'flange', 'tool0' on 'link_3'" in n
               for n in result.notes)


def test_a_robot_file_without_names_exports_the_derived_names(tmp_path: Path) -> None:
    result = import_urdf(URDF, package_paths=[DATA])
    files = write_robot_files(result.description, result.catalog.types, tmp_path)
    text = files.robot.read_text(encoding="utf-8")
    start, end = text.index("names:"), text.index("frames:")
    bare = re.sub(r"frames:\n(  .*\n)+", "", text[:start] + text[end:])
    (tmp_path / "bare.yaml").write_text(bare, encoding="utf-8")
    links, joints = _names(acdm.load(tmp_path / "bare.yaml").to_urdf())
    assert {"base_link", "R1_link", "L4_link", "tool"} <= links and "link_1" not in links
    assert {"R1", "R2", "R3"} <= joints


ROUNDED = """<robot name="rounded">
  <link name="a"/><link name="b"/><link name="c"/><link name="d"/>
  <joint name="j1" type="revolute"><parent link="a"/><child link="b"/><origin xyz="0 0 0.4"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="b"/><child link="c"/>
    <origin xyz="0.0014 0 0" rpy="1.5708 0 1.5708"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j3" type="revolute"><parent link="c"/><child link="d"/><origin xyz="0.455 0 0"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>"""


def test_rounded_angles_give_a_snapped_dh_table_and_a_note() -> None:
    result = import_urdf("rounded.urdf", text=ROUNDED)
    (note,) = [n for n in result.notes if n.startswith("derived D-H table")]
    assert "a_1 = 5.142487145e-09 to 0" in note and "FK differs" in note
    table = Robot(result.description).dh_table()
    assert table.rows[1].a == 0.0 and table.notes and note.endswith(table.notes[0])
    # the robot itself is the URDF's, unchanged: the exact table has the tiny value
    from acdm.kinematics.dh import derive_mdh
    exact = derive_mdh(Robot(result.description).model.chain(), "m")
    assert exact.rows[1].a == pytest.approx(5.142487e-9, rel=1e-6)


def test_the_package_api_takes_package_paths() -> None:
    found = acdm.import_urdf(URDF, package_paths=[DATA])
    assert found.robot is not None and len(found.meshes) == 4
    assert found.robot.description.names == import_urdf(URDF).description.names


def test_a_mirrored_mesh_is_dropped_with_a_note() -> None:
    text = URDF.read_text(encoding="utf-8").replace(
        'link_1.stl"/>', 'link_1.stl" scale="1 -1 1"/>')
    result = import_urdf(URDF, text=text, package_paths=[DATA])
    (d,) = [d for d in result.dropped if d.link == "link_1"]
    assert d.role == "visual" and "mirrors or flattens it" in d.reason
