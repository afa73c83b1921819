"""IK behaviour: limits, masks, redundancy, trees, starts, honesty, bad targets."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import acdm.ik.batch as batch_module
from acdm.errors import ModelError, NotSupportedError
from acdm.ik import IKSolver, LevenbergMarquardt
from acdm.ik.options import DEFAULT_RESTARTS, make_options
from acdm.ik.solver import RawSolution
from acdm.kinematics import fk, rotz, trans
from tests.kinematics.robots import robot as random_robot
from tests.kinematics.robots import robot_mappings
from tests.kinematics.test_jacobian import load, sample_q


@pytest.fixture(scope="module")
def paper():  # type: ignore[no-untyped-def]
    return load("paper-6dof")


def test_solves_a_pose_and_reports_honestly(paper) -> None:  # type: ignore[no-untyped-def]
    q = np.array([0.3, -0.5, 0.8, 1.1, -0.7, 2.0])
    T = paper.fkine(q)
    r = paper.ikine(T)
    assert r.success and r.reason == "converged"
    assert r.err_pos <= 1e-6 and r.err_rot <= 1e-6 and r.iterations > 0
    np.testing.assert_allclose(paper.fkine(r.q), T, atol=1e-6)
    assert np.all(np.abs(r.q) <= np.pi + 1e-9)  # whole turns removed
    assert "solved" in str(r)


def test_start_at_the_solution_needs_no_iteration(paper) -> None:  # type: ignore[no-untyped-def]
    q = np.array([0.3, -0.5, 0.8, 1.1, -0.7, 2.0])
    r = paper.ikine(paper.fkine(q), q0=q)
    assert r.success and r.iterations == 0 and r.restarts == 0
    np.testing.assert_array_equal(r.q, q)


def test_start_near_the_solution_stays_on_its_branch(paper) -> None:  # type: ignore[no-untyped-def]
    q = np.array([0.3, -0.5, 0.8, 1.1, -0.7, 2.0])
    r = paper.ikine(paper.fkine(q), q0=q + 0.05)
    assert r.success and r.restarts == 0
    np.testing.assert_allclose(r.q, q, atol=1e-6)


def test_same_seed_same_answer(paper) -> None:  # type: ignore[no-untyped-def]
    T = paper.fkine(np.array([1.0, 0.2, -0.4, 0.3, 0.9, -1.2]))
    a, b = paper.ikine(T, seed=5), paper.ikine(T, seed=5)
    np.testing.assert_array_equal(a.q, b.q)
    assert a.iterations == b.iterations


def test_position_only_and_partial_masks(paper) -> None:  # type: ignore[no-untyped-def]
    q = sample_q(paper, 20, 1)
    T = paper.fkine(q)
    T_other = T @ rotz(1.0)  # same positions, other orientations about tool z
    res = paper.ikine_batch(T_other, mask=[1, 1, 1, 0, 0, 0])
    assert res.success.all()
    np.testing.assert_allclose(paper.fkine(res.q)[:, :3, 3], T[:, :3, 3], atol=1e-6)
    # booleans work as weights; x, y and the base-z rotation only
    res = paper.ikine_batch(T, mask=[True, True, False, False, False, True])
    assert res.success.all()
    got = paper.fkine(res.q)
    np.testing.assert_allclose(got[:, :2, 3], T[:, :2, 3], atol=1e-6)


def test_redundant_robot(paper) -> None:  # type: ignore[no-untyped-def]
    robot = load("redundant-7dof")
    q = sample_q(robot, 50, 2)
    res = robot.ikine_batch(robot.fkine(q))
    assert res.success.all()
    assert res.q.shape == (50, 7)


def test_joint_limits_are_respected_by_every_answer() -> None:
    robot = load("scara-4dof")  # D joint R3… stroke 0–150 mm
    d = [j for j, lim in enumerate(robot.limits) if lim.kind == "D"]
    q = sample_q(robot, 200, 3)
    q[:100, d] = robot.qlim[1, d]  # at the upper limit
    q[100:150, d] = robot.qlim[0, d]  # at the lower limit
    T = robot.fkine(q)
    res = robot.ikine_batch(T, mask=[1, 1, 1, 0, 0, 1])
    assert res.success.mean() > 0.99
    assert np.all((res.q >= robot.qlim[0]) & (res.q <= robot.qlim[1]))
    # a target that needs the stroke beyond its end: no answer, still within limits
    past = T[:20].copy()
    unit_stroke = np.zeros(robot.dof)
    unit_stroke[d[0]] = 1.0
    step = robot.fkine(unit_stroke)[:3, 3] - robot.fkine(np.zeros(robot.dof))[:3, 3]
    assert abs(np.linalg.norm(step) - 1.0) < 1e-12 and abs(abs(step[2]) - 1.0) < 1e-12
    past[:, :3, 3] += 10 * step  # 10 mm further along the (vertical) stroke than its end
    res = robot.ikine_batch(past[:10], q0=q[0], mask=[1, 1, 1, 0, 0, 1], restarts=3)
    assert np.all((res.q >= robot.qlim[0]) & (res.q <= robot.qlim[1]))
    assert not res.success.any()


def test_tree_end_effectors_keep_the_other_joints() -> None:
    robot = load("torso-two-arms")
    q = sample_q(robot, 1, 4)[0]
    for ee in robot.end_effectors:
        T = robot.fkine(q, ee)
        r = robot.ikine(T, q0=q + 0.3, end_effector=ee, mask=[1, 1, 1, 0, 0, 0])
        assert r.success
        off = [j for j in range(robot.dof) if j not in robot.model.joints(ee)]
        np.testing.assert_allclose(r.q[off], (q + 0.3)[off])
        np.testing.assert_allclose(robot.fkine(r.q, ee)[:3, 3], T[:3, 3], atol=1e-6)
    with pytest.raises(NotSupportedError, match="tree"):
        robot.ikine(np.eye(4))


def test_damped_least_squares_method(paper) -> None:  # type: ignore[no-untyped-def]
    q = sample_q(paper, 30, 5)
    res = paper.ikine_batch(paper.fkine(q), method="dls", max_iterations=300)
    assert res.success.mean() >= 0.9
    ok = res.success
    np.testing.assert_allclose(paper.fkine(res.q[ok]), paper.fkine(q)[ok], atol=1e-5)


def test_invalid_targets_fail_with_a_reason_and_no_exception(paper) -> None:  # type: ignore[no-untyped-def]
    good = paper.fkine(np.full(6, 0.4))
    nan = good.copy()
    nan[0, 3] = np.nan
    skewed = good.copy()
    skewed[:3, :3] *= 1.01
    mirror = good @ np.diag([1.0, 1.0, -1.0, 1.0])
    row = good.copy()
    row[3, 0] = 0.5
    res = paper.ikine_batch(np.stack([nan, good, skewed, mirror, row]))
    assert res.success.tolist() == [False, True, False, False, False]
    assert "not finite" in res.reasons[0]
    assert "orthonormal" in res.reasons[2]
    assert "det" in res.reasons[3]
    assert "last row" in res.reasons[4]
    assert np.isinf(res.err_pos[0]) and res.iterations[0] == 0
    single = paper.ikine(nan)
    assert not single.success and "not finite" in single.reason


def test_malformed_input_is_a_model_error(paper) -> None:  # type: ignore[no-untyped-def]
    T = np.eye(4)
    for bad, match in [(np.eye(3), "shape"), ([["a"] * 4] * 4, "numbers"),
                       (np.zeros((2, 4, 4)), "shape")]:
        with pytest.raises(ModelError, match=match):
            paper.ikine(bad)
    with pytest.raises(ModelError, match="shape"):
        paper.ikine_batch(T)
    with pytest.raises(ModelError, match="mask"):
        paper.ikine(T, mask=[1, 1, 1])
    with pytest.raises(ModelError, match="mask"):
        paper.ikine(T, mask=[0] * 6)
    with pytest.raises(ModelError, match="mask"):
        paper.ikine(T, mask=[1, 1, 1, -1, 0, 0])
    with pytest.raises(ModelError, match="tol"):
        paper.ikine(T, tol=0)
    with pytest.raises(ModelError, match="tol"):
        paper.ikine(T, tol=(1e-6, 1e-6, 1.0))  # type: ignore[arg-type]
    with pytest.raises(ModelError, match="restarts"):
        paper.ikine(T, restarts=-1)
    with pytest.raises(ModelError, match="max_iterations"):
        paper.ikine(T, max_iterations=0)
    with pytest.raises(ModelError, match="method"):
        paper.ikine(T, method="newton")
    with pytest.raises(ModelError, match="joint values"):
        paper.ikine(T, q0=np.zeros(5))
    with pytest.raises(ModelError, match="q0"):
        paper.ikine_batch(np.stack([T, T]), q0=np.zeros((3, 6)))


def test_success_is_decided_by_forward_kinematics(monkeypatch, paper) -> None:  # type: ignore[no-untyped-def]
    """A solver that claims convergence with a wrong q is not believed."""

    class Liar(LevenbergMarquardt):
        def solve(self, targets, q0, indices):  # type: ignore[no-untyped-def]
            n = targets.shape[0]
            return RawSolution(np.zeros((n, 6)), np.ones(n, dtype=bool),
                               np.ones(n, dtype=np.int64), np.zeros(n, dtype=np.int64))

    monkeypatch.setitem(batch_module.SOLVERS, "lm", Liar)
    r = paper.ikine(paper.fkine(np.full(6, 0.5)))
    assert not r.success and "forward kinematics" in r.reason


def test_unreachable_single_target(paper) -> None:  # type: ignore[no-untyped-def]
    r = paper.ikine(trans(0, 0, -1200))  # below the base, inside the crude reach bound
    assert not r.success and r.restarts == DEFAULT_RESTARTS and "no solution" in r.reason
    assert np.all(np.isfinite(r.q)) and r.err_pos > 1.0


def test_base_class_step_is_abstract(paper) -> None:  # type: ignore[no-untyped-def]
    from acdm.ik.batch import _problem
    from acdm.ik.context import branch_context

    solver = IKSolver(_problem(branch_context(paper), make_options()))
    with pytest.raises(NotImplementedError):
        solver.solve(paper.fkine(np.full(6, 0.2))[None], np.zeros((1, 6)), np.zeros(1, int))


def test_seed_none_draws_fresh_entropy(paper) -> None:  # type: ignore[no-untyped-def]
    T = paper.fkine(np.array([1.0, 0.2, -0.4, 0.3, 0.9, -1.2]))
    assert paper.ikine(T, seed=None).success
    a, b = make_options(seed=None).seed, make_options(seed=None).seed
    assert a >= 0 and b >= 0 and a != b


def test_defaults_agree_everywhere() -> None:
    import inspect

    from acdm.ik import api
    from acdm.ik.options import DEFAULT_MAX_ITERATIONS, DEFAULT_RESTARTS, DEFAULT_TOL
    from acdm.robot import Robot

    want = {"restarts": DEFAULT_RESTARTS, "max_iterations": DEFAULT_MAX_ITERATIONS,
            "tol": DEFAULT_TOL, "seed": 0, "method": "lm"}
    for f in (Robot.ikine, Robot.ikine_batch, api.ikine, api.ikine_batch):
        params = inspect.signature(f).parameters
        assert {k: params[k].default for k in want} == want, f


@settings(max_examples=20, deadline=None)
@given(robot_mappings(), st.integers(0, 2**32 - 1))
def test_random_robots_never_report_a_false_success(data, seed: int) -> None:  # type: ignore[no-untyped-def]
    robot = random_robot(data)
    rng = np.random.default_rng(seed)
    q = rng.uniform(robot.qlim[0], robot.qlim[1], (20, robot.dof))
    T = robot.fkine(q)
    T[10:, :3, 3] += rng.normal(size=(10, 3)) * 50  # some likely unreachable
    res = robot.ikine_batch(T, restarts=2, mask=[1, 1, 1, 0, 0, 0], seed=seed % 1000)
    ok = res.success
    assert np.all((res.q >= robot.qlim[0]) & (res.q <= robot.qlim[1]))
    got = fk(robot.model.chain(), res.q[ok])  # reference chain FK
    assert np.all(np.linalg.norm(got[:, :3, 3] - T[ok, :3, 3], axis=1) <= 1e-6)
    assert np.all(np.isfinite(res.err_pos)) and np.all(np.isfinite(res.q))
