"""Every solution (acdm.ik.closed.every.ikine_all) on random arms of the closed-form
families and on classic arms: each exact solution's pose equals the target to 1e-9 of
the reach, the generating joint values are among the solutions, nothing a union of
numeric solves finds is missed, ranges act as geometry, singular poses are flagged
with finite values, and the numeric fallback serves chains that are not six R joints
(the search families: test_search_families.py)."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from acdm.ik.closed.every import CLOSED_FAMILIES, ikine_all
from acdm.ik.context import IKContext
from acdm.robot import Robot
from tests.ik.arms import arms
from tests.ik.closed.families import CLASSIC_ROWS, dh_robot, random_arm

PI = np.pi


def full_range(robot: Robot) -> IKContext:
    return IKContext(robot.model, np.array([[-PI] * robot.dof, [PI] * robot.dof]))


def angle_gap(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.max(np.abs(np.angle(np.exp(1j * (a - b))))))


def check_solutions(robot: Robot, ik: IKContext, q: np.ndarray) -> int:
    """Solve ``fkine(q)``; assert the contract; return the number of exact solutions."""
    T = robot.fkine(q)
    s = ikine_all(ik, T, q)
    reach = ik.branch().length_scale
    assert s.method == "closed form"
    assert np.all(np.isfinite(s.q)) and len(s) <= 8
    exact = s.q[s.exact]
    for x in exact:
        F = robot.fkine(x)
        assert np.linalg.norm(F[:3, 3] - T[:3, 3]) <= 1e-9 * reach
        assert np.abs(F[:3, :3] - T[:3, :3]).max() <= 1e-9
    assert min(angle_gap(x, q) for x in exact) <= 1e-7  # the generating q is found
    distances = np.linalg.norm(s.q - q, axis=1)
    assert np.all(np.diff(distances) >= 0)  # nearest to q0 first
    return len(exact)


@pytest.mark.parametrize("family", CLOSED_FAMILIES)
def test_random_arms_of_the_closed_families(family: str) -> None:
    rng = np.random.default_rng(3)
    counts = []
    for seed in range(6):
        robot = random_arm(family, seed)
        ik = full_range(robot)
        assert ikine_all(ik, robot.fkine(np.zeros(6))).family == family
        for _ in range(8):
            counts.append(check_solutions(robot, ik, rng.uniform(-PI, PI, 6)))
    # the full set of 8 shows up on these generic targets; on these three-parallel
    # arms (a quartic in q1, q5 and the two-link elbow) at most 6 are real
    assert max(counts) == (6 if family == "three parallel" else 8)


@pytest.mark.parametrize("name", ["ur5-like", "kuka-like", "abb-like", "fanuc-like"])
def test_classic_arms(name: str) -> None:
    arm = arms()[name]
    ik = full_range(arm.robot)
    rng = np.random.default_rng(5)
    for _ in range(10):
        check_solutions(arm.robot, ik, rng.uniform(-PI, PI, 6))


@pytest.mark.parametrize("name", sorted(CLASSIC_ROWS))
def test_puma_560_and_ur10(name: str) -> None:
    robot = dh_robot(name, CLASSIC_ROWS[name])
    ik = full_range(robot)
    rng = np.random.default_rng(6)
    counts = [check_solutions(robot, ik, rng.uniform(-PI, PI, 6)) for _ in range(10)]
    assert max(counts) == 8


def test_the_improv_arm_and_the_wrist_written_as_a_cross() -> None:
    import acdm

    for path in ("examples/improv-6dof.yaml", "examples/spherical-wrist-6dof.yaml"):
        robot = acdm.load(path)
        assert isinstance(robot, Robot)
        rng = np.random.default_rng(2)
        lo, hi = robot.qlim
        for _ in range(5):
            q = rng.uniform(np.maximum(lo, -PI), np.minimum(hi, PI))
            s = robot.ikine_all(robot.fkine(q), q)
            assert s.method == "closed form" and min(angle_gap(x, q) for x in s.q) <= 1e-7
            assert np.all((s.q >= lo) & (s.q <= hi))


@pytest.mark.parametrize("name", ["ur5-like", "kuka-like"])
def test_no_solution_a_union_of_numeric_solves_finds_is_missed(name: str) -> None:
    arm = arms()[name]
    ik = full_range(arm.robot)
    rng = np.random.default_rng(11)
    for _ in range(2):
        T = arm.robot.fkine(rng.uniform(-PI, PI, 6))
        s = ikine_all(ik, T)
        starts = rng.uniform(-PI, PI, (150, 6))
        r = arm.robot.ikine_batch(np.broadcast_to(T, (150, 4, 4)).copy(), starts,
                                  restarts=0, workers=1)
        found = r.q[r.success]
        assert len(found) > 20
        for x in found:  # every numeric solution is one of ours
            assert min(angle_gap(x, y) for y in s.q[s.exact]) <= 1e-5
        distinct = {tuple(np.round(np.angle(np.exp(1j * x)), 4)) for x in found}
        assert len(distinct) <= s.count_exact


def test_ranges_act_as_geometry() -> None:
    arm = arms()["kuka-like"]  # vendor ranges, joint 6 over ±350°
    rng = np.random.default_rng(4)
    lo, hi = arm.qlim
    for _ in range(10):
        q = rng.uniform(lo, hi)
        T = arm.robot.fkine(q)
        inside = ikine_all(arm.ik, T, q)
        everywhere = ikine_all(full_range(arm.robot), T, q)
        assert np.all((inside.q >= lo) & (inside.q <= hi))
        assert min(np.max(np.abs(x - q)) for x in inside.q) <= 1e-7  # q itself, turns kept
        # each ±π solution with every whole turn that lands in range
        expected: set[tuple[float, ...]] = set()
        for x in everywhere.q[everywhere.exact]:
            options = [[v + 2 * PI * n for n in range(-2, 3) if lo[j] <= v + 2 * PI * n <= hi[j]]
                       for j, v in enumerate(x)]
            for combo in itertools.product(*options):
                expected.add(tuple(np.round(combo, 6).tolist()))
        assert {tuple(np.round(x, 6).tolist()) for x in inside.q[inside.exact]} == expected


def test_wrist_aligned_is_flagged_and_finite() -> None:
    arm = arms()["kuka-like"]  # q5 = 0: axes 4 and 6 line up
    ik = full_range(arm.robot)
    q = np.array([0.3, -0.8, 0.5, 0.7, 0.0, -0.4])
    T = arm.robot.fkine(q)
    s = ikine_all(ik, T, q)
    assert np.all(np.isfinite(s.q)) and s.singular.any()
    for x in s.q[s.singular & s.exact]:
        assert np.allclose(arm.robot.fkine(x), T, atol=1e-9 * ik.branch().length_scale)
        assert x[3] == pytest.approx(q[3])  # the free angle is q0's


def test_ur_wrist_aligned_and_wrist_over_the_base_are_flagged() -> None:
    arm = arms()["ur5-like"]
    ik = full_range(arm.robot)
    q = np.array([0.2, -1.0, 1.2, 0.4, 0.0, 0.3])  # q5 = 0: axis 6 ∥ axes 2–4
    s = ikine_all(ik, arm.robot.fkine(q), q)
    assert np.all(np.isfinite(s.q)) and s.singular.any()
    assert any(angle_gap(x, q) <= 1e-7 for x in s.q[s.exact])


def test_shoulder_over_the_base_is_flagged() -> None:
    # no shoulder offset: the wrist centre can sit on axis 1, and q1 is then free
    rows = [(0.0, 0.0, 300.0, 0.0), (-PI / 2, 0.0, 0.0, 0.0), (0.0, 400.0, 0.0, 0.0),
            (-PI / 2, 0.0, 350.0, 0.0), (PI / 2, 0.0, 0.0, 0.0), (-PI / 2, 0.0, 0.0, 0.0)]
    robot = dh_robot("no offset", rows)
    ik = full_range(robot)
    q = np.array([0.4, -0.6, 0.0, 0.2, 0.5, 0.1])
    q[2] = 0.0
    # choose q2 so that the wrist centre is over the base: 400 sin(q2) = -350 cos(q2+q3)...
    # solved numerically by bisection on the horizontal distance to axis 1
    def reach(q2: float) -> float:
        qq = q.copy()
        qq[1] = q2
        F = robot.fkine(qq)
        c = F[:3, 3] - F[:3, :3] @ np.array([0.0, 0.0, 100.0])  # the tool is 100 along z
        return float(c[0] * np.cos(q[0]) + c[1] * np.sin(q[0]))
    a, b = -PI / 2, PI / 2
    assert reach(a) * reach(b) < 0
    for _ in range(200):
        m = 0.5 * (a + b)
        a, b = (a, m) if reach(a) * reach(m) <= 0 else (m, b)
    q[1] = 0.5 * (a + b)
    T = robot.fkine(q)
    s = ikine_all(ik, T, q)
    assert np.all(np.isfinite(s.q)) and s.singular.any()
    for x in s.q[s.exact]:
        assert np.linalg.norm(robot.fkine(x)[:3, 3] - T[:3, 3]) <= 1e-9 * ik.branch().length_scale


def test_unreachable_targets_give_finite_least_squares_answers() -> None:
    arm = arms()["ur5-like"]
    T = arm.robot.fkine(np.zeros(6))
    T[:3, 3] *= 50.0  # far outside the workspace
    s = ikine_all(full_range(arm.robot), T)
    assert len(s) > 0 and not s.exact.any() and np.all(np.isfinite(s.q))
    assert np.all(np.isfinite(s.err_pos)) and s.err_pos.min() > 1000.0


def test_chains_without_closed_form_or_search_get_the_union_of_numeric_solves() -> None:
    arm = arms()["stanford-like"]  # a prismatic joint: "not 6R"
    q = np.array([0.3, 0.2, 500.0, 0.4, 0.6, -0.2])
    T = arm.robot.fkine(q)
    s = ikine_all(arm.ik, T, q)
    assert s.method == "numeric" and s.family == "not 6R" and not s.exact.any()
    assert len(s) >= 1 and min(np.max(np.abs(x - q)) for x in s.q) <= 1e-5
    for x in s.q:
        assert np.linalg.norm(arm.robot.fkine(x)[:3, 3] - T[:3, 3]) <= 1e-6 * 2000
    with pytest.raises(Exception, match="finite"):
        ikine_all(arm.ik, np.full((4, 4), np.nan))


def test_a_spherical_shoulder_is_solved_from_the_tool_back() -> None:
    # axes 1, 2, 3 meet and 4 ∥ 5 (tests/ik/closed/test_structure.py's arm)
    rows = [(0.0, 0.0, 300.0, 0.0), (1.2, 0.0, 0.0, 0.4), (-1.0, 0.0, 150.0, 0.0),
            (0.9, 250.0, 40.0, 0.3), (0.0, 300.0, -30.0, 0.0), (1.4, 200.0, 10.0, 0.0)]
    robot = dh_robot("shoulder", rows)
    ik = full_range(robot)
    rng = np.random.default_rng(8)
    counts = [check_solutions(robot, ik, rng.uniform(-PI, PI, 6)) for _ in range(10)]
    assert max(counts) >= 4


def test_collision_free_ik_tries_every_solution_first() -> None:
    import acdm
    from acdm.catalog.parts import Shape, translation
    from acdm.description.obstacles import Obstacle

    robot = acdm.load("examples/improv-6dof.yaml")
    assert isinstance(robot, Robot)
    lo, hi = robot.qlim
    Q = np.random.default_rng(1).uniform(lo, hi, (20, 6))
    checked = 0
    for q in Q:
        T = robot.fkine(q)
        frames = robot.fkine_all(q)
        # a ball at the elbow of q's solution: the other branches may pass it by
        ball = Obstacle("ball", Shape("sphere", (40.0,), translation(*frames[3][:3, 3])), "mm")
        every = robot.ikine_all(T, q)
        exact = every.q[every.exact]
        hits = np.array([robot.in_collision(x, obstacles=[ball]) for x in exact])
        if hits.all() or not hits.any():
            continue
        expected = exact[np.flatnonzero(~hits)[0]]  # the free one nearest to q
        free = robot.ikine(T, q0=q, collision_free=True, obstacles=[ball])
        assert free.success and "closed form" in free.reason
        assert np.array_equal(free.q, expected)
        assert not robot.in_collision(free.q, obstacles=[ball])
        checked += 1
    assert checked >= 3
