"""Penetrations of meshes are never missed, and the touching rule per pair type.

coal 3.0.3 asked without contacts (pinocchio's default request) misses shape–mesh
penetrations: a cylinder 1 µm into a face of the IMPROV L2 mesh was missed 23 times in
150 random poses (the first and the last test fail with that request). acdm asks pairs
with a mesh with contacts (:func:`acdm.collision.geometry.coal_request`).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import acdm
from acdm.catalog.meshes import read_mesh
from acdm.catalog.parts import Shape
from acdm.description.obstacles import Obstacle
from acdm.robot import Robot

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
Array = np.ndarray


def improv() -> Robot:
    robot = acdm.load(EXAMPLES / "improv-6dof.yaml")
    assert isinstance(robot, Robot)
    return robot


def rotation(rng: np.random.Generator) -> Array:
    R = np.linalg.qr(rng.normal(size=(3, 3)))[0]
    return R * np.sign(np.linalg.det(R))


def cylinder_support(R: Array, radius: float, length: float, d: Array) -> Array:
    """The point of a centred cylinder (axis ``R[:, 2]``) farthest along ``d``."""
    z = R[:, 2]
    radial = d - (d @ z) * z
    n = np.linalg.norm(radial)
    return np.sign(d @ z) * length / 2 * z + (radius * radial / n if n > 1e-12 else 0.0)


def mesh_in_world(robot: Robot, name: str, q: Array) -> tuple[Array, Array]:
    """Vertices (world, mm) and faces of the mesh shape ``name`` at ``q``."""
    cm = robot.collision_model()
    k = cm.names.index(name)
    shape = cm._shapes[k]
    assert shape.kind == "mesh" and shape.mesh is not None
    mesh = read_mesh(shape.mesh)
    W = cm.poses(cm.q_array(q))[0, k].reshape(3, 4)
    V = (mesh.vertices * np.array(shape.dims)) @ W[:, :3].T + W[:, 3]
    return V, mesh.faces


def pose(R: Array, t: Array) -> Array:
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = R, t
    return T


def into_faces(robot: Robot, depth_mm: float, n: int, seed: int) -> list[Obstacle]:
    """``n`` cylinders (r 10 mm, 30 mm long), each ``depth_mm`` through a random point of
    a random face of L5's mesh (L2) from a random side, at a random orientation."""
    rng = np.random.default_rng(seed)
    V, F = mesh_in_world(robot, "L5:5", np.zeros(robot.dof))
    out = []
    for k in range(n):
        a, b, c = V[F[rng.integers(F.shape[0])]]
        normal = np.cross(b - a, c - a)
        normal /= np.linalg.norm(normal) * (1 if rng.random() < 0.5 else -1)
        p = rng.dirichlet([3, 3, 3]) @ np.array([a, b, c])
        R = rotation(rng)
        centre = p - depth_mm * normal - cylinder_support(R, 10.0, 30.0, -normal)
        out.append(Obstacle(f"c{k}", Shape("cylinder", (10.0, 30.0), pose(R, centre)), "mm"))
    return out


def test_a_cylinder_1um_into_a_mesh_is_never_missed() -> None:
    robot = improv()
    obstacles = into_faces(robot, 1e-3, 150, seed=0)
    cm = robot.collision_model(obstacles)
    hits = cm.pair_collisions(cm.q_array(np.zeros(robot.dof)))[0]
    names = cm.pair_names
    mine = [hits[k] for k, (a, b) in enumerate(names) if a == "L5:5" and b[:9] == "obstacle:"]
    assert len(mine) == 150 and all(mine)
    for obstacle in obstacles[:10]:  # and one at a time, through the single call
        assert robot.in_collision(np.zeros(robot.dof), obstacles=[obstacle])


def test_a_box_1mm_into_the_l2_mesh_collides() -> None:
    robot = improv()
    q = np.zeros(robot.dof)
    V, _ = mesh_in_world(robot, "L5:5", q)
    top = V[np.argmax(V[:, 0])]  # L2's vertex farthest along x: the box's face 1 mm behind
    box = Obstacle("box", Shape("box", (20.0, 20.0, 20.0),
                                pose(np.eye(3), top + np.array([9.0, 0.0, 0.0]))), "mm")
    assert robot.in_collision(q, obstacles=[box])
    (hit,) = [c for c in robot.collisions(q, obstacles=[box])
              if (c.a, c.b) == ("L5:5", "obstacle:box")]
    assert hit.colliding and hit.distance < -0.5
    away = Obstacle("box", Shape("box", (20.0, 20.0, 20.0),
                                 pose(np.eye(3), top + np.array([10.1, 0.0, 0.0]))), "mm")
    (near,) = [c for c in robot.collisions(q, obstacles=[away])
               if (c.a, c.b) == ("L5:5", "obstacle:box")]
    assert not near.colliding and near.distance == pytest.approx(0.1, abs=1e-3)


@pytest.mark.parametrize("depth_mm, colliding", [(3e-3, True), (0.5e-3, False),
                                                 (-3e-3, False)])
def test_the_touching_rule_of_primitives(depth_mm: float, colliding: bool) -> None:
    """A cylinder pushed into a face of the base's cylinder (PB21's first body, fixed to
    the base) by 3 µm collides; by 0.5 µm (touching, within 1 µm) it does not."""
    robot = improv()
    cm = robot.collision_model()
    k = cm.names.index("N2:21_body_1")
    assert cm._shapes[k].kind == "cylinder"
    W = cm.poses(cm.q_array(np.zeros(robot.dof)))[0, k].reshape(3, 4)
    radius, length = cm._shapes[k].dims
    rng = np.random.default_rng(4)
    for _ in range(20):  # against the curved side, from random directions
        phi, h = rng.uniform(0, 2 * np.pi), rng.uniform(-0.3, 0.3) * length
        normal = W[:, :3] @ np.array([np.cos(phi), np.sin(phi), 0.0])
        p = W[:, :3] @ np.array([radius * np.cos(phi), radius * np.sin(phi), h]) + W[:, 3]
        R = rotation(rng)
        centre = p - depth_mm * normal - cylinder_support(R, 5.0, 10.0, -normal)
        o = Obstacle("o", Shape("cylinder", (5.0, 10.0), pose(R, centre)), "mm")
        (pair,) = [c for c in robot.collisions(np.zeros(robot.dof), obstacles=[o])
                   if (c.a, c.b) == ("N2:21_body_1", "obstacle:o")]
        assert pair.colliding == colliding


def test_a_mesh_that_touches_collides() -> None:
    """Meshes take no tolerance: 0.5 µm into a face is a collision."""
    robot = improv()
    obstacles = into_faces(robot, 0.5e-3, 40, seed=1)
    cm = robot.collision_model(obstacles)
    hits = cm.pair_collisions(cm.q_array(np.zeros(robot.dof)))[0]
    mine = [hits[k] for k, (a, b) in enumerate(cm.pair_names)
            if a == "L5:5" and b[:9] == "obstacle:"]
    assert len(mine) == 40 and all(mine)
