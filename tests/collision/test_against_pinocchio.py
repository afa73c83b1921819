"""acdm's collision checks equal pinocchio's computeCollisions on the exported URDF.

For three robots (IMPROV, geometric primitives, the paper's robot with its envelope
shapes) at 1,000 random configurations: the URDF is written with its meshes, pinocchio
builds its model and collision geometry from it, the pairs are pinocchio's
``addAllCollisionPairs`` minus those the module database's rule leaves out, in
pinocchio's own joint tree (``rigid_via_joint``: those at most one joint apart;
``via_joint``: also those one joint apart in one module),
and the colliding pairs must be the same, pair for pair, configuration for
configuration, with the same requests.
"""

from __future__ import annotations

import warnings
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

import acdm
from acdm.collision.model import CONTACT_TOLERANCE_M
from acdm.io.urdf_export import write_urdf
from acdm.robot import Robot

pin = pytest.importorskip("pinocchio")

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
N_Q = 1000


def load(name: str) -> Robot:
    robot = acdm.load(EXAMPLES / f"{name}.yaml")
    assert isinstance(robot, Robot)
    return robot


def joint_distance(parents: list[int], a: int, b: int) -> int:
    def path(j: int) -> list[int]:
        out = []
        while j != 0:
            out.append(j)
            j = parents[j]
        return out

    pa, pb = path(a), path(b)
    common = len(set(pa) & set(pb))
    return len(pa) + len(pb) - 2 * common


@pytest.mark.parametrize("name", ["improv-6dof", "primitives-5dof", "paper-6dof"])
def test_colliding_pairs_equal_pinocchio(name: str, tmp_path: Path) -> None:
    robot = load(name)
    urdf = tmp_path / f"{name}.urdf"
    write_urdf(robot.description, urdf, robot.model)
    model, geom = pin.buildModelsFromUrdf(str(urdf), package_dirs=[str(tmp_path)],
                                          geometry_types=pin.GeometryType.COLLISION)
    # acdm's name of each pinocchio geometry: pinocchio names the k-th <collision> of
    # link L "L_k"; the URDF's <collision name="..."> is acdm's shape name.
    names = {}
    for link in ET.parse(urdf).getroot().iter("link"):
        for k, c in enumerate(link.iter("collision")):
            names[f"{link.get('name')}_{k}"] = c.get("name")
    acdm_name = [names[g.name] for g in geom.geometryObjects]
    parents = list(model.parents)
    geom.addAllCollisionPairs()
    everything = [(int(p.first), int(p.second)) for p in geom.collisionPairs]
    (rule,) = {inst.module_type.ignore_collisions for inst in robot.description.instances
               if inst.module_type}
    for a, b in everything:  # (the bindings' pair proxies move when the vector changes)
        ja, jb = geom.geometryObjects[a].parentJoint, geom.geometryObjects[b].parentJoint
        d = joint_distance(parents, ja, jb)
        one_module = acdm_name[a].split(":")[0] == acdm_name[b].split(":")[0]
        if d == 0 or (d == 1 and (rule == "rigid_via_joint" or one_module)):
            geom.removeCollisionPair(pin.CollisionPair(a, b))
    theirs_pairs = {frozenset((acdm_name[p.first], acdm_name[p.second]))
                    for p in geom.collisionPairs}
    cm = robot.collision_model()
    ours_pairs = {frozenset(p) for p in cm.pair_names}
    assert ours_pairs == theirs_pairs and len(ours_pairs) == cm.pairs.shape[0] > 10

    data, gdata = model.createData(), pin.GeometryData(geom)
    # The same requests as acdm's (acdm.collision.geometry.coal_request): primitives
    # touching within CONTACT_TOLERANCE_M are no collision; a pair with a mesh is asked
    # with contact computation (pinocchio's default request asks without, and coal
    # 3.0.3 then misses shape-mesh penetrations: tests/collision/test_meshes.py); and no
    # GJK warm start (pinocchio's requests start from the previous call's result; at
    # this seed that gives one false negative on the paper robot, R1's and R6's
    # housings 30 mm into each other, found by a fresh GeometryData and by coal).
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        for k, request in enumerate(gdata.collisionRequests):
            request.enable_cached_gjk_guess = False
            pair = geom.collisionPairs[k]
            if any(isinstance(geom.geometryObjects[g].geometry, pin.hppfcl.BVHModelBase)
                   for g in (pair.first, pair.second)):
                request.enable_contact = True  # (and no negative margin on meshes)
            else:
                request.security_margin = -CONTACT_TOLERANCE_M
    index = [model.joints[model.getJointId(n)].idx_q for n in robot.joint_names]
    scale = np.array([1.0 if lim.kind == "R" else 1e-3 for lim in robot.limits])
    lo, hi = robot.qlim
    Q = np.random.default_rng(7).uniform(lo, hi, (N_Q, robot.dof))
    ours = cm.pair_collisions(Q)
    in_collision = robot.in_collision(Q)
    colliding_rows = 0
    for n in range(N_Q):
        qp = np.zeros(model.nq)
        qp[index] = Q[n] * scale
        pin.computeCollisions(model, data, geom, gdata, qp, False)
        theirs = {frozenset((acdm_name[p.first], acdm_name[p.second]))
                  for k, p in enumerate(geom.collisionPairs)
                  if gdata.collisionResults[k].isCollision()}
        mine = {frozenset(cm.pair_names[k]) for k in np.flatnonzero(ours[n])}
        assert mine == theirs, f"q = {Q[n].tolist()}"
        assert bool(in_collision[n]) == bool(theirs)
        colliding_rows += bool(theirs)
    assert colliding_rows >= 10  # the test sees collisions, not only free poses
