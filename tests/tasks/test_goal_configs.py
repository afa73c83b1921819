"""Goal configurations by IK inside a tolerance (acdm.tasks.goal_configs): every
configuration returned puts the tool into the tolerated pose, is free and in range, and
they come nearest to ``near`` first."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from acdm.kinematics.transforms import inv_transform
from acdm.tasks.goal_configs import SAME_BRANCH, configurations
from acdm.tasks.tolerance import Projection, ToleratedPose
from tests.tasks.conftest import ARM, robot_for

Array = np.ndarray

TOLERANCES: dict[str, tuple[Projection, ...]] = {
    "box and angle": (Projection("x", -0.01, 0.01), Projection("y", -0.01, 0.01),
                      Projection("z", -0.02, 0.02), Projection("Theta_R", 0.0, 0.05)),
    "ring, position only": (Projection("r_sph", 0.01, 0.03),),
    "world axes": (Projection("z", 0.02, 0.05, "world"), Projection("r_cyl", 0.0, 0.01,
                                                                     "world"),
                   Projection("N_z", -0.3, 0.3, "world"), Projection("Theta_R", 0, 0.4,
                                                                      "world")),
}


def _base(turned: bool) -> Array:
    B = np.eye(4)
    if turned:
        B[:3, :3] = Rotation.from_rotvec([0.0, 0.2, 1.0]).as_matrix()
        B[:3, 3] = [0.3, -0.2, 0.1]
    return B


def _goal(q: Array, base: Array, projections: tuple[Projection, ...]) -> ToleratedPose:
    T = base @ robot_for(ARM).fkine(q, check_limits="ignore")
    return ToleratedPose(tuple(tuple(float(v) for v in r) for r in T), projections)


def _check(found: list[Array], pose: ToleratedPose, base: Array, free: Callable[[Array], bool],
           near: Array | None, count: int) -> None:
    robot = robot_for(ARM)
    lo, hi = (np.asarray(v, dtype=np.float64) for v in robot.qlim)
    assert 1 <= len(found) <= count
    for q in found:
        assert pose.accepts(base @ robot.fkine(q, check_limits="ignore"))
        assert free(q) and np.all(q >= lo) and np.all(q <= hi)
    start = np.zeros(robot.dof) if near is None else near
    distances = [float(np.linalg.norm(q - start)) for q in found]
    assert distances == sorted(distances)
    for i, a in enumerate(found):
        assert all(np.max(np.abs(a - b)) >= SAME_BRANCH for b in found[i + 1:])


@pytest.mark.parametrize("tolerance", TOLERANCES, ids=str)
@pytest.mark.parametrize(("seed", "turned"), [(1, False), (2, True), (3, True)])
def test_every_configuration_is_accepted_free_and_sorted(tolerance: str, seed: int,
                                                         turned: bool) -> None:
    rng = np.random.default_rng(seed)
    q_goal = rng.uniform(-1.5, 1.5, 6)
    base = _base(turned)
    pose = _goal(q_goal, base, TOLERANCES[tolerance])
    near = q_goal + rng.uniform(-0.3, 0.3, 6)
    calls: list[Array] = []

    def free(q: Array) -> bool:  # refuses half of the joint box of joint 6
        calls.append(q)
        return bool(q[5] > -1.0)

    found = configurations(robot_for(ARM), base, pose, free, rng, near=near, count=4)
    _check(found, pose, base, free, near, 4)
    assert calls  # free was asked


def test_the_zero_configuration_is_near_by_default() -> None:
    rng = np.random.default_rng(5)
    base = _base(False)
    pose = _goal(np.array([0.4, 0.7, -0.3, 1.1, 0.2, 0.5]), base,
                 TOLERANCES["box and angle"])
    found = configurations(robot_for(ARM), base, pose, lambda q: True, rng, count=3)
    _check(found, pose, base, lambda q: True, None, 3)


def test_nothing_when_nothing_is_free() -> None:
    base = _base(False)
    pose = _goal(np.full(6, 0.3), base, TOLERANCES["box and angle"])
    found = configurations(robot_for(ARM), base, pose, lambda q: False,
                           np.random.default_rng(0))
    assert found == []


def test_nothing_out_of_reach() -> None:
    T = np.eye(4)
    T[:3, 3] = [5.0, 0.0, 0.0]  # metres: beyond the arm's reach
    pose = ToleratedPose(tuple(tuple(float(v) for v in r) for r in T),
                         TOLERANCES["ring, position only"])
    assert configurations(robot_for(ARM), np.eye(4), pose, lambda q: True,
                          np.random.default_rng(0), targets=1, starts=1, restarts=2) == []


@settings(max_examples=50, deadline=None)
@given(st.lists(st.floats(-3, 3), min_size=3, max_size=3),
       st.lists(st.floats(-2, 2), min_size=3, max_size=3))
def test_the_base_inverse_the_goal_ik_uses(rotvec: list[float], position: list[float]) -> None:
    T = np.eye(4)
    T[:3, :3] = Rotation.from_rotvec(rotvec).as_matrix()
    T[:3, 3] = position
    assert np.allclose(inv_transform(T) @ T, np.eye(4), atol=1e-12)
    assert np.allclose(T @ inv_transform(T), np.eye(4), atol=1e-12)


#: The IMPROV arm with the 350 mm link L1 as the forearm too (examples/
#: improv-two-parallel.yaml): IK-Geo's "two parallel" family, solved by the 1D search.
TWO_PARALLEL_ARM = ("1", "21", "4", "22", "4", "23", "101")


def test_a_search_family_takes_every_search_solution() -> None:
    """On a search family the candidates are ikine_all's exact search solutions (bit
    for bit), nearest first, where the nearest ones are not free."""
    from acdm.ik.closed.every import CLOSED_FAMILIES, SEARCH_FAMILIES

    robot = robot_for(TWO_PARALLEL_ARM)
    family = robot.ik_structure().family
    assert family in SEARCH_FAMILIES and family not in CLOSED_FAMILIES
    q_goal = np.array([0.4, 0.7, -0.3, 1.1, 0.2, 0.5])
    base = _base(False)
    T = base @ robot.fkine(q_goal, check_limits="ignore")
    # a tight tolerance (1 µm, 1 µrad): the nominal pose is the first one aimed at
    pose = ToleratedPose(tuple(tuple(float(v) for v in r) for r in T),
                         (Projection("x", -1e-6, 1e-6), Projection("y", -1e-6, 1e-6),
                          Projection("z", -1e-6, 1e-6), Projection("Theta_R", 0.0, 1e-6)))
    every = robot.ikine_all(inv_transform(base) @ T, q_goal)
    assert every.method == "search" and every.exact.sum() >= 3
    exact = every.q[every.exact]
    refused = exact[0]  # the nearest one (q_goal itself) is not free

    def free(q: Array) -> bool:
        return bool(np.max(np.abs(q - refused)) > 1e-6)

    found = configurations(robot, base, pose, free, np.random.default_rng(0), near=q_goal,
                           count=2, targets=1)
    assert len(found) == 2
    for q in found:
        assert any(np.array_equal(q, x) for x in exact[1:])  # search solutions, exactly
    assert np.array_equal(found[0], exact[1])
