"""The compiled closed forms (acdm.ik.closed.compiled, acdm.ik.kernels.closed_kernel)
against the numpy path of ikine_all: the same solutions in the same order with the
same flags (values to rounding) on random arms of every family with a kernel, the
classic arms, a chain solved from the tool back, vendor ranges wider than 2π, singular
and unreachable targets; the batch equals one call per target; bad input gives the
numpy path's errors."""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager

import numpy as np
import pytest

from acdm.errors import ModelError
from acdm.ik.closed import compiled
from acdm.ik.closed.every import CLOSED, ikine_all, ikine_all_batch
from acdm.ik.closed.solutions import IKSolutions
from acdm.ik.context import IKContext
from acdm.kinematics.kernels import backend
from tests.ik.arms import arms
from tests.ik.closed.families import CLASSIC_ROWS, dh_robot, random_arm

PI = np.pi
KERNEL_FAMILIES = [f for f, form in CLOSED.items() if form.kernel]


@contextmanager
def kernels(name: str) -> Iterator[None]:
    before = backend.active().name
    backend.select(name)
    try:
        yield
    finally:
        backend.select(before)


def same(a: IKSolutions, b: IKSolutions, q0: np.ndarray | None = None) -> None:
    """The same solutions in the same order; rows at the same distance from ``q0``
    (a wrist flip at a singular pose) may swap, their order decided by rounding."""
    assert (a.family, a.method, a.tol) == (b.family, b.method, b.tol)
    assert len(a) == len(b)
    order = np.arange(len(b))
    if q0 is not None and len(a):
        da, db = np.linalg.norm(a.q - q0, axis=1), np.linalg.norm(b.q - q0, axis=1)
        assert np.allclose(da, db, rtol=0, atol=1e-9)
        for i in range(len(a)):  # the row of b, among those as far from q0, equal to a's
            ties = np.where(np.abs(db - da[i]) <= 1e-9)[0]
            gaps = np.max(np.abs(b.q[ties] - a.q[i]), axis=1)
            order[i] = ties[int(np.argmin(gaps))]
    b_q, b_exact, b_singular = b.q[order], b.exact[order], b.singular[order]
    assert np.array_equal(a.exact, b_exact) and np.array_equal(a.singular, b_singular)
    assert np.allclose(a.q, b_q, rtol=0, atol=1e-9)
    scale = max(1.0, float(np.max(np.abs(a.err_pos), initial=0.0)))
    assert np.allclose(a.err_pos, b.err_pos[order], rtol=1e-6, atol=1e-9 * scale)
    assert np.allclose(a.err_rot, b.err_rot[order], rtol=1e-6, atol=1e-9)


def compare(ik: IKContext, targets: list[np.ndarray], starts: list[np.ndarray]) -> int:
    with kernels("numba"):
        fast = [ikine_all(ik, T, q) for T, q in zip(targets, starts, strict=True)]
        assert all(s.method == "closed form" for s in fast)
        batch = ikine_all_batch(ik, np.array(targets), np.array(starts))
    with kernels("numpy"):
        slow = [ikine_all(ik, T, q) for T, q in zip(targets, starts, strict=True)]
    for a, b, c, q0 in zip(fast, slow, batch, starts, strict=True):
        same(a, b, q0)
        same(c, a)
        assert np.array_equal(c.q, a.q)
    return sum(s.count_exact for s in fast)


def full(robot: object) -> IKContext:
    model = robot.model  # type: ignore[attr-defined]
    return IKContext(model, np.array([[-PI] * 6, [PI] * 6]))


@pytest.mark.parametrize("family", KERNEL_FAMILIES)
def test_random_arms_match_the_numpy_path(family: str) -> None:
    rng = np.random.default_rng(11)
    for seed in range(3):
        robot = random_arm(family, seed)
        q = rng.uniform(-PI, PI, (12, 6))
        assert compare(full(robot), list(robot.fkine(q)), list(rng.uniform(-1, 1, (12, 6)))) > 0


@pytest.mark.parametrize("name", [*CLASSIC_ROWS, "ur5-like", "kuka-like", "abb-like",
                                  "fanuc-like"])
def test_classic_arms_with_their_ranges_match(name: str) -> None:
    robot = dh_robot(name, CLASSIC_ROWS[name]) if name in CLASSIC_ROWS else arms()[name].robot
    ik = full(robot) if name in CLASSIC_ROWS else arms()[name].ik  # vendor ranges, ±350°
    rng = np.random.default_rng(5)
    lo, hi = ik.qlim
    q = rng.uniform(np.maximum(lo, -PI), np.minimum(hi, PI), (10, 6))
    compare(ik, list(robot.fkine(q)), list(q + rng.normal(0, 0.2, q.shape)))


def test_tool_back_singular_and_unreachable_targets_match() -> None:
    rows = [(0.0, 0.0, 300.0, 0.0), (1.2, 0.0, 0.0, 0.4), (-1.0, 0.0, 150.0, 0.0),
            (0.9, 250.0, 40.0, 0.3), (0.0, 300.0, -30.0, 0.0), (1.4, 200.0, 10.0, 0.0)]
    shoulder = dh_robot("shoulder", rows)  # solved from the tool back
    rng = np.random.default_rng(9)
    compare(full(shoulder), list(shoulder.fkine(rng.uniform(-PI, PI, (8, 6)))),
            list(rng.uniform(-1, 1, (8, 6))))
    for name, q in (("kuka-like", [0.3, -0.8, 0.5, 0.7, 0.0, -0.4]),  # wrist aligned
                    ("ur5-like", [0.2, -1.0, 1.2, 0.4, 0.0, 0.3])):
        arm = arms()[name]
        T = arm.robot.fkine(np.array(q))
        far = T.copy()
        far[:3, 3] *= 50.0
        compare(full(arm.robot), [T, far], [np.array(q), np.zeros(6)])
        with kernels("numba"):
            s = ikine_all(full(arm.robot), T, np.array(q))
        assert s.singular.any() and np.all(np.isfinite(s.q))


def test_bad_input_gives_the_numpy_paths_errors() -> None:
    arm = arms()["ur5-like"]
    ik = full(arm.robot)
    T = arm.robot.fkine(np.full(6, 0.3))
    with kernels("numba"):
        listed = ikine_all(ik, T.tolist(), [0.3] * 6)  # converted, then compiled
        assert listed.method == "closed form" and len(listed) > 0
        for bad_T, bad_q, match in ((np.full((4, 4), np.nan), None, "finite"),
                                    (T[:3], None, "finite"), (T, np.zeros(5), "q0")):
            with pytest.raises(ModelError, match=match):
                ikine_all(ik, bad_T, bad_q)
    wide = IKContext(arm.model, np.array([[-9 * PI] * 6, [9 * PI] * 6]))
    messages = []
    for name in ("numba", "numpy"):
        with kernels(name), pytest.raises(ModelError, match="whole-turn") as info:
            ikine_all(wide, T)
        messages.append(str(info.value))
    assert messages[0] == messages[1]


def test_the_numpy_backend_does_not_load_the_kernels() -> None:
    arm = arms()["ur5-like"]
    with kernels("numpy"):
        assert not compiled.active()
        s = ikine_all(full(arm.robot), arm.robot.fkine(np.full(6, 0.2)))
    assert s.method == "closed form" and s.count_exact == 8


@pytest.mark.parametrize("family", KERNEL_FAMILIES)
def test_the_low_level_solver_writes_the_closed_forms_angle_sets(family: str) -> None:
    from acdm.ik.closed.every import closed_form, closed_solver, prepared_chain

    robot = random_arm(family, 1)
    ik = full(robot)
    s, fam, reverse = prepared_chain(ik, ik.branch(None).end_effector)
    rng = np.random.default_rng(3)
    with kernels("numba"):
        solver = closed_solver(ik)
        assert solver is not None
        out = solver.buffer()
        for q in rng.uniform(-PI, PI, (6, 6)):
            T = robot.fkine(q)
            m = solver.solve_into(T, out)
            target, free = (np.linalg.inv(T), np.zeros(6)) if reverse else (T, np.zeros(6))
            ref = [(x[::-1] * -1 if reverse else x, e, d)
                   for x, e, d in closed_form(s, fam, target, free)]
            assert m == len(ref) and m >= 1
            for row, (x, e, d) in zip(out[:m], ref, strict=True):
                assert np.allclose(row[:6], x, rtol=0, atol=1e-9)
                assert int(row[6]) == int(e) + 2 * int(d)
            assert np.min(np.max(np.abs(out[:m, :6] - q), axis=1)) < 1e-8  # q is among them
        with pytest.raises(ModelError, match="out must be"):
            solver.solve_into(T, np.empty((4, 7)))
        with pytest.raises(ModelError, match="finite"):
            solver.solve_into(np.full((4, 4), np.nan), out)
    with kernels("numpy"):
        assert closed_solver(ik) is None
