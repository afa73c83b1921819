"""The 5-DOF pointing forms with the tool axis as a sixth joint
(acdm.ik.closed.pointing5): a UR-type arm less its last joint (three parallel + two
intersecting), a 5R arm with three parallel axes and a skew tool axis (three parallel),
a spherical shoulder (spherical, from the tool back) and an offset wrist (two
parallel, the 1D search). Every exact solution points the tool to 1e-9 of the reach
and rad, the generating joint values are found, the set equals ik_geo's (on the
six-joint chain) and the union of numeric solves; the wrist aligned stays finite and
flagged."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from acdm.ik.closed.every import ikine_all
from acdm.ik.closed.fallback import numeric_union
from acdm.ik.closed.partial import plan, task_errors
from acdm.ik.closed.pointing5 import _pose, augmented
from acdm.ik.closed.screws import screw_chain
from acdm.ik.context import IKContext
from acdm.robot import Robot
from tests.ik.closed.families import CLASSIC_ROWS
from tests.ik.closed.pointing_arms import ARMS, arm

PI = np.pi
H = PI / 2

def gap(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.max(np.abs(np.angle(np.exp(1j * (np.asarray(a) - b))))))


def solve(robot: Robot, ik: IKContext, q: np.ndarray) -> tuple[Any, np.ndarray, np.ndarray]:
    """Point at ``fkine(q)``; assert the contract; return the solutions, their exact
    rows and the target."""
    T = robot.fkine(q)
    s = ikine_all(ik, T, q, pointing=True)
    assert np.all(np.isfinite(s.q)) and s.task == "pointing"
    exact = s.q[s.exact]
    F = np.array([robot.fkine(x) for x in exact]).reshape(-1, 4, 4)
    ep, er = task_errors(F, T, "pointing")
    assert np.all(ep <= 1e-9 * ik.branch().length_scale) and np.all(er <= 1e-9)
    return s, exact, T


UNIONS_FILE = Path(__file__).parent / "data" / "pointing_unions.json"


@pytest.mark.parametrize("name", list(ARMS))
def test_the_family_and_every_solution(name: str) -> None:
    robot, ik = arm(name)
    _, _, family = ARMS[name]
    s0 = screw_chain(robot.model.chain(robot.end_effectors[0]))
    p = plan(s0, "pointing", {})
    assert p.family == f"pointing: the tool axis as joint 6: {family}"
    assert p.closed == (name != "offset wrist")  # a search is not a closed form
    assert p.method == ("search" if name == "offset wrist" else "closed form")
    rng = np.random.default_rng(11)
    counts = []
    for k in range(4):  # the search compiled: milliseconds a target (numpy: ~0.5 s)
        q = rng.uniform(-PI, PI, 5)
        s, exact, T = solve(robot, ik, q)
        assert s.method == p.method and len(exact) <= 8
        assert min(gap(x, q) for x in exact) <= 1e-7
        counts.append(len(exact))
        if k == 0:  # a union of 30 numeric solves (scipy, on the 5 joints) misses none
            found = numeric_union(s0, T, "pointing", -PI * np.ones(5), PI * np.ones(5), 30, 4)
            assert len(found) >= 3
            for x in found:
                assert min(gap(x, y) for y in exact) <= 1e-6
    assert max(counts) >= 4


def frozen_cases() -> list[Any]:
    """(arm, target index, row) of the frozen unions (the offset wrist's target 0: 4 of
    its 8 roots lie within 0.2° of ``q1``, where the partial solutions swing by 2.6 rad:
    the 1D search refines such steps, acdm.ik.closed.search.FAST_TOL)."""
    data = json.loads(UNIONS_FILE.read_text(encoding="utf-8"))["arms"]
    return [pytest.param(name, i, rows[i], id=f"{name}-{i}")
            for name, rows in data.items() for i in range(len(rows))]


@pytest.mark.parametrize(("name", "index", "row"), frozen_cases())
def test_the_set_equals_the_frozen_numeric_union(name: str, index: int,
                                                 row: dict[str, Any]) -> None:
    """The exact solutions are the distinct converged solves of 2,000 numeric starts
    (tools/make_pointing_unions.py), both ways."""
    robot, ik = arm(name)
    q = np.array(row["q"])
    _, exact, _ = solve(robot, ik, q)
    theirs = np.array(row["solutions"])
    assert len(theirs) >= 2 and index >= 0
    for x in theirs:
        assert min(gap(x, y) for y in exact) <= 1e-6
    for y in exact:
        assert min(gap(x, y) for x in theirs) <= 1e-6


@pytest.mark.parametrize("name", ["ur10 less joint 6", "three parallel"])
def test_the_six_joint_chain_agrees_with_ik_geo(name: str) -> None:
    from tests.ik.closed.test_against_ik_geo import ik_geo_robot

    robot, ik = arm(name)
    a = augmented(screw_chain(robot.model.chain(robot.end_effectors[0])))
    theirs = ik_geo_robot(a, ARMS[name][2])
    rng = np.random.default_rng(12)
    compared = 0
    for _ in range(15):
        _, exact, T = solve(robot, ik, rng.uniform(-PI, PI, 5))
        P = _pose(T[:3, 3], T[:3, 2])
        R = P[:3, :3] @ a.M[:3, :3].T
        geo = [np.array(x)[:5] for x, ls in theirs.get_ik(R.T, P[:3, 3]) if not ls]
        assert len(geo) == len(exact)
        for x in geo:
            assert min(gap(x, y) for y in exact) <= 1e-7
        compared += len(geo)
    assert compared >= 40


def test_the_wrist_aligned_is_finite_and_flagged() -> None:
    """The UR-type arm with q5 = 0: axis 4 ∥ the tool axis, so joint 4 and the roll
    turn alike (the sixth joint's angle free)."""
    robot, ik = arm("ur10 less joint 6")
    q = np.array([0.3, -0.8, 1.1, 0.4, 0.0])
    s, exact, _ = solve(robot, ik, q)
    assert s.singular.any() and len(exact) >= 1
    assert min(gap(x, q) for x in exact) <= 1e-7  # the free angle taken from q0


def test_a_6r_arm_points_with_its_roll_idle() -> None:
    """The whole UR10 (joint 6 rolls about the tool axis): joint 6 is set aside and
    keeps q0's value; the five others are the arm above."""
    from tests.ik.closed.families import dh_robot

    robot = dh_robot("ur10", CLASSIC_ROWS["ur10"])
    ik = IKContext(robot.model, np.array([[-PI] * 6, [PI] * 6]))
    q = np.array([0.3, -0.8, 1.1, 0.4, 0.9, -0.6])
    T = robot.fkine(q)
    s = ikine_all(ik, T, q, pointing=True)
    assert s.idle == (5,) and s.method == "closed form"
    assert s.family == "pointing: the tool axis as joint 6: three parallel + two intersecting"
    assert s.exact.sum() == 8 and np.all(s.q[:, 5] == q[5])
