"""The closed forms by subproblems 5 and 6 (acdm.ik.closed.quartic_families through
ikine_all) at their edges: anti-parallel axes among 2 ∥ 3 ∥ 4, and the wrist aligned
(a double root of the quartic), where the answers stay finite, exact and flagged
singular. Random arms and ik_geo: test_ikine_all.py, test_against_ik_geo.py."""

from __future__ import annotations

import numpy as np
import pytest

from acdm.ik.closed.every import ikine_all
from acdm.ik.context import IKContext
from tests.ik.closed.families import dh_robot, random_arm, random_rows

PI = np.pi


def gap(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.max(np.abs(np.angle(np.exp(1j * (a - b))))))


@pytest.mark.parametrize("seed", range(3))
def test_three_parallel_axes_pointing_both_ways(seed: int) -> None:
    rows = random_rows("three parallel", np.random.default_rng(seed))
    rows[2] = (PI, *rows[2][1:])  # axis 3 against axis 2
    rows[3] = (PI if seed == 1 else 0.0, *rows[3][1:])  # and axis 4 against 3, or not
    robot = dh_robot("anti-parallel", rows)
    ik = IKContext(robot.model, np.array([[-PI] * 6, [PI] * 6]))
    rng = np.random.default_rng(seed)
    for _ in range(3):
        q = rng.uniform(-PI, PI, 6)
        T = robot.fkine(q)
        s = ikine_all(ik, T, q)
        assert s.family == "three parallel" and s.method == "closed form"
        assert min(gap(x, q) for x in s.q[s.exact]) <= 1e-7
        reach = ik.branch().length_scale
        for x in s.q[s.exact]:
            assert np.linalg.norm(robot.fkine(x)[:3, 3] - T[:3, 3]) <= 1e-9 * reach


@pytest.mark.parametrize("family", ["spherical", "three parallel"])
def test_the_wrist_aligned_is_finite_exact_and_flagged(family: str) -> None:
    for seed in range(3):
        rows = random_rows(family, np.random.default_rng(seed))
        # twists of ±π/2 around axis 5: at q5 = 0 axis 6 is parallel to axis 4
        rows[4] = (PI / 2, rows[4][1], rows[4][2], 0.0)
        rows[5] = (-PI / 2, rows[5][1], rows[5][2], 0.0)
        robot = dh_robot("aligned", rows)
        ik = IKContext(robot.model, np.array([[-PI] * 6, [PI] * 6]))
        q = np.random.default_rng(seed).uniform(-PI, PI, 6)
        q[4] = 0.0
        assert np.linalg.svd(robot.jacob0(q), compute_uv=False)[-1] < 1e-9
        T = robot.fkine(q)
        s = ikine_all(ik, T, q)
        assert s.family == family and np.all(np.isfinite(s.q))
        assert s.count_exact >= 1 and s.singular[s.exact].any()
        for x in s.q[s.exact]:
            F = robot.fkine(x)
            assert np.linalg.norm(F[:3, 3] - T[:3, 3]) <= 1e-9 * ik.branch().length_scale
            assert np.abs(F[:3, :3] - T[:3, :3]).max() <= 1e-9
        # the generating q lies on the continuum of solutions; the one found is near it
        assert min(gap(x, q) for x in s.q[s.exact]) <= 1e-5


@pytest.mark.parametrize("family", ["spherical", "three parallel"])
def test_no_solution_a_union_of_numeric_solves_finds_is_missed(family: str) -> None:
    for seed in range(2):
        robot = random_arm(family, seed)
        ik = IKContext(robot.model, np.array([[-PI] * 6, [PI] * 6]))
        rng = np.random.default_rng(99 + seed)
        T = robot.fkine(rng.uniform(-PI, PI, 6))
        s = ikine_all(ik, T)
        starts = rng.uniform(-PI, PI, (150, 6))
        r = robot.ikine_batch(np.broadcast_to(T, (150, 4, 4)).copy(), starts, restarts=0,
                              workers=1)
        found = r.q[r.success]
        assert len(found) > 20
        for x in found:
            assert min(gap(x, y) for y in s.q[s.exact]) <= 1e-5
        distinct = {tuple(np.round(np.angle(np.exp(1j * x)), 4)) for x in found}
        assert len(distinct) <= s.count_exact


@pytest.mark.parametrize("family", ["spherical", "three parallel"])
def test_an_unreachable_target_gives_finite_least_squares_answers(family: str) -> None:
    robot = random_arm(family, 0)
    T = robot.fkine(np.zeros(6))
    T[:3, 3] *= 50.0  # far outside the workspace
    s = ikine_all(IKContext(robot.model, np.array([[-PI] * 6, [PI] * 6])), T)
    assert len(s) > 0 and not s.exact.any() and np.all(np.isfinite(s.q))
    assert np.all(np.isfinite(s.err_pos)) and s.err_pos.min() > 1000.0
