"""The compiled chain agrees with the reference FK and Jacobian; its reach is a bound."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from acdm.ik.context import branch_context
from acdm.kinematics import Chain, Fixed, fk, is_rotation
from acdm.kinematics.compiled import CompiledChain, frame_to_z
from acdm.kinematics.jacobian import jacob0
from acdm.kinematics.steps import MDH, Prismatic, Revolute
from tests.kinematics.strategies import chains, random_q, unit_vectors
from tests.kinematics.test_jacobian import ROBOTS, load, sample_q


@settings(max_examples=150, deadline=None)
@given(chains(), st.integers(0, 2**32 - 1))
def test_matches_fk_and_jacob0_on_random_chains(chain: Chain, seed: int) -> None:
    q = random_q(chain, seed, 6)
    T, J = CompiledChain.of(chain).fk_jacobian(q)
    ref = fk(chain, q)
    size = max(1.0, float(np.abs(ref[:, :3, 3]).max()))
    assert np.abs(T[:, :3, 3] - ref[:, :3, 3]).max() <= 1e-12 * size
    assert np.abs(T[:, :3, :3] - ref[:, :3, :3]).max() <= 1e-12
    J0 = jacob0(chain, q)
    assert np.abs(J - J0).max() <= 1e-12 * max(size, float(np.abs(J0).max()))


@settings(max_examples=100, deadline=None)
@given(chains(), st.integers(0, 2**32 - 1))
def test_reach_bounds_the_tool_distance_from_the_first_joint(chain: Chain, seed: int) -> None:
    kernel = CompiledChain.of(chain)
    q = random_q(chain, seed, 50)
    travel = np.abs(q[:, ~kernel.revolute]).sum(axis=1)
    T = fk(chain, q)
    dist = np.linalg.norm(T[:, :3, 3] - kernel.consts[0, :3, 3], axis=1)
    assert np.all(dist <= (kernel.reach + travel) * (1 + 1e-12) + 1e-9)


def test_reach_bound_of_every_example_robot() -> None:
    for name in ROBOTS:
        robot = load(name)
        q = sample_q(robot, 2000, 3)
        for ee in robot.end_effectors:
            ctx = branch_context(robot, ee)
            dist = np.linalg.norm(robot.fkine(q, ee)[:, :3, 3] - ctx.origin, axis=1)
            assert dist.max() <= ctx.reach and ctx.length_scale == ctx.reach > 0


def test_context_is_cached_and_not_pickled() -> None:
    import pickle

    robot = load("paper-6dof")
    assert branch_context(robot) is branch_context(robot)
    assert robot.ik_context.branch() is branch_context(robot)
    again = pickle.loads(pickle.dumps(robot))
    assert "ik_context" not in again.__dict__
    ctx = pickle.loads(pickle.dumps(robot.ik_context))  # sent to worker processes
    assert ctx.prepared == {} and ctx.branch() is not branch_context(robot)
    np.testing.assert_array_equal(ctx.qlim, robot.qlim)


def test_no_joints() -> None:
    kernel = CompiledChain.of(Chain((Fixed(xyz=(1, 2, 3)),)))
    T, J = kernel.fk_jacobian(np.zeros((2, 0)))
    assert T[:, :3, 3].tolist() == [[1, 2, 3]] * 2 and J.shape == (2, 6, 0)
    assert kernel.reach == 0.0


@given(unit_vectors())
def test_frame_to_z_is_a_rotation(axis: tuple[float, float, float]) -> None:
    A = frame_to_z(np.array(axis))
    assert is_rotation(A, tol=1e-12)
    np.testing.assert_allclose(A[:3, 2], axis, atol=1e-15)


angle = st.floats(-3.0, 3.0)
length = st.floats(-200.0, 200.0)
step = st.one_of(
    st.builds(lambda a, b, c, d, j: MDH(a, b, c, d, joint=j), angle, length, angle, length,
              st.sampled_from(["R", "D", None])),
    st.builds(lambda x, r: Fixed(xyz=(x, -x / 2, 3.0), rpy=(r, -r, r / 3)), length, angle),
    st.builds(lambda t, x: Revolute(axis=(np.cos(t), np.sin(t), 0.0), point=(x, 1.0, -x)),
              angle, length),
    st.builds(lambda t: Prismatic(axis=(0.0, np.cos(t), np.sin(t))), angle),
)


@settings(max_examples=60, deadline=None)
@given(st.lists(step, min_size=0, max_size=7), st.integers(0, 2**31))
def test_single_configuration_methods_match_fk_and_jacobian(steps: list[object], seed: int) -> None:
    chain = Chain(tuple(steps))  # type: ignore[arg-type]
    c = CompiledChain.of(chain)
    q = np.random.default_rng(seed).uniform(-2.0, 2.0, chain.dof)
    T, J = c.jacobian(q)
    assert np.abs(T - fk(chain, q)).max() <= 1e-9
    assert np.abs(c.end(q) - T).max() <= 1e-9  # the single-q frames path agrees
    if chain.dof:
        assert np.abs(J - jacob0(chain, q)).max() <= 1e-9
        z, o = c.axis_lines(q)  # the joint axes: unit z, the point on the axis
        assert np.allclose(np.linalg.norm(z, axis=1), 1.0, atol=1e-12)
        rev = c.revolute
        assert np.abs(J[3:, rev].T - z[rev]).max(initial=0.0) <= 1e-12
        assert np.abs(J[:3, ~rev].T - z[~rev]).max(initial=0.0) <= 1e-12
        lever = np.cross(z[rev], T[:3, 3] - o[rev])  # o lies on the axis
        assert np.abs(J[:3, rev].T - lever).max(initial=0.0) <= 1e-9
