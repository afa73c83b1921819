"""URDF export, checked with pinocchio and yourdfpy on every example robot."""

from __future__ import annotations

import io

import numpy as np
import pytest

import acdm
from acdm.errors import NotSupportedError
from tests.io.interop import ROBOT_FILES, metres, random_q, si_scale, tools

pin = pytest.importorskip("pinocchio")
yourdfpy = pytest.importorskip("yourdfpy")

ROBOTS = [pytest.param(p, id=p.stem) for p in ROBOT_FILES]


def _pin_model(robot: acdm.Robot):  # type: ignore[no-untyped-def]
    model = pin.buildModelFromXML(robot.to_urdf())
    idx = [model.joints[model.getJointId(n)].idx_q for n in robot.joint_names]
    return model, idx


@pytest.mark.parametrize("path", ROBOTS)
def test_pinocchio_fk_matches_at_1000_random_q(path) -> None:  # type: ignore[no-untyped-def]
    robot = acdm.load(path)
    model, idx = _pin_model(robot)
    assert model.nq == robot.dof
    data = model.createData()
    Q = random_q(robot, 1000)
    scale, m = si_scale(robot), metres(robot)
    worst = 0.0
    expected = {name: robot.fkine(Q, ee) for name, ee in tools(robot)}
    frames = {name: model.getFrameId(name) for name, _ in tools(robot)}
    for i, q in enumerate(Q):
        qp = np.zeros(model.nq)
        qp[idx] = q * scale
        pin.framesForwardKinematics(model, data, qp)
        for name, T in expected.items():
            P = data.oMf[frames[name]].homogeneous
            worst = max(worst, float(np.abs(P[:3, 3] - T[i, :3, 3] * m).max()),
                        float(np.abs(P[:3, :3] - T[i, :3, :3]).max()))
    assert worst <= 1e-12


@pytest.mark.parametrize("path", ROBOTS)
def test_pinocchio_gravity_matches_acdm_dynamics(path) -> None:  # type: ignore[no-untyped-def]
    robot = acdm.load(path)
    model, idx = _pin_model(robot)
    model.gravity.linear = np.array([0.0, 0.0, -9.80665])
    data = model.createData()
    for q in random_q(robot, 20, seed=3):
        qp = np.zeros(model.nq)
        qp[idx] = q * si_scale(robot)
        g = pin.computeGeneralizedGravity(model, data, qp)[idx]
        np.testing.assert_allclose(g, robot.gravload(q), rtol=1e-12, atol=1e-9)


@pytest.mark.parametrize("path", ROBOTS)
def test_yourdfpy_loads_and_fk_matches(path) -> None:  # type: ignore[no-untyped-def]
    robot = acdm.load(path)
    urdf = yourdfpy.URDF.load(io.BytesIO(robot.to_urdf().encode()), load_meshes=False,
                              build_scene_graph=True, load_collision_meshes=False)
    order = [urdf.actuated_joint_names.index(n) for n in robot.joint_names]
    assert sorted(urdf.actuated_joint_names) == sorted(robot.joint_names)
    Q = random_q(robot, 1000, seed=1)
    scale, m = si_scale(robot), metres(robot)
    worst = 0.0
    for name, ee in tools(robot):
        T = robot.fkine(Q, ee)
        for i, q in enumerate(Q):
            cfg = np.zeros(len(order))
            cfg[order] = q * scale
            urdf.update_cfg(cfg)
            P = urdf.get_transform(name, "base_link")
            worst = max(worst, float(np.abs(P[:3, 3] - T[i, :3, 3] * m).max()),
                        float(np.abs(P[:3, :3] - T[i, :3, :3]).max()))
    assert worst <= 1e-12


def test_links_carry_catalog_mass_limits_and_shapes() -> None:
    robot = acdm.load(ROBOT_FILES[0].parent / "scara-4dof.yaml")
    urdf = yourdfpy.URDF.load(io.BytesIO(robot.to_urdf().encode()), load_meshes=False,
                              build_scene_graph=False, load_collision_meshes=False)
    for inst in robot.instances:
        mt = inst.module_type
        assert mt is not None
        link = urdf.link_map[f"{inst.name}_link"]
        assert link.inertial.mass == mt.mass.mass_kg
        X, Y, H = np.array(mt.envelope) / 1000
        for shapes in (link.visuals, link.collisions):
            own = {v.name: v.geometry.box.size for v in shapes}
            if inst.kind.value == "L":  # a link: one box of its envelope, on its own link
                np.testing.assert_allclose(own[f"{inst.name}:link"], [X, Y, H], rtol=0,
                                           atol=1e-15)
                continue
            h = min(X, H)  # the moving head on the module's link, the housing on its parent
            np.testing.assert_allclose(own[f"{inst.name}:head"], [X, Y, h], rtol=0, atol=1e-15)
            parent = urdf.link_map[urdf.joint_map[inst.name].parent]
            theirs = {v.name: v.geometry.box.size for v in (
                parent.visuals if shapes is link.visuals else parent.collisions)}
            np.testing.assert_allclose(theirs[f"{inst.name}:housing"], [X, Y, H - h], rtol=0,
                                       atol=1e-15)
    r1 = urdf.joint_map["R1"]
    assert r1.type == "revolute" and r1.limit.effort == 1300.0     # Type1 peak torque
    assert r1.limit.velocity == pytest.approx(35 * 2 * np.pi / 60, rel=1e-15)
    d3 = urdf.joint_map["D3"]
    assert d3.type == "prismatic" and (d3.limit.lower, d3.limit.upper) == (0.0, 0.15)
    assert d3.limit.velocity == pytest.approx(0.5) and d3.limit.effort == 1000.0
    heads = {v.name: v for v in urdf.link_map["R1_link"].visuals}
    assert heads["R1:head"].geometry.box.size.tolist() == [0.146, 0.146, 0.146]
    housing = {v.name: v for v in urdf.link_map["base_link"].visuals}["R1:housing"]
    assert housing.geometry.box.size.tolist() == [0.146, 0.146, 0.147]
    np.testing.assert_allclose(housing.origin, np.array([[1, 0, 0, 0], [0, 1, 0, 0],
                                                         [0, 0, 1, 0.0735], [0, 0, 0, 1.0]]),
                               rtol=0, atol=1e-15)


@pytest.mark.parametrize("path", ROBOTS)
def test_every_shape_is_where_acdm_puts_it(path) -> None:  # type: ignore[no-untyped-def]
    """World pose of every URDF visual and collision shape (yourdfpy) equals acdm's, at
    random q, for every example robot (its size too)."""
    robot = acdm.load(path)
    urdf = yourdfpy.URDF.load(io.BytesIO(robot.to_urdf().encode()), load_meshes=False,
                              build_scene_graph=True, load_collision_meshes=False)
    order = [urdf.actuated_joint_names.index(n) for n in robot.joint_names]
    sm = robot.shape_model
    ours = {(s.role, s.name): s for s in sm.shapes}
    m = metres(robot)
    counted = 0
    for q in random_q(robot, 5, seed=4):
        cfg = np.zeros(len(order))
        cfg[order] = q * si_scale(robot)
        urdf.update_cfg(cfg)
        poses = dict(zip(((s.role, s.name) for s in sm.shapes),
                         sm.world_poses(robot.model, q), strict=True))
        seen = set()
        for name, link in urdf.link_map.items():
            F = urdf.get_transform(name, "base_link")
            for role, items in (("visual", link.visuals), ("collision", link.collisions)):
                for v in items:
                    key = (role, v.name)
                    seen.add(key)
                    P = F @ v.origin
                    np.testing.assert_allclose(P[:3, :3], poses[key][:3, :3], rtol=0,
                                               atol=1e-12)
                    np.testing.assert_allclose(P[:3, 3], poses[key][:3, 3] * m, rtol=0,
                                               atol=1e-12)
                    g = v.geometry
                    dims = (g.box.size if g.box is not None else [g.cylinder.radius,
                            g.cylinder.length] if g.cylinder is not None else
                            [g.sphere.radius] if g.sphere is not None else g.mesh.scale)
                    np.testing.assert_allclose(dims, np.array(ours[key].shape.dims) * m,
                                               rtol=1e-15, atol=1e-15)
                    counted += 1
        assert seen == set(ours)
    assert counted > 0


def test_trees_export_as_trees() -> None:
    robot = acdm.load(ROBOT_FILES[0].parent / "torso-two-arms.yaml")
    model = pin.buildModelFromXML(robot.to_urdf())
    assert model.nq == 7
    assert model.existFrame("tool_R4") and model.existFrame("tool_R7")
    parent = {model.names[i]: model.names[model.parents[i]] for i in range(1, model.njoints)}
    assert parent["R2"] == "R1" and parent["R5"] == "R1"      # both arms hang on the torso


def test_export_is_deterministic() -> None:
    first = acdm.load(ROBOT_FILES[0]).to_urdf()
    again = acdm.load(ROBOT_FILES[0]).to_urdf()
    assert first == again and first.encode() == again.encode()


def test_closed_chain_is_refused_with_a_clear_error() -> None:
    robot = acdm.load(
        {"name": "loop", "expression": "L1 · (R2 · R3 + R4 · R5) · L6",
         "actuated": ["R2", "R4"],
         "modules": {n: {"type": "Type3"} for n in ("R2", "R3", "R4", "R5")}
         | {"L1": {"type": "Link100"}, "L6": {"type": "Link100"}}})
    assert isinstance(robot, acdm.ParallelRobot)
    with pytest.raises(NotSupportedError, match=r"closed chain.*URDF holds kinematic trees"
                       r".*export it to MJCF instead"):
        robot.to_urdf()
    assert "<equality>" in robot.to_mjcf()


def test_unknown_limits_are_never_written_as_zero() -> None:
    """A D-H-only robot's ratings are unknown: the URDF says 1e12 (what acdm's import
    reads back as unknown), never 0, which pinocchio reads as a joint that cannot move."""
    from acdm.io.urdf_import import UNRATED

    robot = acdm.load({"name": "bare", "expression": "R1 · R2",
                       "modules": {"R1": {"kind": "R", "dh": {"d": 100}},
                                   "R2": {"kind": "R", "dh": {"a": 100}}}})
    text = robot.to_urdf()
    assert 'effort="0"' not in text and 'velocity="0"' not in text
    assert text.count(f'effort="{UNRATED:.0f}"') == 2
