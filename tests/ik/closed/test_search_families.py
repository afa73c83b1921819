"""The search families (acdm.ik.closed.search_families through ikine_all): two
parallel and two intersecting axes by a 1D search, the general 6R by a 2D search, and
the paper's robot (2 ∥ 3, anti-parallel). Every exact solution's pose is the target to
1e-9 of the reach, the generating joint values are found, every solution of ik_geo's
searches (polished to the target) and of a union of numeric solves is one of ours,
and singular and unreachable targets stay finite and flagged."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

import acdm
from acdm.ik.closed.every import SEARCH_FAMILIES, ikine_all, prepared_chain
from acdm.ik.closed.screws import ScrewChain
from acdm.ik.closed.search_families import polish, search_kind
from acdm.ik.closed.wrist import meeting_point
from acdm.ik.context import IKContext
from acdm.robot import Robot
from tests.ik.arms import arms
from tests.ik.closed.families import random_arm

PI = np.pi
GEO_NAMES = {"2 ∥ 3": "two_parallel", "5 ∩ 6": "two_intersecting", "general": "gen_six_dof"}


def full_range(robot: Robot) -> IKContext:
    return IKContext(robot.model, np.array([[-PI] * robot.dof, [PI] * robot.dof]))


def gap(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.max(np.abs(np.angle(np.exp(1j * (np.asarray(a) - b))))))


def check(robot: Robot, ik: IKContext, q: np.ndarray) -> np.ndarray:
    """Solve ``fkine(q)`` and assert the contract; return the exact solutions."""
    T = robot.fkine(q)
    s = ikine_all(ik, T, q)
    reach = ik.branch().length_scale
    assert s.method == "search" and s.family in SEARCH_FAMILIES
    assert np.all(np.isfinite(s.q))
    exact = s.q[s.exact]
    for x in exact:
        F = robot.fkine(x)
        assert np.linalg.norm(F[:3, 3] - T[:3, 3]) <= 1e-9 * reach
        assert np.abs(F[:3, :3] - T[:3, :3]).max() <= 1e-9
    assert min(gap(x, q) for x in exact) <= 1e-7  # the generating q is found
    assert np.all(np.diff(np.linalg.norm(s.q - q, axis=1)) >= 0)
    return exact


@pytest.mark.parametrize("family", ["two parallel", "two intersecting"])
def test_random_arms_of_the_1d_search_families(family: str) -> None:
    rng = np.random.default_rng(7)
    counts = []
    for seed in range(2):
        robot = random_arm(family, seed)
        ik = full_range(robot)
        for _ in range(2):
            counts.append(len(check(robot, ik, rng.uniform(-PI, PI, 6))))
    assert max(counts) >= 4


def test_a_general_6r_arm_by_the_2d_search() -> None:
    robot = random_arm("general 6R", 0)
    ik = full_range(robot)
    s0 = prepared_chain(ik, robot.end_effectors[0])[0]
    assert search_kind(s0) == ("general", False)
    q = np.random.default_rng(1).uniform(-PI, PI, 6)
    ours = check(robot, ik, q)
    assert len(ours) >= 2
    # every solution a union of 100 numeric solves finds is one of them
    starts = np.random.default_rng(2).uniform(-PI, PI, (100, 6))
    T = robot.fkine(q)
    r = robot.ikine_batch(np.broadcast_to(T, (100, 4, 4)).copy(), starts, restarts=0,
                          workers=1)
    assert r.success.sum() > 10
    for x in r.q[r.success]:
        assert min(gap(x, y) for y in ours) <= 1e-5


def test_the_paper_robot_gets_every_solution_by_the_1d_search() -> None:
    robot = acdm.load("examples/paper-6dof.yaml")
    assert isinstance(robot, Robot)
    structure = robot.ik_structure()
    assert structure.family == "two parallel" and structure.parallel == ((2, 3),)
    ik = full_range(robot)
    assert search_kind(prepared_chain(ik, robot.end_effectors[0])[0]) == ("2 ∥ 3", False)
    rng = np.random.default_rng(3)
    counts = [len(check(robot, ik, rng.uniform(-PI, PI, 6))) for _ in range(2)]
    assert max(counts) >= 4
    # with the file's ranges (±2π): every solution with its whole turns, all in range
    q = np.array([0.3, 0.2, -0.5, 0.4, 0.6, -0.2])
    s = robot.ikine_all(robot.fkine(q), q)
    lo, hi = robot.qlim
    assert s.method == "search" and s.exact.all() and len(s) > 6
    assert np.all((s.q >= lo) & (s.q <= hi)) and np.max(np.abs(s.q[0] - q)) <= 1e-7


def geo_robot(c: ScrewChain, kind: str) -> tuple[Any, np.ndarray]:
    """ik_geo's robot of the chain and the sign of each joint for it: its 2 ∥ 3 search
    takes ``rot(h2, q2) rot(h3, q3)`` as a turn by ``q2 + q3``, so an axis 3 that points
    against axis 2 (the paper's arm) is handed over reversed, with ``−q3``."""
    ik_geo = pytest.importorskip("ik_geo")
    h, o = c.axes.copy(), c.points.copy()
    signs = np.ones(6)
    if kind == "2 ∥ 3" and h[1] @ h[2] < 0:
        h[2], signs[2] = -h[2], -1.0
    if kind == "5 ∩ 6":  # IK-Geo wants axes 5 and 6 through one point
        o[4] = o[5] = meeting_point(h[4], o[4], h[5], o[5])
    P = [o[0], *(o[i + 1] - o[i] for i in range(5)), c.M[:3, 3] - o[5]]
    return getattr(ik_geo.Robot, GEO_NAMES[kind])(h.tolist(), [p.tolist() for p in P]), signs


def compare_with_ik_geo(robot: Robot, targets: int, seed: int) -> int:
    """ik_geo 1.0.3's searches return their roots unrefined (pose errors of 1e-8 to
    1e-4 of the reach) and flag them least squares: each of them within 1e-3 of the
    target, polished by Gauss–Newton, must be one of ours to 1e-7 rad. Returns how
    many were matched."""
    ik = full_range(robot)
    s = prepared_chain(ik, robot.end_effectors[0])[0]
    kind, back = search_kind(s)
    c = s.reversed() if back else s
    theirs, signs = geo_robot(c, kind)
    rng = np.random.default_rng(seed)
    matched = 0
    for _ in range(targets):
        T = robot.fkine(rng.uniform(-PI, PI, 6))
        Tc = np.linalg.inv(T) if back else T
        R = Tc[:3, :3] @ c.M[:3, :3].T
        ours = ikine_all(ik, T).q
        ours = ours[ikine_all(ik, T).exact]
        for q, _ in theirs.get_ik(R.T, Tc[:3, 3]):  # ik_geo reads R column by column
            x, ok = polish(c, Tc, signs * np.array(q))
            if not ok:
                continue  # not near a root
            x = -x[::-1] if back else x
            assert min(gap(x, y) for y in ours) <= 1e-7
            matched += 1
    return matched


@pytest.mark.parametrize("family", ["two parallel", "two intersecting"])
def test_every_ik_geo_search_solution_is_one_of_ours(family: str) -> None:
    assert sum(compare_with_ik_geo(random_arm(family, seed), 2, seed) for seed in range(2)) >= 3


def test_the_paper_robot_against_ik_geo() -> None:
    assert compare_with_ik_geo(arms()["paper-pi"].robot, 3, 4) >= 2


@pytest.mark.parametrize("name", ["paper", "two intersecting"])
def test_no_solution_a_union_of_numeric_solves_finds_is_missed(name: str) -> None:
    robot = arms()["paper-pi"].robot if name == "paper" else random_arm(name, 1)
    ik = full_range(robot)
    rng = np.random.default_rng(12)
    T = robot.fkine(rng.uniform(-PI, PI, 6))
    s = ikine_all(ik, T)
    starts = rng.uniform(-PI, PI, (100, 6))
    r = robot.ikine_batch(np.broadcast_to(T, (100, 4, 4)).copy(), starts, restarts=0,
                          workers=1)
    found = r.q[r.success]
    assert len(found) > 10
    for x in found:
        assert min(gap(x, y) for y in s.q[s.exact]) <= 1e-5


def test_a_singular_target_is_finite_and_flagged() -> None:
    robot = arms()["paper-pi"].robot  # q3 = q5 = 0: the Jacobian loses rank
    ik = full_range(robot)
    q = np.array([0.3, 0.2, 0.0, 0.4, 0.0, -0.2])
    assert np.linalg.svd(robot.jacob0(q), compute_uv=False)[-1] < 1e-9
    T = robot.fkine(q)
    s = ikine_all(ik, T, q)
    assert len(s) >= 1 and np.all(np.isfinite(s.q)) and s.singular.any()
    for x in s.q[s.exact]:
        assert np.linalg.norm(robot.fkine(x)[:3, 3] - T[:3, 3]) <= 1e-9 * ik.branch().length_scale


def test_an_unreachable_target_gives_one_finite_approximate_answer() -> None:
    robot = arms()["paper-pi"].robot
    T = robot.fkine(np.zeros(6))
    T[:3, 3] *= 20.0
    s = ikine_all(full_range(robot), T)
    assert len(s) >= 1 and not s.exact.any() and np.all(np.isfinite(s.q))
    assert np.all(np.isfinite(s.err_pos)) and s.err_pos.min() > 1000.0


def test_a_dip_between_two_samples_gives_its_two_roots() -> None:
    """An error that dips through 0 and back between two samples (a core 1e-3 rad wide
    on a shallow dip two samples wide: no sign change at any sample) gives both roots,
    refined (the 1D search's golden sections, acdm.ik.closed.search._dip)."""
    from acdm.ik.closed.search import search_1d

    step = 2 * PI / 360
    x0, core, broad = -PI + (195 + 0.4) * step, 1e-3, 2 * step  # 0.4 of a step past a sample

    def f(x: float) -> float:
        d = float(np.angle(np.exp(1j * (x - x0))))
        return float(0.5 + 0.3 * np.cos(x) - 0.1 * np.exp(-(d / broad) ** 2)
                     - np.exp(-(d / core) ** 2))

    def err(x: float, args: tuple[np.ndarray, ...], e: np.ndarray, p: np.ndarray) -> int:
        e[0], p[0] = f(x), 0.0
        return 1

    samples = -PI + step * np.arange(360)
    assert min(f(x) for x in samples) >= 0.2  # the samples see no root
    roots, _, touches = search_1d(err, (), 1, 360)
    xs = sorted(float(x[0]) for x, _, e in roots)
    assert len(xs) == 2 and x0 - 3 * core < xs[0] < x0 < xs[1] < x0 + 3 * core
    for x in xs:  # a sign change within 1e-13 rad (the error's slope there: ~1e3)
        assert f(x - 1e-13) * f(x + 1e-13) <= 0.0
    assert touches == []
