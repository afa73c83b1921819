"""Collision checks of the paper's robot with its envelope shapes (issue 14): step
``collisions``.

acdm's ``robot.in_collision`` against pinocchio + coal ``computeCollisions`` on the same
model: the robot's URDF as acdm exports it, loaded with its collision geometry by
``pinocchio.buildModelsFromUrdf``, with the same pairs (``addAllCollisionPairs`` minus
the pairs acdm leaves out by its adjacent rule) and acdm's contact tolerance
(security margin -1 µm; otherwise pinocchio's default requests, GJK warm start
included). Both stop at a configuration's first collision. Before any timing the two
are checked to agree on 2,000 random configurations. Single calls: each side checks
the same 1,000 random configurations one call at a time (the mean per call). Batched:
acdm's one call on an ``(N, 6)`` batch (all cores) against a Python loop over
pinocchio (pinocchio has no batched collision call on one model).
"""

from __future__ import annotations

import tempfile
import time
import xml.etree.ElementTree as ET
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
from report import Row

from acdm.collision.model import CONTACT_TOLERANCE_M
from acdm.io.urdf_export import write_urdf
from acdm.robot import Robot

__all__ = ["collision_rows", "pinocchio_collisions"]


def pinocchio_collisions(robot: Robot, folder: Path) -> tuple[Any, Any, Any, list[str]]:
    """``(model, geometry model, q index, acdm name of each geometry)`` of the robot's
    exported URDF, with acdm's pairs (the adjacent rule; tests/collision shows they are
    the pairs of pinocchio's joint tree at least two joints apart)."""
    import pinocchio as pin

    urdf = folder / f"{robot.name}.urdf"
    write_urdf(robot.description, urdf, robot.model)
    model, geom = pin.buildModelsFromUrdf(str(urdf), package_dirs=[str(folder)],
                                          geometry_types=pin.GeometryType.COLLISION)
    names = {f"{link.get('name')}_{k}": c.get("name")
             for link in ET.parse(urdf).getroot().iter("link")
             for k, c in enumerate(link.iter("collision"))}
    acdm_name = [names[g.name] for g in geom.geometryObjects]
    checked = {frozenset(p) for p in robot.collision_model().pair_names}
    geom.addAllCollisionPairs()
    for a, b in [(int(p.first), int(p.second)) for p in geom.collisionPairs]:
        if frozenset((acdm_name[a], acdm_name[b])) not in checked:
            geom.removeCollisionPair(pin.CollisionPair(a, b))
    index = [model.joints[model.getJointId(n)].idx_q for n in robot.joint_names]
    return model, geom, index, acdm_name


def _requests(gdata: Any) -> Any:
    """pinocchio's requests with acdm's contact tolerance (touching is no collision; the
    paper robot's shapes are boxes, so every pair takes the negative margin)."""
    for request in gdata.collisionRequests:
        request.security_margin = -CONTACT_TOLERANCE_M
    return gdata


def _median(runs: dict[str, Callable[[], float]], repeats: int) -> dict[str, float]:
    got: dict[str, list[float]] = {k: [] for k in runs}
    for _ in range(repeats):
        for k, run in runs.items():
            got[k].append(run())
    return {k: float(np.median(v)) for k, v in got.items()}


def collision_rows(robot: Robot, repeats: int, singles: int, batch: int) -> list[Row]:
    """The rows of the collision step (see the module docstring)."""
    try:
        import pinocchio as pin
    except ImportError:
        pin = None
    rng = np.random.default_rng(11)
    lo, hi = robot.qlim
    Q1 = rng.uniform(lo, hi, (singles, robot.dof))
    QN = rng.uniform(lo, hi, (batch, robot.dof))
    robot.in_collision(Q1[0]), robot.in_collision(Q1[:100])  # compile, build

    def acdm_single() -> float:
        check = robot.in_collision
        t0 = time.perf_counter()
        for q in Q1:
            check(q)
        return (time.perf_counter() - t0) / singles

    def acdm_batch() -> float:
        t0 = time.perf_counter()
        robot.in_collision(QN)
        return time.perf_counter() - t0

    runs: dict[str, Callable[[], float]] = {"single": acdm_single, "batch": acdm_batch}
    share = float(robot.in_collision(QN).mean())
    rows: list[Row] = []
    if pin is not None:
        folder = Path(tempfile.mkdtemp(prefix="acdm-collision-bench-"))
        model, geom, index, _ = pinocchio_collisions(robot, folder)
        data, gdata = model.createData(), _requests(pin.GeometryData(geom))
        qp1 = np.zeros((singles, model.nq))
        qp1[:, index] = Q1
        qpn = np.zeros((batch, model.nq))
        qpn[:, index] = QN
        theirs = np.array([pin.computeCollisions(model, data, geom,
                                                 _requests(pin.GeometryData(geom)), q, True)
                           for q in qpn[:2000]])
        ours = robot.in_collision(QN[:2000])
        if not np.array_equal(theirs, ours):
            raise AssertionError(f"acdm and pinocchio disagree on {int((theirs != ours).sum())}"
                                 " of 2,000 configurations")

        def pin_single() -> float:
            t0 = time.perf_counter()
            for q in qp1:
                pin.computeCollisions(model, data, geom, gdata, q, True)
            return (time.perf_counter() - t0) / singles

        def pin_batch() -> float:
            t0 = time.perf_counter()
            for q in qpn:
                pin.computeCollisions(model, data, geom, gdata, q, True)
            return time.perf_counter() - t0

        runs.update({"pin_single": pin_single, "pin_batch": pin_batch})
    t = _median(runs, repeats)
    what = (f"paper robot, envelope shapes, {robot.collision_model().pairs.shape[0]} pairs, "
            f"{share:.0%} of random q in collision")
    single = f"{t['single'] * 1e6:.3g} µs"
    rate = batch / t["batch"]
    rows.append(Row(f"in_collision(q) single call ({what}): time", single, "—", None,
                    "≤ 10 µs", t["single"] <= 10e-6))
    rows.append(Row(f"in_collision batched, N = {batch:,}: configurations/s",
                    f"{rate:,.0f} /s", "—", None, "≥ 100,000 /s", rate >= 100_000))
    if "pin_single" in t:
        ratio = t["single"] / t["pin_single"]
        rows.append(Row("in_collision(q) single call: time vs pinocchio computeCollisions "
                        "(stop at first) on the exported URDF", single,
                        f"{t['pin_single'] * 1e6:.3g} µs", ratio, "≤ 1.0×", ratio <= 1.0))
        pin_rate = batch / t["pin_batch"]
        ratio = rate / pin_rate
        rows.append(Row(f"in_collision batched, N = {batch:,}: configurations/s vs a Python "
                        "loop over pinocchio computeCollisions", f"{rate:,.0f} /s",
                        f"{pin_rate:,.0f} /s", ratio, "≥ 1×", ratio >= 1.0))
    else:
        rows.append(Row("in_collision vs pinocchio computeCollisions", single, "—", None,
                        "≤ 1.0×", False, "pinocchio missing"))
    return rows
