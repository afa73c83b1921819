"""The collision model: which pairs are checked, obstacles, the compiled tests against
coal itself, single and batched calls, reports, surveys, collision-free IK."""

from __future__ import annotations

from pathlib import Path

import coal
import numpy as np
import pytest
import yaml

import acdm
from acdm.algebra.parser import parse
from acdm.catalog import load_catalog
from acdm.catalog.parts import Shape, translation
from acdm.collision.model import MARGIN_M
from acdm.collision.survey import survey
from acdm.description import Binding, describe
from acdm.description.obstacles import Obstacle
from acdm.errors import ModelError, NotSupportedError
from acdm.io.obstacles import load_obstacles
from acdm.robot import Robot

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def three_joints() -> Robot:
    robot = acdm.load({"name": "three", "expression": "R1 · R2 · R3",
                       "modules": {f"R{k}": {"type": "Type3"} for k in (1, 2, 3)}})
    assert isinstance(robot, Robot)
    return robot


def test_the_adjacent_rule_checks_pairs_two_joints_apart() -> None:
    # Links: R1's housing is fixed to the base (-1); R1's head and R2's housing move with
    # joint 0; R2's head and R3's housing with 1; R3's head with 2.
    robot = three_joints()
    pairs = {frozenset(p) for p in robot.collision_model().pair_names}
    assert pairs == {frozenset(p) for p in [
        ("R1:housing", "R2:head"), ("R1:housing", "R3:housing"), ("R1:housing", "R3:head"),
        ("R1:head", "R3:head"), ("R2:housing", "R3:head")]}


def test_trees_count_joints_through_the_common_link() -> None:
    robot = acdm.load(EXAMPLES / "torso-two-arms.yaml")
    assert isinstance(robot, Robot)
    sm = robot.shape_model
    # The two arms hang on the torso (joint R1): R2 and R5 are one joint from R1 and two
    # from each other.
    names = robot.joint_names
    r2, r5, r1 = names.index("R2"), names.index("R5"), names.index("R1")
    assert sm.joints_between(r2, r5) == 2 and sm.joints_between(r1, r2) == 1
    assert sm.joints_between(-1, r2) == 2 and sm.joints_between(r5, r5) == 0


def sphere(name: str, r: float, xyz: tuple[float, float, float]) -> Obstacle:
    return Obstacle(name, Shape("sphere", (r,), translation(*xyz)), "mm")


def test_obstacles_from_the_file_and_from_the_call() -> None:
    robot = three_joints()
    home = np.zeros(3)
    tool = robot.fkine(home)[:3, 3]
    assert not robot.in_collision(home)
    assert robot.in_collision(home, obstacles=[sphere("ball", 30, tuple(tool))])
    assert not robot.in_collision(home, obstacles=[sphere("far", 30, (2000.0, 0, 0))])
    hits = [c for c in robot.collisions(home, obstacles=[sphere("ball", 30, tuple(tool))])
            if c.colliding]
    assert hits and all(c.b == "obstacle:ball" and c.distance < 0 for c in hits)
    # In the robot file (its own length unit); shapes fixed to the base are checked
    # against obstacles too: standing on the table touches it (no collision), sinking
    # into it is one.
    on_file = acdm.load({"name": "three", "expression": "R1 · R2 · R3", "units": {"length": "m"},
                         "modules": {f"R{k}": {"type": "Type3"} for k in (1, 2, 3)},
                         "obstacles": [{"name": "table", "shape": "box",
                                        "size": [1, 1, 0.02], "pose": {"xyz": [0, 0, -0.01]}},
                                       {"name": "ball", "shape": "sphere", "radius": 0.03,
                                        "pose": {"xyz": (tool / 1000).tolist()}}]})
    assert isinstance(on_file, Robot)
    cm = on_file.collision_model()
    assert ("R1:housing", "obstacle:table") in cm.pair_names
    assert ("R1:head", "obstacle:table") in cm.pair_names
    assert on_file.in_collision(home)
    assert {c.b for c in on_file.collisions(home) if c.colliding} == {"obstacle:ball"}
    table = [c for c in on_file.collisions(home) if c.a == "R1:housing"
             and c.b == "obstacle:table"]
    assert len(table) == 1 and abs(table[0].distance) < 1e-9  # touching
    sunk = Obstacle("slab", Shape("box", (1000.0, 1000.0, 20.0), translation(0, 0, -9)), "mm")
    assert robot.in_collision(home, obstacles=[sunk])  # 1 mm into the base's housing
    hits = {(c.a, c.b) for c in robot.collisions(home, obstacles=[sunk]) if c.colliding}
    assert ("R1:housing", "obstacle:slab") in hits


def test_obstacle_files(tmp_path: Path) -> None:
    path = tmp_path / "cell.yaml"
    path.write_text(yaml.safe_dump({"name": "task", "units": {"length": "cm"}, "targets": [],
                                    "obstacles": [{"shape": "cylinder", "radius": 5,
                                                   "length": 100, "pose": {
                                                       "xyz": [50, 0, 50],
                                                       "rpy": [0, "90 deg", 0]}}]}))
    (o,) = load_obstacles(path, unit="mm")
    assert o.name == "obstacle1" and o.shape.dims == (50.0, 1000.0)
    np.testing.assert_allclose(o.shape.matrix()[:3, 3], [500, 0, 500], atol=1e-12)
    np.testing.assert_allclose(o.shape.matrix()[:3, 2], [1, 0, 0], atol=1e-15)
    for bad, where in (({"shape": "box"}, "size"), ({"shape": "sphere", "radius": -1}, "radius"),
                       ({"shape": "box", "size": [1, 1, 1], "radius": 2}, "radius"),
                       ({"shape": "mesh", "file": "../x.stl"}, "file")):
        with pytest.raises(acdm.errors.RobotFileError) as info:
            load_obstacles({"obstacles": [bad]})
        assert info.value.key_path == ("obstacles", 0, where)


def with_shapes() -> Robot:
    """A one-joint robot whose moving head is a sphere and whose housing a box."""
    catalog = {"modules": {"Ball": {
        "kind": "R", "envelope": [100, 100, 200], "layout": "box", "mass": 1.0,
        "joint": {"axis": [1, 0, 0], "point": [0, 0, 50], "range": [-3, 3],
                  "max_speed": 1, "rated_torque": 10, "peak_torque": 20},
        "geometry": [{"shape": "box", "size": [100, 100, 50], "pose": {"xyz": [0, 0, 25]}},
                     {"shape": "sphere", "radius": 60, "pose": {"xyz": [0, 0, 150]},
                      "moving": True},
                     {"shape": "box", "size": [40, 80, 120], "pose": {"xyz": [0, 90, 160]},
                      "moving": True}]}}}
    cat = load_catalog(catalog)
    return Robot(describe("ball", parse("R1"), {"R1": Binding(type="Ball")}, cat))


@pytest.mark.parametrize("seed", [0, 1])
def test_the_compiled_decisions_are_coals(seed: int) -> None:
    """Robot shapes (a box, a sphere) against random boxes, spheres and cylinders: every
    pair's answer (compiled or coal's) equals coal's own on that pair, at 400 random q
    with 12 random obstacles; pairs decided by the compiled tests are coal's too, and
    those it left to coal were within the margin or not both boxes/spheres."""
    robot = with_shapes()
    rng = np.random.default_rng(seed)
    obstacles = []
    for k in range(12):
        kind = ("box", "sphere", "cylinder")[k % 3]
        dims = (tuple(rng.uniform(20, 120, 3)) if kind == "box" else (rng.uniform(10, 70),)
                if kind == "sphere" else (rng.uniform(10, 60), rng.uniform(20, 150)))
        R = np.linalg.qr(rng.normal(size=(3, 3)))[0]
        R *= np.sign(np.linalg.det(R))
        T = np.eye(4)
        T[:3, :3], T[:3, 3] = R, rng.uniform(-250, 250, 3) + np.array([0.0, 0.0, 150.0])
        obstacles.append(Obstacle(f"o{k}", Shape(kind, dims, T), "mm"))  # type: ignore[arg-type]
    cm = robot.collision_model(obstacles)
    assert cm.pairs.shape[0] == 3 * 12  # the housing, the moving sphere and box: each obstacle
    Q = rng.uniform(-3, 3, (400, 1))
    ours = cm.pair_collisions(Q)
    flags = cm.candidates(Q)
    poses = cm.poses(Q).reshape(400, -1, 3, 4)
    geoms = cm._geometry()
    request = coal.CollisionRequest(coal.CollisionRequestFlag.NO_REQUEST, 1)
    decided = 0
    for n in range(Q.shape[0]):
        for k, (i, j) in enumerate(cm.pairs):
            ti = coal.Transform3s(np.array(poses[n, i, :, :3]), poses[n, i, :, 3] * 1e-3)
            tj = coal.Transform3s(np.array(poses[n, j, :, :3]), poses[n, j, :, 3] * 1e-3)
            theirs = coal.collide(geoms[i], ti, geoms[j], tj, request, coal.CollisionResult())
            assert bool(ours[n, k]) == bool(theirs)
            if flags[n, k] != 1:
                decided += 1
                assert bool(flags[n, k] == 2) == bool(theirs)
    assert decided > 0.8 * ours.size  # the compiled tests settle most pairs
    assert ours.any() and not ours.all()
    assert cm.margin * 1e-3 == MARGIN_M


def test_single_and_batched_calls_agree_and_check_their_input() -> None:
    robot = acdm.load(EXAMPLES / "paper-6dof.yaml")
    assert isinstance(robot, Robot)
    Q = np.random.default_rng(3).uniform(*robot.qlim, (300, 6))
    batch = robot.in_collision(Q)
    assert batch.dtype == bool and batch.shape == (300,) and 0 < batch.sum() < 300
    assert [robot.in_collision(q) for q in Q] == batch.tolist()
    assert [robot.in_collision(q.tolist()) for q in Q[:20]] == batch[:20].tolist()
    assert robot.in_collision(Q[:1]).shape == (1,)
    with pytest.raises(ModelError, match="6 joint values"):
        robot.in_collision(np.zeros(5))
    with pytest.raises(ModelError, match="finite"):
        robot.in_collision(np.array([0, 0, np.nan, 0, 0, 0]))
    with pytest.raises(ModelError, match="finite"):
        robot.in_collision(np.array([[0, 0, np.inf, 0, 0, 0]]))
    with pytest.raises(ModelError, match="one q of shape"):
        robot.collisions(Q)
    contacts = robot.collisions(Q[int(np.argmax(batch))])
    colliding = [c for c in contacts if c.colliding]
    assert colliding and contacts[:len(colliding)] == tuple(colliding)  # colliding first
    assert all(c.distance <= 1e-9 for c in colliding)
    free = [c.distance for c in contacts if not c.colliding]
    assert free == sorted(free) and all(d > 0 for d in free)


def test_survey_is_reproducible_and_counts_pairs() -> None:
    robot = acdm.load(EXAMPLES / "paper-6dof.yaml")
    assert isinstance(robot, Robot)
    cm = robot.collision_model()
    a = survey(cm, robot.qlim, samples=3000, seed=5, progress=False)
    b = survey(cm, robot.qlim, samples=3000, seed=5, progress=False)
    assert a == b and 0 < a.share < 1 and a.samples == 3000
    Q = np.random.default_rng(5).uniform(*robot.qlim, (3000, 6))
    assert a.colliding == int(robot.in_collision(Q).sum())
    assert sum(n for _, n in a.pairs) >= a.colliding
    with pytest.raises(ModelError):
        survey(cm, robot.qlim, samples=0)


def test_collision_free_ik() -> None:
    robot = acdm.load(EXAMPLES / "paper-6dof.yaml")
    assert isinstance(robot, Robot)
    Q = np.random.default_rng(1).uniform(*robot.qlim, (400, 6))
    Q = Q[robot.in_collision(Q)]
    found = 0
    for q in Q[:8]:
        T = robot.fkine(q)
        plain = robot.ikine(T, q0=q, restarts=0)
        assert plain.success and robot.in_collision(plain.q)  # starts on a colliding one
        free = robot.ikine(T, q0=q, restarts=0, collision_free=True)
        if free.success:
            found += 1
            assert not robot.in_collision(free.q) and "collision-free" in free.reason
            np.testing.assert_allclose(robot.fkine(free.q), T, atol=1e-5)
        else:
            assert "no collision-free solution" in free.reason
            assert robot.in_collision(free.q)
    assert found >= 3
    # An obstacle around the target's tool: every solution collides, and it says so.
    home = np.zeros(6)
    ball = sphere("ball", 60, tuple(robot.fkine(home)[:3, 3]))
    result = robot.ikine(robot.fkine(home), collision_free=True, obstacles=[ball],
                         attempts=4)
    assert not result.success and "no collision-free solution" in result.reason


def test_closed_chains_are_refused() -> None:
    import argparse

    from acdm.cli.robot_args import collision_robot

    robot = acdm.load(EXAMPLES / "five-bar.yaml")
    with pytest.raises(NotSupportedError, match="serial robots and trees"):
        collision_robot(argparse.Namespace(obstacles=None), robot)


def test_a_box_into_the_base_housing_collides_at_every_q() -> None:
    """The IMPROV arm's PB21 housing (N2:21_body_1, a cylinder fixed to the base) with a
    box 1 mm into its side: every configuration collides (as in Timor); 1 mm away, that
    pair never does."""
    robot = acdm.load(EXAMPLES / "improv-6dof.yaml")
    assert isinstance(robot, Robot)
    cm = robot.collision_model()
    k = cm.names.index("N2:21_body_1")
    assert cm.link[k] == -1 and cm._shapes[k].kind == "cylinder"
    W = cm.poses(cm.q_array(np.zeros(robot.dof)))[0, k].reshape(3, 4)
    radius = cm._shapes[k].dims[0]
    Q = np.random.default_rng(8).uniform(*robot.qlim, (300, robot.dof))
    for gap, expected in ((-1.0, True), (1.0, False)):
        centre = W[:, 3] + W[:, 0] * (radius + 25.0 + gap)  # a 50 mm box beside it
        box = Obstacle("box", Shape("box", (50.0, 50.0, 20.0), translation(*centre)), "mm")
        with_box = robot.collision_model([box])
        column = with_box.pair_names.index(("N2:21_body_1", "obstacle:box"))
        assert (with_box.pair_collisions(Q)[:, column] == expected).all()
        if expected:
            assert robot.in_collision(Q, obstacles=[box]).all()
