"""The compiled subproblems 5 and 6 (acdm.ik.kernels.quartic_kernel, compiled from the
reference code) and the compiled quartic families (quartic_family_kernel) against the
numpy path: every solution equal to 1e-12 (least-squares answers, the minimum of a
flat residual, agree in their residual), singular targets handed to the numpy path's
polish, and the low-level call."""

from __future__ import annotations

import numpy as np
import pytest

from acdm.ik.closed import quartic_families, subproblem5, subproblem6
from acdm.ik.closed.compiled import POLISH
from acdm.ik.closed.every import ikine_all
from acdm.ik.closed.screws import rotation
from acdm.ik.closed.subproblem6_degenerate import residual
from acdm.ik.context import IKContext
from tests.ik.closed.families import dh_robot, random_arm, random_rows
from tests.ik.closed.test_compiled import compare, full, kernels

PI = np.pi


@pytest.fixture(scope="module")
def Q():  # type: ignore[no-untyped-def]
    with kernels("numba"):
        from acdm.ik.kernels import closed_kernel, quartic_family_kernel, quartic_kernel

        assert closed_kernel.POLISH == POLISH
        assert quartic_family_kernel.ALIGNED == quartic_families.ALIGNED
        yield quartic_kernel


def _unit(rng: np.random.Generator) -> np.ndarray:
    v = rng.normal(size=3)
    return v / np.linalg.norm(v)


def _same(a: tuple, b: tuple, A: np.ndarray | None = None, d: np.ndarray | None = None
          ) -> None:  # type: ignore[type-arg]
    assert (a[1], a[2], a[3]) == (b[1], b[2], b[3])
    if a[2] or A is None:  # exact pairs (or sp5's triples): equal to 1e-12
        assert np.allclose(a[0][:a[1]], b[0][:b[1]], rtol=0, atol=1e-12)
    else:  # the least-squares pair: the same residual (its minimum is flat)
        ra = np.hypot(*residual(A, d, a[0][0, 0], a[0][0, 1]))
        rb = np.hypot(*residual(A, d, b[0][0, 0], b[0][0, 1]))
        assert abs(ra - rb) <= 1e-12 * (1 + ra)


def test_subproblem_6_and_two_circles_equal_the_reference(Q) -> None:  # type: ignore[no-untyped-def]
    rng = np.random.default_rng(4)
    exact = 0
    for i in range(150):
        H = np.array([_unit(rng) for _ in range(4)])
        K = np.array([_unit(rng) for _ in range(4)])
        P = rng.normal(size=(4, 3))
        t1, t2 = rng.uniform(-3, 3, 2)
        d1 = H[0] @ rotation(K[0], t1) @ P[0] + H[1] @ rotation(K[1], t2) @ P[1]
        d2 = H[2] @ rotation(K[2], t1) @ P[2] + H[3] @ rotation(K[3], t2) @ P[3]
        d1 += 4.0 if i % 4 == 0 else 0.0  # unreachable: the least-squares pair
        a, b = subproblem6.sp6(H, K, P, d1, d2), Q.sp6(H, K, P, d1, d2)
        _same(a, b)
        exact += a[2]
        if i % 10 == 0:  # both blocks of rank 1: the split cases
            A = np.array([[1.0, 2.0, 0.5, 1.0], [2.0, 4.0, -1.0, -2.0]]) * (1 + i / 100)
            dd = rng.normal(size=2)
            _same(subproblem6.two_circles(A, dd), Q.two_circles(A, dd))
    assert 100 < exact < 150


def test_subproblem_5_equals_the_reference(Q) -> None:  # type: ignore[no-untyped-def]
    rng = np.random.default_rng(5)
    seen = set()
    for _ in range(150):
        p = rng.normal(size=(4, 3))
        k = [_unit(rng) for _ in range(3)]
        a, b = subproblem5.sp5(*p, *k), Q.sp5(*p, *k)
        assert (a[1], a[2], a[3]) == (b[1], b[2], b[3])
        if a[2]:
            assert np.allclose(a[0][:a[1]], b[0][:b[1]], rtol=0, atol=1e-12)
        else:  # least squares: the same equations' residual, the angles near
            assert np.allclose(a[0][:a[1]], b[0][:b[1]], rtol=0, atol=1e-6)
        seen.add(bool(a[2]))
    assert seen == {True, False}


@pytest.mark.parametrize("family", ["spherical", "three parallel"])
def test_quartic_families_compiled_equal_the_numpy_path(family: str) -> None:
    rng = np.random.default_rng(12)
    for seed in range(3):
        robot = random_arm(family, seed)
        ik = full(robot)
        q = rng.uniform(-PI, PI, (10, 6))
        with kernels("numba"):
            assert ikine_all(ik, robot.fkine(q[0])).method == "closed form"
        assert compare(ik, list(robot.fkine(q)), list(rng.uniform(-1, 1, (10, 6)))) >= 10


def test_a_double_root_is_handed_to_the_numpy_paths_polish() -> None:
    from acdm.ik.closed import compiled

    handed = 0
    for family in ("spherical", "three parallel"):
        for seed in range(3):  # the wrist aligned (test_quartic_families.py)
            rows = random_rows(family, np.random.default_rng(seed))
            rows[4] = (PI / 2, rows[4][1], rows[4][2], 0.0)
            rows[5] = (-PI / 2, rows[5][1], rows[5][2], 0.0)
            robot = dh_robot("aligned", rows)
            ik = full(robot)
            q = np.random.default_rng(seed).uniform(-PI, PI, 6)
            q[4] = 0.0
            T = robot.fkine(q)
            with kernels("numba"):
                s = ikine_all(ik, T, q)
                call = ik.prepared[("closed all", None)]
                m = compiled._kernels().closed_all(call.data, T, q, 1e-9)[0]
            handed += m == POLISH
            assert s.method == "closed form" and s.singular[s.exact].any()
            compare(ik, [T], [q])  # the same answer either way
    assert handed >= 2  # three parallel seeds 0 and 2


def test_ranges_wider_than_a_turn_match() -> None:
    robot = random_arm("spherical", 1)
    wide = IKContext(robot.model, np.array([[-2 * PI] * 6, [2 * PI] * 6]))
    rng = np.random.default_rng(8)
    q = rng.uniform(-PI, PI, (4, 6))
    compare(wide, list(robot.fkine(q)), list(q))
