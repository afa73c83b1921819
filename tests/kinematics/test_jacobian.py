"""Geometric Jacobians: finite differences, v = J·q̇, jacobe = Ad(T⁻¹)·J_spatial,
pinocchio, trees, and the point Jacobian."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from acdm.errors import ModelError, NotSupportedError
from acdm.io.robot_file import load_description
from acdm.kinematics import Chain, fk
from acdm.kinematics.jacobian import jacob0, jacobe, point_jacobian
from acdm.robot import Robot
from tests.kinematics import paper
from tests.kinematics.strategies import chains, random_q

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
# the serial and tree examples (the closed-chain ones have no Jacobian of this kind)
ROBOTS = ["arm-6dof", "cylindrical-5dof", "paper-6dof", "paper-6dof-formula1", "redundant-7dof",
          "scara-4dof", "spherical-wrist-6dof", "torso-two-arms"]
N = 1000


def load(name: str) -> Robot:
    return Robot(load_description(EXAMPLES / f"{name}.yaml"))


def fk_ref(robot: Robot, q: np.ndarray, ee: str | None = None) -> np.ndarray:
    """Tool poses by the reference chain FK (step matrices), whatever Robot.fkine runs."""
    return fk(robot.model.chain(ee), q[..., list(robot.model.joints(ee))])


def sample_q(robot: Robot, n: int, seed: int) -> np.ndarray:
    """Random q inside the limits (R joints also within ±π)."""
    rng = np.random.default_rng(seed)
    lo, hi = robot.qlim
    rot = np.array([lim.kind == "R" for lim in robot.limits])
    lo = np.where(rot, np.maximum(lo, -np.pi), lo)
    hi = np.where(rot, np.minimum(hi, np.pi), hi)
    return rng.uniform(lo, hi, (n, robot.dof))


def vee_skew(W: np.ndarray) -> np.ndarray:
    """The vector of the skew part of ``(..., 3, 3)``."""
    S = 0.5 * (W - np.swapaxes(W, -1, -2))
    return np.stack([S[..., 2, 1], S[..., 0, 2], S[..., 1, 0]], axis=-1)


def twist_fd(fkine, q: np.ndarray, dq: np.ndarray, h: float) -> np.ndarray:
    """``(N, 6)`` central-difference twist ``[v; ω]`` (base axes) along ``dq``."""
    Tp, Tm = fkine(q + h * dq), fkine(q - h * dq)
    v = (Tp[..., :3, 3] - Tm[..., :3, 3]) / (2 * h)
    R = fkine(q)[..., :3, :3]
    w = vee_skew((Tp[..., :3, :3] - Tm[..., :3, :3]) / (2 * h) @ np.swapaxes(R, -1, -2))
    return np.concatenate([v, w], axis=-1)


def jacobian_fd(fkine, q: np.ndarray, kinds: tuple[str, ...]) -> np.ndarray:
    """``(N, 6, dof)`` by central differences, one joint at a time (batched over N)."""
    cols = []
    for j, kind in enumerate(kinds):
        e = np.zeros(q.shape[-1])
        e[j] = 1.0
        cols.append(twist_fd(fkine, q, e, 1e-5 if kind == "R" else 1e-3))
    return np.stack(cols, axis=-1)


def relative_error(J: np.ndarray, ref: np.ndarray) -> float:
    """Max error per configuration, linear rows relative to their largest entry (≥ 1)."""
    size = np.maximum(1.0, np.abs(ref[..., :3, :]).max(axis=(-1, -2)))
    lin = np.abs(J[..., :3, :] - ref[..., :3, :]).max(axis=(-1, -2)) / size
    ang = np.abs(J[..., 3:, :] - ref[..., 3:, :]).max(axis=(-1, -2))
    return float(np.maximum(lin, ang).max())


@pytest.mark.parametrize("name", ROBOTS)
def test_finite_differences_on_every_example(name: str) -> None:
    robot = load(name)
    kinds = tuple(lim.kind for lim in robot.limits)
    q = sample_q(robot, N, 1)
    for ee in robot.end_effectors:
        J = jacob0(robot.model, q, ee)
        assert J.shape == (N, 6, robot.dof)
        ref = jacobian_fd(lambda x, ee=ee: fk_ref(robot, x, ee), q, kinds)
        assert relative_error(J, ref) <= 1e-7


@pytest.mark.parametrize("name", ROBOTS)
def test_robot_methods_agree_with_the_reference(name: str) -> None:
    """Robot.jacob0/jacobe may run compiled kernels; they must match this module."""
    robot = load(name)
    q = sample_q(robot, 200, 10)
    for ee in robot.end_effectors:
        assert relative_error(robot.jacob0(q, ee), jacob0(robot.model, q, ee)) <= 1e-12
        assert relative_error(robot.jacobe(q, ee), jacobe(robot.model, q, ee)) <= 1e-12
        assert relative_error(robot.jacob0(q[0], ee), jacob0(robot.model, q[0], ee)) <= 1e-12


@pytest.mark.parametrize("name", ["paper-6dof", "redundant-7dof", "cylindrical-5dof"])
def test_velocity_is_jacobian_times_qdot(name: str) -> None:
    robot = load(name)
    q = sample_q(robot, N, 2)
    qdot = np.random.default_rng(3).normal(size=q.shape)
    twist = np.einsum("nij,nj->ni", jacob0(robot.model, q), qdot)
    ref = twist_fd(lambda x: fk_ref(robot, x), q, qdot, 1e-6)
    scale = max(1.0, float(np.abs(ref[:, :3]).max()))
    assert np.abs(twist[:, :3] - ref[:, :3]).max() / scale <= 1e-7
    assert np.abs(twist[:, 3:] - ref[:, 3:]).max() <= 1e-7


def skew(p: np.ndarray) -> np.ndarray:
    out = np.zeros((*p.shape[:-1], 3, 3))
    out[..., 0, 1], out[..., 0, 2] = -p[..., 2], p[..., 1]
    out[..., 1, 0], out[..., 1, 2] = p[..., 2], -p[..., 0]
    out[..., 2, 0], out[..., 2, 1] = -p[..., 1], p[..., 0]
    return out


def adjoint(T: np.ndarray) -> np.ndarray:
    """``Ad(T)`` for twists ordered ``[v; ω]``: ``[[R, [p]×R], [0, R]]``."""
    R, p = T[..., :3, :3], T[..., :3, 3]
    out = np.zeros((*T.shape[:-2], 6, 6))
    out[..., :3, :3] = R
    out[..., :3, 3:] = skew(p) @ R
    out[..., 3:, 3:] = R
    return out


@pytest.mark.parametrize("name", ["paper-6dof", "redundant-7dof", "scara-4dof"])
def test_jacobe_is_adjoint_of_inverse_times_spatial_jacobian(name: str) -> None:
    robot = load(name)
    q = sample_q(robot, 300, 4)
    T = fk_ref(robot, q)
    J0 = jacob0(robot.model, q)
    # spatial Jacobian: the velocity of the point at the base origin, [I, [p]×; 0, I]·J0
    shift = np.tile(np.eye(6), (len(q), 1, 1))
    shift[:, :3, 3:] = skew(T[:, :3, 3])
    Js = shift @ J0
    Tinv = np.linalg.inv(T)
    np.testing.assert_allclose(jacobe(robot.model, q), adjoint(Tinv) @ Js, rtol=0, atol=1e-9)


def test_tree_columns_off_the_branch_are_zero() -> None:
    robot = load("torso-two-arms")
    q = sample_q(robot, 50, 5)
    for ee in robot.end_effectors:
        J = jacob0(robot.model, q, ee)
        on = list(robot.model.joints(ee))
        off = [j for j in range(robot.dof) if j not in on]
        assert off and np.all(J[..., off] == 0)
        assert np.abs(J[..., on]).max() > 0
        np.testing.assert_allclose(J[..., on], jacob0(robot.model.chain(ee), q[:, on]),
                                   atol=1e-12)
    with pytest.raises(NotSupportedError, match="tree"):
        jacob0(robot.model, q[0])


def test_single_q_shapes_and_errors() -> None:
    robot = load("paper-6dof")
    assert jacob0(robot.model, np.zeros(6)).shape == (6, 6)
    assert jacobe(robot.model, np.zeros((3, 6))).shape == (3, 6, 6)
    calls = [lambda x: jacob0(robot.model, x), lambda x: jacobe(robot.model, x),
             robot.jacob0, robot.jacobe]
    for call in calls:
        with pytest.raises(ModelError, match="6 joint values"):
            call(np.zeros(5))
        with pytest.raises(ModelError, match="finite"):
            call([0, 0, 0, np.nan, 0, 0])
    with pytest.raises(ModelError, match="Chain"):
        jacob0(paper.chain(), np.zeros(6), end_effector=0)
    with pytest.raises(ModelError, match="KinematicModel or a Chain"):
        jacob0("R1", np.zeros(6))  # type: ignore[arg-type]


@settings(max_examples=100, deadline=None)
@given(chains(), st.integers(0, 2**32 - 1))
def test_random_chains_against_finite_differences(chain: Chain, seed: int) -> None:
    q = random_q(chain, seed, 8)
    ref = jacobian_fd(lambda x: fk(chain, x), q, chain.kinds)
    assert relative_error(jacob0(chain, q), ref) <= 1e-7


# -- point Jacobian ------------------------------------------------------------------


def _point_position(robot: Robot, q: np.ndarray, seg: int, step: int,
                    point: np.ndarray) -> np.ndarray:
    """World position of ``point`` in the frame after ``step`` steps of segment ``seg``:
    FK of the truncated chain (base, the branch's segments before it, its first steps)."""
    model = robot.model
    branch = next(b for b in model.branches if seg in b.segments)
    steps = list(model.base)
    for index in branch.segments[:branch.segments.index(seg)]:
        steps += list(model.segments[index].steps)
    steps += list(model.segments[seg].steps[:step])
    chain = Chain(tuple(steps))
    joints = [model.segments[i].joint for i in branch.segments]
    used = [j for j in joints if j is not None][:chain.dof]
    F = fk(chain, q[..., used])
    return F[..., :3, :3] @ point + F[..., :3, 3]


@pytest.mark.parametrize("name", ["torso-two-arms", "scara-4dof", "arm-6dof"])
def test_point_jacobian_against_finite_differences(name: str) -> None:
    robot = load(name)
    q = sample_q(robot, 200, 6)
    rng = np.random.default_rng(7)
    for seg_index, seg in enumerate(robot.model.segments):
        for step in sorted({0, seg.lead, len(seg.steps)}):
            point = rng.uniform(-100, 100, 3)
            J = point_jacobian(robot.model, q, seg_index, step, point)
            assert J.shape == (200, 3, robot.dof)
            for j in range(robot.dof):
                h = 1e-5 if robot.limits[j].kind == "R" else 1e-3
                e = np.zeros(robot.dof)
                e[j] = h
                fd = (_point_position(robot, q + e, seg_index, step, point)
                      - _point_position(robot, q - e, seg_index, step, point)) / (2 * h)
                assert np.abs(J[..., j] - fd).max() <= 1e-7 * max(1.0, np.abs(fd).max())


def test_point_jacobian_of_the_tool_point_is_jacob0_without_tool() -> None:
    robot = load("paper-6dof")  # no tool transform: the last frame is the tool
    q = sample_q(robot, 20, 8)
    last = len(robot.model.segments) - 1
    J = point_jacobian(robot.model, q, last, len(robot.model.segments[last].steps), [0, 0, 0])
    np.testing.assert_allclose(J, jacob0(robot.model, q)[:, :3], atol=1e-9)


def test_point_jacobian_errors() -> None:
    robot = load("paper-6dof")
    with pytest.raises(ModelError, match="segment_index"):
        point_jacobian(robot.model, np.zeros(6), 6, 0, [0, 0, 0])
    with pytest.raises(ModelError, match="frame_step"):
        point_jacobian(robot.model, np.zeros(6), 0, 2, [0, 0, 0])
    with pytest.raises(ModelError, match="3 finite numbers"):
        point_jacobian(robot.model, np.zeros(6), 0, 0, [0, 0])


# -- pinocchio -----------------------------------------------------------------------


@pytest.mark.parametrize("name", ["paper-6dof", "redundant-7dof", "cylindrical-5dof"])
def test_against_pinocchio(name: str) -> None:
    pin = pytest.importorskip("pinocchio")
    from tests.kinematics.pin_model import build

    robot = load(name) if name != "paper-6dof" else None
    chain = paper.chain() if robot is None else robot.model.chain()
    model, frame = build(chain)
    data = model.createData()
    q = random_q(chain, 9, 300)
    ours0, ourse = jacob0(chain, q), jacobe(chain, q)
    for i, qi in enumerate(q):
        pin.computeJointJacobians(model, data, qi)
        pin.updateFramePlacements(model, data)
        ref0 = pin.getFrameJacobian(model, data, frame, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
        refe = pin.getFrameJacobian(model, data, frame, pin.ReferenceFrame.LOCAL)
        for ours, ref in ((ours0[i], ref0), (ourse[i], refe)):
            scale = max(1.0, float(np.abs(ref[:3]).max()))
            assert np.abs(ours[:3] - ref[:3]).max() <= 1e-12 * scale
            assert np.abs(ours[3:] - ref[3:]).max() <= 1e-12
