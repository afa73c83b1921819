"""The out-of-reach proofs (acdm.ik.bounds) never exclude a reachable pose, and the
table of first starts (acdm.ik.seeds) finds the nearest entry."""

from __future__ import annotations

import numpy as np
import pytest

from acdm.ik.bounds import out_of_reach
from acdm.ik.context import branch_context
from acdm.ik.seeds import distance_weights, nearest
from acdm.kinematics.transforms import rot_axis
from tests.ik.arms import arms
from tests.kinematics.kernels.conftest import ROBOTS

MASKS = [(1.0,) * 6, (1.0, 1.0, 1.0, 0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0, 1.0, 1.0)]


def _contexts() -> list[tuple[str, object]]:
    out: list[tuple[str, object]] = [(n, a.ik) for n, a in arms().items()]
    out += [(n, r.ik_context) for n, r in ROBOTS if len(r.end_effectors) == 1]
    return out


@pytest.mark.parametrize(("name", "ik"), _contexts())
def test_no_reachable_pose_is_called_out_of_reach(name: str, ik) -> None:  # type: ignore[no-untyped-def]
    """5,000 poses of joint vectors in the ranges, the ranges' corners among them, with
    every mask: no bound excludes one."""
    ctx = branch_context(ik)
    rng = np.random.default_rng(3)
    lo, hi = ik.qlim
    q = rng.uniform(lo, hi, (5000, ik.dof))
    q[:64] = np.where(rng.random((64, ik.dof)) < 0.5, lo, hi)  # range ends
    from acdm.kinematics.forward import fkine

    T = fkine(ik.model, q, ctx.end_effector).reshape(-1, 4, 4)
    for mask in MASKS:
        reasons = out_of_reach(ctx.bounds, T, mask, 1e-9, 1e-9, "mm")
        assert not any(reasons), (name, mask, next(r for r in reasons if r))


def test_parallel_axes_bound_orientation_and_height() -> None:
    scara = arms()["scara"]
    ctx = branch_context(scara.ik)
    assert ctx.bounds.axis is not None and abs(abs(ctx.bounds.axis[2]) - 1) < 1e-12
    low, high = ctx.bounds.along  # type: ignore[misc]
    assert np.isclose(high - low, 200.0)  # the stroke
    T = scara.robot.fkine(np.array([0.3, -0.4, 50.0, 1.0]))
    tilted = T.copy()
    tilted[:3, :3] = rot_axis(np.array([1.0, 0, 0]), 0.01)[:3, :3] @ T[:3, :3]
    above = T.copy()
    above[2, 3] = high + 1.0
    why = out_of_reach(ctx.bounds, np.stack([T, tilted, above]), (1.0,) * 6, 1e-6, 1e-6,
                       "mm")
    assert why[0] == ""
    assert why[1].startswith("target orientation is out of reach") and "0.01 rad" in why[1]
    assert why[2].startswith("target position is out of reach") and "travel" in why[2]
    # a mask that does not weigh rotation cannot be excluded by it
    assert out_of_reach(ctx.bounds, tilted[None], (1.0, 1.0, 1.0, 0.0, 0.0, 1.0), 1e-6,
                        1e-6, "mm") == [""]
    # an arm whose axes are not all parallel has no such bound
    assert branch_context(arms()["ur5-like"].ik).bounds.axis is None


@pytest.mark.parametrize("name", ["ur5-like", "panda-like", "stanford-like", "scara"])
def test_the_first_start_is_the_nearest_table_entry(name: str) -> None:
    arm = arms()[name]
    ctx = branch_context(arm.ik)
    table = ctx.starts
    assert np.all((table.q >= ctx.lower) & (table.q <= ctx.upper))
    rng = np.random.default_rng(5)
    targets = arm.robot.fkine(rng.uniform(*arm.qlim, (50, arm.dof)))
    for mask in MASKS:
        w = distance_weights(mask, ctx.length_scale)
        got = nearest(table, targets, w)
        T = arm.robot.fkine(table.q)  # the entries' poses, by the robot's FK
        dp = (targets[:, None, :3, 3] - T[None, :, :3, 3]) ** 2 * np.array(mask[:3])
        dr = ((targets[:, None, :3, :3] - T[None, :, :3, :3]) ** 2).sum((-1, -2))
        d = dp.sum(-1) / ctx.length_scale ** 2 + np.mean(mask[3:]) * dr
        np.testing.assert_allclose(d[np.arange(50), got], d.min(axis=1), rtol=1e-9,
                                   atol=1e-12)
