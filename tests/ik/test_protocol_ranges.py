"""The IK protocol on arms with tight joint ranges (tests/ik/arms.py), default settings.

10,000 reachable targets (FK of joint vectors in the ranges, 30 % of them with one
rotary joint within 0.1 rad of a range end): at least 99.9 % solved, every success true
(pinocchio's FK of the returned q, inside the ranges). 1,000 unreachable targets, each
proven so here by a bound of its own: every one fails, and the reason is honest — "out
of reach" only with the bound that proves it, "no solution found in N attempts" with
what to try otherwise.
"""

from __future__ import annotations

import numpy as np
import pytest

from acdm.ik.api import ikine_batch
from acdm.ik.context import branch_context
from acdm.ik.options import DEFAULT_RESTARTS, DEFAULT_TOL
from acdm.kinematics.transforms import rot_axis
from tests.ik.arms import Arm, arms, joint_samples

pin_model = pytest.importorskip("tests.kinematics.pin_model")

N_REACHABLE = 10_000
N_UNREACHABLE = 1_000
NEAR = 0.1  # rad from a range end
ATTEMPTS = f"no solution found in {DEFAULT_RESTARTS + 1} attempts (best error:"


def _split(total: int) -> list[int]:
    names = list(arms())
    base, extra = divmod(total, len(names))
    return [base + (k < extra) for k in range(len(names))]


def _near_end(arm: Arm, q: np.ndarray) -> np.ndarray:
    lo, hi = arm.qlim
    d = np.minimum(q - lo, hi - q)[:, arm.revolute]
    return (d < NEAR).any(axis=1)


def assert_true_successes(arm: Arm, targets: np.ndarray, result) -> None:  # type: ignore[no-untyped-def]
    """Every success is one by an outside FK (pinocchio), inside the ranges."""
    ok = result.success
    q = result.q[ok]
    assert np.all((q >= arm.qlim[0]) & (q <= arm.qlim[1]))
    T = pin_model.fk_pin(arm.model.chain(), q)
    pos = np.linalg.norm(T[:, :3, 3] - targets[ok][:, :3, 3], axis=1)
    R = targets[ok][:, :3, :3] @ np.swapaxes(T[:, :3, :3], 1, 2)
    angle = np.arccos(np.clip((np.trace(R, axis1=1, axis2=2) - 1) / 2, -1, 1))
    assert pos.max(initial=0) <= DEFAULT_TOL * (1 + 1e-6)
    assert angle.max(initial=0) <= 2e-6  # arccos loses digits near 0; err_rot is exact


def assert_honest_failure(reason: str) -> None:
    """A failure no bound proves: how hard the solver looked and what to try."""
    assert reason.startswith(ATTEMPTS), reason
    assert "out of reach" not in reason
    assert "restarts" in reason and "q0" in reason


def test_the_arms_are_what_the_protocol_asks_for() -> None:
    every = arms()
    assert len(every) >= 8
    kinds = {name: "".join("R" if r else "D" for r in a.revolute) for name, a in every.items()}
    assert sum(k == "RRRRRR" for k in kinds.values()) >= 4  # industrial 6R arms
    assert "RRRRRRR" in kinds.values()  # redundant
    assert any("D" in k for k in kinds.values())  # prismatic joints
    assert "RR" in kinds.values()  # planar 2R
    spans = np.concatenate([a.qlim[1] - a.qlim[0] for a in every.values()])
    assert spans.min() < 2 * np.pi  # ranges with a gap (±170°, asymmetric) …
    assert np.isclose(spans, 2 * np.pi).any()  # … and ±π


def test_reachable_targets_near_the_range_ends_are_solved_with_the_defaults() -> None:
    rng = np.random.default_rng(15)
    solved = total = near = 0
    for (name, arm), n in zip(arms().items(), _split(N_REACHABLE), strict=True):
        q_true, _ = joint_samples(arm, n, rng, near_end=0.3)
        targets = arm.robot.fkine(q_true)
        result = ikine_batch(arm.ik, targets)
        assert_true_successes(arm, targets, result)
        for reason in np.asarray(result.reasons)[~result.success]:
            assert_honest_failure(reason)  # reachable: never "out of reach"
        assert all(r == "converged" for r in np.asarray(result.reasons)[result.success])
        solved += int(result.success.sum())
        total += n
        near += int(_near_end(arm, q_true).sum())
        assert result.success.mean() >= 0.995, (name, result.success.mean())
    assert total == N_REACHABLE
    assert near >= 0.2 * total
    assert solved >= 0.999 * total, solved / total


def _sphere_bound(arm: Arm) -> tuple[np.ndarray, float]:
    """A point on the first axis and a bound on the tool's distance from it, by the
    triangle inequality over the D-H rows (each row moves by ``a`` then ``d``, a
    prismatic row by its offset plus its travel) and the tool offset."""
    bound = 0.0
    rows = [inst.dh for inst in arm.robot.instances]
    for k, dh in enumerate(rows):
        assert dh is not None
        if k > 0:
            bound += abs(float(dh.a))
        d = float(dh.d)
        if arm.revolute[k]:
            bound += abs(d)
        else:
            bound += max(abs(d + arm.qlim[0, k]), abs(d + arm.qlim[1, k]))
    tool = arm.robot.description.tool
    if tool is not None:
        bound += float(np.linalg.norm([float(v) for v in tool.xyz]))
    first = rows[0]
    point = np.array([float(first.a), 0.0, 0.0])  # on joint 1's axis (alpha_0 = 0)
    return point, bound


def _tube(arm: Arm) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
    """Axis 1 (a point ``o1``, direction ``z1``), a point ``o2`` on axis 2 at q = 0 and
    a bound ``B`` on the tool's distance from ``o2``: as joint 1 turns, ``o2`` runs on a
    circle about axis 1, and the tool stays within ``B`` of that circle."""
    kernel = branch_context(arm.ik).kernel
    before, _ = kernel.frames(np.zeros(arm.dof))
    o1, z1, o2 = before[0, :3, 3], before[0, :3, 2], before[1, :3, 3]
    travel = sum(max(abs(lo), abs(hi)) for lo, hi, r in zip(*arm.qlim, arm.revolute, strict=True)
                 if not r)
    B = float(np.linalg.norm(kernel.consts[2:, :3, 3], axis=-1).sum()) + travel
    return o1, z1, o2, B


def _circle_distance(p: np.ndarray, o1: np.ndarray, z1: np.ndarray,
                     o2: np.ndarray) -> np.ndarray:
    h2 = (o2 - o1) @ z1
    rho = np.linalg.norm((o2 - o1) - h2 * z1)
    rel = p - o1
    h = rel @ z1
    r = np.linalg.norm(rel - h[:, None] * z1, axis=1)
    return np.hypot(r - rho, h - h2)


def _random_rotations(rng: np.random.Generator, n: int) -> np.ndarray:
    axes = rng.normal(size=(n, 3))
    axes /= np.linalg.norm(axes, axis=1, keepdims=True)
    return np.array([rot_axis(a, t)[:3, :3] for a, t in zip(axes, rng.uniform(0, np.pi, n),
                                                               strict=True)])


def _unreachable(arm: Arm, n: int, rng: np.random.Generator) -> tuple[np.ndarray, list[str]]:
    """``n`` targets no joint vector reaches, and the kind of proof of each."""
    targets = np.tile(np.eye(4), (n, 1, 1))
    targets[:, :3, :3] = _random_rotations(rng, n)
    kinds: list[str] = []
    centre, bound = _sphere_bound(arm)
    reach = branch_context(arm.ik).reach
    planar = arm.name in ("scara", "planar-2r")
    parts = np.array_split(np.arange(n), 4 if planar else 3)
    # beyond the triangle-inequality bound of the whole arm
    first = parts[0]
    d = rng.normal(size=(first.size, 3))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    targets[first, :3, 3] = centre + d * bound * rng.uniform(1.001, 2.0, (first.size, 1))
    kinds += ["sphere"] * first.size
    if planar:
        # every axis vertical: the tool's z axis never tilts, its height is the travel's
        T0 = arm.robot.fkine(rng.uniform(*arm.qlim, (50, arm.dof)))
        assert np.allclose(T0[:, :3, 2], T0[0, :3, 2], atol=1e-12)
        z_tool = T0[0, :3, 2]
        heights = arm.robot.fkine(np.array([arm.qlim[0], arm.qlim[1]]))[:, 2, 3]
        q_in = rng.uniform(*arm.qlim, (n, arm.dof))
        inside = arm.robot.fkine(q_in)
        tilt, high, hole = parts[1], parts[2], parts[3]
        for i in tilt:
            axis = np.cross(z_tool, rng.normal(size=3))
            targets[i] = inside[i]
            targets[i, :3, :3] = rot_axis(axis / np.linalg.norm(axis),
                                          rng.uniform(0.01, 1.0))[:3, :3] @ inside[i, :3, :3]
        kinds += ["tilt"] * tilt.size
        targets[high] = inside[high]
        targets[high, 2, 3] = heights.max() + rng.uniform(1.0, 100.0, high.size)
        kinds += ["height"] * high.size
        # closer to the first axis than the difference of the two arm links allows
        links = [abs(float(inst.dh.a)) for inst in arm.robot.instances[1:3]]  # type: ignore[union-attr]
        tool = arm.robot.description.tool
        if arm.name == "planar-2r":
            assert tool is not None
            links = [links[0], abs(float(tool.xyz[0]))]
        inner = abs(links[0] - links[1])
        r = inner * np.sqrt(rng.uniform(0, 0.8, hole.size))
        phi = rng.uniform(-np.pi, np.pi, hole.size)
        targets[hole] = inside[hole]
        targets[hole, 0, 3], targets[hole, 1, 3] = r * np.cos(phi), r * np.sin(phi)
        kinds += ["hole"] * hole.size
        return targets, kinds
    rest = np.concatenate(parts[1:])
    if arm.name == "stanford-like":
        # the wrist centre w = p − 263·z_tool is sqrt(154² + d3²) from the shoulder
        # (the offset d2 and the stroke d3 are perpendicular), d3 ≥ 200: never nearer
        # than sqrt(154² + 200²)
        R = targets[rest, :3, :3]
        d = rng.normal(size=(rest.size, 3))
        d /= np.linalg.norm(d, axis=1, keepdims=True)
        near = np.hypot(154.0, arm.qlim[0, 2])
        w = d * near * rng.uniform(0.1, 0.95, (rest.size, 1))
        targets[rest, :3, 3] = w + 263.0 * R[:, :, 2]
        kinds += ["wrist"] * rest.size
        return targets, kinds
    # within the arm's reach bound, but out of the tube about joint 2's circle
    o1, z1, o2, B = _tube(arm)
    points: list[np.ndarray] = []
    while len(points) < rest.size:
        p = o1 + rng.normal(size=(4000, 3)) * reach / 2
        keep = ((_circle_distance(p, o1, z1, o2) > B * 1.02 + 1.0)
                & (np.linalg.norm(p - o1, axis=1) < reach * 0.999))
        points.extend(p[keep])
    targets[rest, :3, 3] = np.array(points[:rest.size])
    kinds += ["tube"] * rest.size
    return targets, kinds


def test_unreachable_targets_fail_and_say_why_honestly() -> None:
    rng = np.random.default_rng(16)
    total = 0
    for (name, arm), n in zip(arms().items(), _split(N_UNREACHABLE), strict=True):
        targets, kinds = _unreachable(arm, n, rng)
        result = ikine_batch(arm.ik, targets)
        assert not result.success.any(), name
        for reason, kind in zip(result.reasons, kinds, strict=True):
            if kind == "sphere":  # the arm's own reach bound proves these
                assert reason.startswith("target position is out of reach") and \
                    "reach bound" in reason, (name, reason)
            elif kind == "tilt":
                assert reason.startswith("target orientation is out of reach") and \
                    "parallel to" in reason, (name, reason)
            elif kind == "height":
                assert reason.startswith("target position is out of reach") and \
                    "coordinate along it" in reason, (name, reason)
            else:  # no bound of acdm's proves them: the solver ran and says so
                assert_honest_failure(reason)
        total += n
    assert total == N_UNREACHABLE


def test_a_failure_on_a_reachable_target_is_never_called_out_of_reach() -> None:
    """One attempt of two iterations misses most reachable targets: every miss says how
    hard the solver looked, none that the target is out of reach."""
    rng = np.random.default_rng(17)
    for arm in arms().values():
        targets = arm.robot.fkine(rng.uniform(*arm.qlim, (40, arm.dof)))
        result = ikine_batch(arm.ik, targets, restarts=0, max_iterations=2)
        assert (~result.success).sum() >= 10
        for reason in np.asarray(result.reasons)[~result.success]:
            assert reason.startswith("no solution found in 1 attempt (best error:"), reason
            assert "out of reach" not in reason and "restarts=0 now" in reason
