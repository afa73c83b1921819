"""The compiled IK gives the reference solver's answers, and Robot.ikine's one-call path
gives the general path's results."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("numba")

import acdm.ik.batch as batch_module
from acdm.ik.compiled import compiled_solve
from acdm.ik.context import branch_context
from acdm.ik.options import make_options
from acdm.ik.single import ikine_fast
from acdm.kinematics.kernels import backend
from acdm.kinematics.transforms import trans
from acdm.robot import Robot
from tests.kinematics.kernels.conftest import ROBOTS

BY_NAME = dict(ROBOTS)
SERIAL = ["paper-6dof", "redundant-7dof", "scara-4dof", "cylindrical-5dof"]


def reference(robot: Robot, targets: np.ndarray, method: str, seed: int,
              **kw: int) -> tuple[object, object]:
    """(reference RawSolution, compiled RawSolution) from random starts."""
    options = make_options(method=method, seed=seed, **kw)  # type: ignore[arg-type]
    ctx = branch_context(robot)
    solver = batch_module.SOLVERS[method](batch_module._problem(ctx, options))
    idx = np.arange(len(targets), dtype=np.int64)
    start = batch_module._start_points(ctx, None, targets, options)
    return solver.solve(targets, start, idx), compiled_solve(solver, targets, None, idx)


@pytest.mark.parametrize("name", SERIAL)
@pytest.mark.parametrize("method", ["lm", "dls"])
def test_compiled_solver_follows_the_reference(name: str, method: str) -> None:
    robot = BY_NAME[name]
    rng = np.random.default_rng(11)
    targets = robot.fkine(rng.uniform(robot.qlim[0], robot.qlim[1], (25, robot.dof)))
    kw = {"max_iterations": 60, "restarts": 3}
    ref, fast = reference(robot, targets, method, seed=5, **kw)
    assert fast is not None
    assert_follows(ref, fast, method)


def assert_follows(ref: object, fast: object, method: str, solved: float = 0.0) -> None:
    """The same algorithm and draws: identical bookkeeping, q equal to rounding. LM
    matches exactly; DLS, which never rejects a step and whose fixed small damping lets
    a step near a singularity be radians long (wrapped into the range, not stopped at
    its end), may let rounding tip a borderline test, or grow into a different
    converged point of a redundant arm's null space, for a few targets."""
    same = (ref.iterations == fast.iterations) & (ref.restarts == fast.restarts)  # type: ignore[attr-defined]
    assert same.all() if method == "lm" else same.mean() >= 0.9
    np.testing.assert_array_equal(ref.converged[same], fast.converged[same])  # type: ignore[attr-defined]
    both = same & ref.converged  # type: ignore[attr-defined]
    assert both.mean() >= solved  # enough of them solved: the comparison means something
    close = np.all(np.abs(fast.q[both] - ref.q[both]) <= 1e-6, axis=1)  # type: ignore[attr-defined]
    assert close.all() if method == "lm" else close.mean() >= 0.9


@pytest.mark.parametrize("name", ["scara-4dof", "cylindrical-5dof", "redundant-7dof"])
@pytest.mark.parametrize("method", ["lm", "dls"])
def test_compiled_solver_follows_the_reference_from_the_limits(name: str, method: str) -> None:
    """Starts on the joint limits: steps that point out of the range freeze those joints
    and re-solve for the others (the prismatic columns scaled, as in the free step)."""
    robot = BY_NAME[name]
    rng = np.random.default_rng(12)
    n = 40
    targets = robot.fkine(rng.uniform(robot.qlim[0], robot.qlim[1], (n, robot.dof)))
    q0 = np.where(rng.random((n, robot.dof)) < 0.5, robot.qlim[0], robot.qlim[1])
    options = make_options(method=method, seed=2, max_iterations=60, restarts=3)
    ctx = branch_context(robot)
    solver = batch_module.SOLVERS[method](batch_module._problem(ctx, options))
    idx = np.arange(n, dtype=np.int64)
    ref = solver.solve(targets, q0, idx)
    fast = compiled_solve(solver, targets, q0, idx)
    assert fast is not None
    assert_follows(ref, fast, method, solved=0.5)


def test_one_call_path_follows_a_change_of_the_solver_constants(monkeypatch) -> None:  # type: ignore[no-untyped-def]
    """The per-options plan of Robot.ikine is rebuilt when a constant changes."""
    from acdm.ik import lm

    paper = BY_NAME["paper-6dof"]
    T = paper.fkine(np.full(6, 0.4))
    before = paper.ikine(T)
    monkeypatch.setattr(lm, "LAMBDA_ERROR", 50.0)
    after = paper.ikine(T)
    assert after.iterations != before.iterations
    assert_same_result(after, general(paper, T, None))


def test_not_compiled_for_other_solvers_or_kernels() -> None:
    robot = BY_NAME["paper-6dof"]

    class Other(batch_module.LevenbergMarquardt):
        pass

    ctx = branch_context(robot)
    targets = robot.fkine(np.zeros((1, 6)))
    solver = Other(batch_module._problem(ctx, make_options()))
    assert compiled_solve(solver, targets, None, np.zeros(1, dtype=np.int64)) is None
    backend.select("numpy")
    try:
        solver = batch_module.LevenbergMarquardt(batch_module._problem(ctx, make_options()))
        assert compiled_solve(solver, targets, None, np.zeros(1, dtype=np.int64)) is None
    finally:
        backend.select("auto")


def general(robot: Robot, T: np.ndarray, q0: np.ndarray | None, end_effector: object = None,
            **kw: object) -> object:
    options = make_options(**kw)  # type: ignore[arg-type]
    return batch_module.solve(robot.ik_context, T, q0, options, end_effector=end_effector,  # type: ignore[arg-type]
                              batch=False, workers=1)[0]


def assert_same_result(a: object, b: object) -> None:
    assert a is not None and b is not None
    for field in ("success", "iterations", "restarts", "reason"):
        assert getattr(a, field) == getattr(b, field), field
    np.testing.assert_allclose(a.q, b.q, atol=1e-9)  # type: ignore[attr-defined]
    for field in ("err_pos", "err_rot"):
        assert abs(getattr(a, field) - getattr(b, field)) <= 1e-12, field


@pytest.mark.parametrize("name", ["paper-6dof", "redundant-7dof", "scara-4dof"])
def test_one_call_path_equals_the_general_path(name: str) -> None:
    robot = BY_NAME[name]
    rng = np.random.default_rng(3)
    q_true = rng.uniform(robot.qlim[0], robot.qlim[1], (12, robot.dof))
    for i, T in enumerate(robot.fkine(q_true)):
        q0 = None if i % 2 else q_true[i] + 0.05
        options = make_options(seed=i)
        fast = ikine_fast(robot.ik_context, T, q0, options)
        assert_same_result(fast, general(robot, T, q0, seed=i))


def test_one_call_path_on_failures_masks_and_trees() -> None:
    paper = BY_NAME["paper-6dof"]
    T = trans(0, 0, -1200)  # unreachable, inside the reach bound
    options = make_options(restarts=2)
    assert_same_result(ikine_fast(paper.ik_context, T, None, options),
                       general(paper, T, None, restarts=2))
    T = paper.fkine(np.full(6, 0.3))
    mask = [1, 1, 1, 0, 0, 0]
    assert_same_result(ikine_fast(paper.ik_context, T, None, make_options(mask=mask)),
                       general(paper, T, None, mask=mask))
    tree = next(r for _, r in ROBOTS if len(r.end_effectors) > 1)
    ee = tree.end_effectors[1]
    q0 = np.full(tree.dof, 0.2)
    T = tree.fkine(np.full(tree.dof, 0.5), ee)
    assert_same_result(ikine_fast(tree.ik_context, T, q0, make_options(), ee),
                       general(tree, T, q0, ee))


def test_one_call_path_leaves_unusual_input_to_the_general_path() -> None:
    paper = BY_NAME["paper-6dof"]
    options = make_options()
    assert ikine_fast(paper.ik_context, np.eye(4).tolist(), None, options) is None  # type: ignore[arg-type]
    assert ikine_fast(paper.ik_context, np.diag([1.0, 1.0, -1.0, 1.0]), None, options) is None
    assert ikine_fast(paper.ik_context, trans(1e5, 0, 0), None, options) is None  # beyond reach
    r = paper.ikine(trans(1e5, 0, 0))
    assert not r.success and "out of reach" in r.reason


def test_one_call_path_on_starts_and_targets_the_kernel_does_not_take() -> None:
    """q0 as a list, integers, a strided or read-only view: converted and solved as
    q0 itself; a read-only or Fortran-ordered target goes to the general path; both
    give the general path's answer, and a q0 of the wrong length its error."""
    from acdm.errors import ModelError

    paper = BY_NAME["paper-6dof"]
    q = np.full(6, 0.3)
    T = paper.fkine(q)
    expected = general(paper, T, q)
    wide = np.zeros((6, 2))
    wide[:, 0] = q
    frozen = q.copy()
    frozen.flags.writeable = False
    for start in (q.tolist(), wide[:, 0], frozen):
        assert_same_result(paper.ikine(T, start), expected)
    assert_same_result(paper.ikine(T, np.zeros(6, dtype=np.int64)),
                       general(paper, T, np.zeros(6)))
    fixed = T.copy()
    fixed.flags.writeable = False
    for target in (fixed, np.asfortranarray(T)):
        assert ikine_fast(paper.ik_context, target, q, make_options()) is None
        assert_same_result(paper.ikine(target, q), expected)
    with pytest.raises(ModelError, match="expected 6 joint values, got 5"):
        paper.ikine(T, np.zeros(5))
    with pytest.raises(ModelError, match="expected 6 joint values, got 7"):
        paper.ikine(T, [0.0] * 7)


def test_batches_on_threads_equal_one_thread() -> None:
    paper = BY_NAME["paper-6dof"]
    rng = np.random.default_rng(5)
    T = paper.fkine(rng.uniform(paper.qlim[0], paper.qlim[1], (300, 6)))
    one = paper.ikine_batch(T, workers=1)
    two = paper.ikine_batch(T, workers=2)
    np.testing.assert_array_equal(one.q, two.q)
    np.testing.assert_array_equal(one.iterations, two.iterations)
    assert one.success.all()
    r = paper.ikine(T[0])  # target 0 draws as a single target does
    np.testing.assert_allclose(r.q, one.q[0], atol=1e-9)


@pytest.mark.parametrize("name", ["kuka-like", "abb-like", "ur5-like", "stanford-like", "scara"])
@pytest.mark.parametrize("method", ["lm", "dls"])
def test_compiled_solver_follows_the_reference_on_tight_ranges(name: str, method: str) -> None:
    """Ranges shorter than a turn and ±π: steps wrapped by whole turns, steps into a
    range's gap blocked, restarts from the same sequence — and targets near the ends."""
    from tests.ik.arms import arms, joint_samples

    arm = arms()[name]
    q, _ = joint_samples(arm, 40, np.random.default_rng(13), near_end=0.5)
    targets = arm.robot.fkine(q)
    options = make_options(method=method, seed=4, max_iterations=60, restarts=6)
    ctx = branch_context(arm.ik)
    solver = batch_module.SOLVERS[method](batch_module._problem(ctx, options))
    idx = np.arange(len(targets), dtype=np.int64)
    start = batch_module._start_points(ctx, None, targets, options)
    ref = solver.solve(targets, start, idx)
    fast = compiled_solve(solver, targets, None, idx)
    assert fast is not None
    assert_follows(ref, fast, method, solved=0.5)
    assert (ref.restarts > 0).any()  # the restart points were compared too
