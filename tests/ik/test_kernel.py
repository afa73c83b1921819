"""The compiled chain agrees with the reference FK and Jacobian; its reach is a bound."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from acdm.ik.context import branch_context
from acdm.ik.kernel import CompiledChain, frame_to_z
from acdm.kinematics import Chain, Fixed, fk, is_rotation
from acdm.kinematics.jacobian import jacob0
from tests.kinematics.strategies import chains, random_q, unit_vectors
from tests.kinematics.test_jacobian import ROBOTS, load, sample_q


@settings(max_examples=150, deadline=None)
@given(chains(), st.integers(0, 2**32 - 1))
def test_matches_fk_and_jacob0_on_random_chains(chain: Chain, seed: int) -> None:
    q = random_q(chain, seed, 6)
    T, J = CompiledChain.from_chain(chain).fk_jacobian(q)
    ref = fk(chain, q)
    size = max(1.0, float(np.abs(ref[:, :3, 3]).max()))
    assert np.abs(T[:, :3, 3] - ref[:, :3, 3]).max() <= 1e-12 * size
    assert np.abs(T[:, :3, :3] - ref[:, :3, :3]).max() <= 1e-12
    J0 = jacob0(chain, q)
    assert np.abs(J - J0).max() <= 1e-12 * max(size, float(np.abs(J0).max()))


@settings(max_examples=100, deadline=None)
@given(chains(), st.integers(0, 2**32 - 1))
def test_reach_bounds_the_tool_distance_from_the_first_joint(chain: Chain, seed: int) -> None:
    kernel = CompiledChain.from_chain(chain)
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
    again = pickle.loads(pickle.dumps(robot))
    assert "_ik_cache" not in again.__dict__


def test_no_joints() -> None:
    kernel = CompiledChain.from_chain(Chain((Fixed(xyz=(1, 2, 3)),)))
    T, J = kernel.fk_jacobian(np.zeros((2, 0)))
    assert T[:, :3, 3].tolist() == [[1, 2, 3]] * 2 and J.shape == (2, 6, 0)
    assert kernel.reach == 0.0


@given(unit_vectors())
def test_frame_to_z_is_a_rotation(axis: tuple[float, float, float]) -> None:
    A = frame_to_z(np.array(axis))
    assert is_rotation(A, tol=1e-12)
    np.testing.assert_allclose(A[:3, 2], axis, atol=1e-15)
