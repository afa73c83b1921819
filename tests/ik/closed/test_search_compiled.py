"""The compiled 1D search (acdm.ik.kernels.search_1d_kernel through
acdm.ik.closed.search_compiled) against the numpy reference (acdm.ik.closed.search):
on random arms of both 1D families and on the paper robot, every root of one is a root
of the other within 1e-9 rad (the free angle and the partial solution), both ways,
and so is every solution of ``search_ik`` and ``ikine_all``; the narrow window of the
offset-wrist 5R's pointing is found compiled too."""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np
import pytest

import acdm
from acdm.ik.closed import search_compiled, search_families
from acdm.ik.closed.every import prepared_chain
from acdm.ik.closed.search import search_1d
from acdm.ik.closed.search_families import search_ik
from acdm.ik.context import IKContext
from acdm.robot import Robot
from tests.ik.closed.families import random_arm
from tests.ik.closed.test_compiled import kernels

PI = np.pi


def gap(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.max(np.abs(np.angle(np.exp(1j * (np.asarray(a) - b))))))


def both_ways(a: list[np.ndarray], b: list[np.ndarray], tol: float) -> None:
    assert len(a) == len(b)
    for x in a:
        assert min(gap(x, y) for y in b) <= tol
    for y in b:
        assert min(gap(x, y) for x in a) <= tol


@pytest.fixture(scope="module")
def compiled() -> Iterator[None]:
    with kernels("numba"):
        from acdm.ik.kernels import search_1d_kernel, search_errors

        assert (search_errors.TWO_PARALLEL, search_errors.TWO_INTERSECTING) == (
            search_compiled.TWO_PARALLEL, search_compiled.TWO_INTERSECTING)
        assert search_1d_kernel.WIDTH == 3
        yield


def robots() -> list[tuple[str, Robot]]:
    paper = acdm.load("examples/paper-6dof.yaml")
    assert isinstance(paper, Robot)
    return [("paper", paper)] + [(f"{f} {s}", random_arm(f, s))
                                 for f in ("two parallel", "two intersecting")
                                 for s in range(2)]


def raw_search(s: object, T: np.ndarray) -> tuple[int, tuple[np.ndarray, ...]]:
    """The search kind and the numpy error function's arguments for ``T``, captured
    from the search itself."""
    seen: list[tuple[int, tuple[np.ndarray, ...]]] = []
    real = search_families._search_1d

    def spy(kind: int, args: tuple[np.ndarray, ...], samples: int,  # type: ignore[no-untyped-def]
            *rest: bool):
        seen.append((kind, args))
        return real(kind, args, samples, *rest)

    search_families._search_1d = spy  # type: ignore[assignment]
    try:
        search_ik(s, T, np.zeros(6))  # type: ignore[arg-type]
    finally:
        search_families._search_1d = real  # type: ignore[assignment]
    return seen[0]


def test_every_root_and_solution_equals_the_reference(compiled: None) -> None:
    rng = np.random.default_rng(21)
    roots = solutions = 0
    for name, robot in robots():
        ik = IKContext(robot.model, np.array([[-PI] * 6, [PI] * 6]))
        s = prepared_chain(ik, robot.end_effectors[0])[0]
        for _ in range(2 if name == "paper" else 1):
            T = robot.fkine(rng.uniform(-PI, PI, 6))
            kind, args = raw_search(s, T)
            err = (search_families.two_parallel_error if kind == 1
                   else search_families.two_intersecting_error)
            with kernels("numpy"):
                ref = search_1d(err, args, 3, search_families.SAMPLES_1D)
                mine_numpy = search_ik(s, T, np.zeros(6))
            got = search_compiled.compiled_1d(kind, args, search_families.SAMPLES_1D)
            assert got is not None
            for a, b in ((ref[0], got[0]), (ref[2], got[2])):  # the roots, the touches
                both_ways([np.append(x, p) for x, p, _ in a],
                          [np.append(x, p) for x, p, _ in b], 1e-9)
                assert all(abs(ea - eb) <= 1e-9 for (_, _, ea), (_, _, eb) in
                           zip(sorted(a, key=lambda r: r[0][0]),
                               sorted(b, key=lambda r: r[0][0]), strict=True))
            assert abs(ref[1][2] - got[1][2]) <= 1e-12  # the least-error sample
            both_ways([q for q, _, _ in mine_numpy],
                      [q for q, _, _ in search_ik(s, T, np.zeros(6))], 1e-9)
            roots += len(got[0])
            solutions += len(mine_numpy)
    assert roots >= 20 and solutions >= 20


def test_ikine_all_uses_the_compiled_search(compiled: None) -> None:
    robot = acdm.load("examples/paper-6dof.yaml")
    q = np.array([0.3, 0.2, -0.5, 0.4, 0.6, -0.2])
    T = robot.fkine(q)
    calls: list[int] = []
    real = search_compiled.compiled_1d

    def counted(*a):  # type: ignore[no-untyped-def]
        found = real(*a)
        calls.append(found is not None)
        return found

    search_families.compiled_1d = counted  # type: ignore[assignment]
    try:
        s = robot.ikine_all(T, q)
    finally:
        search_families.compiled_1d = real  # type: ignore[assignment]
    assert calls == [True] and s.method == "search" and s.exact.all()
    with kernels("numpy"):
        ref = robot.ikine_all(T, q)
    assert len(s) == len(ref) > 6
    # the same rows, whole turns included, within 1e-9 rad both ways (rows at one
    # distance from q0 may come in another order)
    D = np.abs(s.q[:, None, :] - ref.q[None, :, :]).max(axis=2)
    assert D.min(axis=0).max() <= 1e-9 and D.min(axis=1).max() <= 1e-9
    assert np.abs(s.q[0] - ref.q[0]).max() <= 1e-9


@pytest.mark.parametrize("backend", ["numba", "numpy"])
def test_the_narrow_window_is_found_either_way(compiled: None, backend: str) -> None:
    """The offset-wrist 5R's pointing target 0: 4 of its 8 roots within 0.2° of q1
    (acdm.ik.closed.search.FAST_TOL), compiled and in the numpy reference."""
    import json

    from tests.ik.closed.test_pointing_forms import UNIONS_FILE, arm, solve

    row = json.loads(UNIONS_FILE.read_text(encoding="utf-8"))["arms"]["offset wrist"][0]
    robot, ik = arm("offset wrist")
    with kernels(backend):
        _, exact, _ = solve(robot, ik, np.array(row["q"]))
    assert len(row["solutions"]) == 8
    both_ways(list(exact), [np.array(x) for x in row["solutions"]], 1e-6)


def test_the_2d_search_compiled_equals_the_reference(compiled: None) -> None:
    """The general 6R chain (acdm.ik.kernels.search_2d_kernel): every solution of the
    compiled 2D search is one of the numpy reference's within 1e-9 rad, both ways (a
    36 × 36 grid here, to keep the numpy side short; ikine_all's default is 72 × 72)."""
    robot = random_arm("general 6R", 0)
    ik = IKContext(robot.model, np.array([[-PI] * 6, [PI] * 6]))
    s = prepared_chain(ik, robot.end_effectors[0])[0]
    rng = np.random.default_rng(1)
    calls: list[bool] = []
    real = search_compiled.compiled_2d

    def counted(*a):  # type: ignore[no-untyped-def]
        found = real(*a)
        calls.append(found is not None)
        return found

    compared = 0
    for _ in range(2):
        q = rng.uniform(-PI, PI, 6)
        T = robot.fkine(q)
        with kernels("numpy"):
            ref = search_ik(s, T, np.zeros(6), 36)
        search_families.compiled_2d = counted  # type: ignore[assignment]
        try:
            got = search_ik(s, T, np.zeros(6), 36)
        finally:
            search_families.compiled_2d = real  # type: ignore[assignment]
        both_ways([x for x, _, _ in ref], [x for x, _, _ in got], 1e-9)
        assert [e for _, e, _ in ref].count(True) == [e for _, e, _ in got].count(True)
        compared += len(got)
    assert calls == [True, True] and compared >= 4
