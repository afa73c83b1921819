"""The IK protocol: FK targets of random q within the limits are solved (≥ 99.9 % with
restarts), no success is false (checked by pinocchio's FK of the returned q), and
unreachable targets (beyond the reach bound, and inside it but provably out of reach)
all fail."""

from __future__ import annotations

import numpy as np
import pytest

from acdm.ik.context import branch_context
from acdm.ik.options import DEFAULT_RESTARTS
from acdm.kinematics.chain import fk_all
from acdm.kinematics.compiled import CompiledChain
from acdm.kinematics.jacobian import chain_axes
from acdm.robot import Robot
from tests.kinematics.test_jacobian import load

ROBOTS = ["paper-6dof", "redundant-7dof"]
N_REACHABLE = 10_000
N_UNREACHABLE = 1_000
TOL = 1e-6


def fk_reference(robot: Robot, q: np.ndarray) -> np.ndarray:
    """Tool poses by pinocchio (an outside FK) when installed, else by acdm's FK."""
    try:
        from tests.kinematics.pin_model import fk_pin
    except ImportError:  # pragma: no cover - pinocchio is a test dependency
        return robot.fkine(q)
    return fk_pin(robot.model.chain(), q)


def assert_no_false_success(robot: Robot, targets: np.ndarray, result) -> None:  # type: ignore[no-untyped-def]
    ok = result.success
    q = result.q[ok]
    assert np.all((q >= robot.qlim[0]) & (q <= robot.qlim[1]))
    T = fk_reference(robot, q)
    pos = np.linalg.norm(T[:, :3, 3] - targets[ok][:, :3, 3], axis=1)
    R_err = targets[ok][:, :3, :3] @ np.swapaxes(T[:, :3, :3], 1, 2)
    angle = np.arccos(np.clip((np.trace(R_err, axis1=1, axis2=2) - 1) / 2, -1, 1))
    assert pos.max(initial=0) <= TOL * (1 + 1e-6)
    assert angle.max(initial=0) <= 2e-6  # arccos loses digits near 0; err_rot is exact
    np.testing.assert_allclose(result.err_pos[ok], pos, atol=1e-9)


@pytest.mark.parametrize("name", ROBOTS)
def test_reachable_targets_are_solved(name: str) -> None:
    robot = load(name)
    rng = np.random.default_rng(2024)
    q_true = rng.uniform(robot.qlim[0], robot.qlim[1], (N_REACHABLE, robot.dof))
    targets = robot.fkine(q_true)
    result = robot.ikine_batch(targets, seed=1)
    assert result.success_rate >= 0.999, result.success_rate
    assert all(r == "converged" for r, s in zip(result.reasons, result.success, strict=True)
               if s)
    assert np.all(result.err_pos[result.success] <= TOL)
    assert np.all(result.err_rot[result.success] <= TOL)
    assert_no_false_success(robot, targets, result)


def _directions(rng: np.random.Generator, n: int) -> np.ndarray:
    d = rng.normal(size=(n, 3))
    return d / np.linalg.norm(d, axis=1, keepdims=True)


@pytest.mark.parametrize("name", ROBOTS)
def test_targets_beyond_the_reach_bound_fail(name: str) -> None:
    robot = load(name)
    ctx = branch_context(robot)
    rng = np.random.default_rng(7)
    targets = robot.fkine(rng.uniform(-np.pi, np.pi, (N_UNREACHABLE, robot.dof)))
    targets[:, :3, 3] = ctx.origin + _directions(rng, N_UNREACHABLE) * ctx.reach * rng.uniform(
        1.001, 3.0, (N_UNREACHABLE, 1))
    result = robot.ikine_batch(targets)
    assert not result.success.any()
    assert all("out of reach" in r and "reach bound" in r for r in result.reasons)
    assert np.all(result.err_pos > ctx.reach * 1e-3)


def _second_axis_bound(robot: Robot) -> tuple[np.ndarray, float]:
    """A point ``c`` where joint axes 1 and 2 meet and a bound ``B`` on ``|p_tool − c|``,
    computed here from the compiled chain after joint 2 (rotation about axis 1 keeps
    ``c`` fixed; the chain after joint 2 turns about axes through its own frame)."""
    chain = robot.model.chain()
    z, o = chain_axes(chain, fk_all(chain, np.zeros(robot.dof)))
    # closest points of the lines (o1, z1) and (o2, z2)
    w = o[0] - o[1]
    a, b, c_, d, e = z[0] @ z[0], z[0] @ z[1], z[1] @ z[1], z[0] @ w, z[1] @ w
    s, t = (b * e - c_ * d) / (a * c_ - b * b), (a * e - b * d) / (a * c_ - b * b)
    p1, p2 = o[0] + s * z[0], o[1] + t * z[1]
    assert np.linalg.norm(p1 - p2) < 1e-9, "axes 1 and 2 must intersect for this test"
    kernel = CompiledChain.of(chain)
    frame2 = np.eye(4)
    for k in range(2):
        frame2 = frame2 @ kernel.consts[k]
    bound = float(np.linalg.norm(kernel.consts[2:, :3, 3], axis=-1).sum())
    return p1, bound + float(np.linalg.norm(frame2[:3, 3] - p1))


@pytest.mark.parametrize("name", ROBOTS)
def test_unreachable_targets_inside_the_bound_fail(name: str) -> None:
    """Targets that pass the quick reach check go through the solver, which must fail."""
    robot = load(name)
    ctx = branch_context(robot)
    c, bound = _second_axis_bound(robot)
    assert bound < ctx.reach
    rng = np.random.default_rng(8)
    points = []
    while len(points) < N_UNREACHABLE:
        p = c + _directions(rng, 4 * N_UNREACHABLE) * bound * rng.uniform(
            1.02, 1.5, (4 * N_UNREACHABLE, 1))
        inside = np.linalg.norm(p - ctx.origin, axis=1) < ctx.reach * 0.999
        points.extend(p[inside])
    targets = robot.fkine(rng.uniform(-np.pi, np.pi, (N_UNREACHABLE, robot.dof)))
    targets[:, :3, 3] = np.array(points[:N_UNREACHABLE])
    result = robot.ikine_batch(targets)
    assert not result.success.any()
    assert not any("reach bound" in r for r in result.reasons)  # the solver ran
    assert all(r.startswith("no solution found in") and "out of reach" not in r
               for r in result.reasons)
    assert result.iterations.min() > 0 and np.all(result.restarts == DEFAULT_RESTARTS)
