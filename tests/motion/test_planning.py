"""Collision-free joint paths: a planar 2-link arm around a disk (analytic), the IMPROV
arm around a box (its collision model), clear failures, the segment check."""

from __future__ import annotations

import time
from itertools import pairwise
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import acdm
from acdm.catalog.parts import Shape, translation
from acdm.description.obstacles import Obstacle
from acdm.errors import ModelError
from acdm.motion.planning import (
    NoPathError,
    collision_free,
    plan_path,
    plan_through,
    segment_is_free,
)

ROOT = Path(__file__).resolve().parents[2]
BOX2 = ([-np.pi, -np.pi], [np.pi, np.pi])
DENSE = 5e-4


def _segment_distance(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    ab = b - a
    s = float(np.clip(np.dot(p - a, ab) / np.dot(ab, ab), 0.0, 1.0))
    return float(np.linalg.norm(p - (a + s * ab)))


def arm_free(centre: tuple[float, float], radius: float):  # type: ignore[no-untyped-def]
    """Two unit links from the origin; free when neither link comes within ``radius``
    of the disk's centre."""
    c = np.array(centre)

    def free(q: np.ndarray) -> bool:
        elbow = np.array([np.cos(q[0]), np.sin(q[0])])
        tip = elbow + np.array([np.cos(q[0] + q[1]), np.sin(q[0] + q[1])])
        return (_segment_distance(c, np.zeros(2), elbow) > radius
                and _segment_distance(c, elbow, tip) > radius)

    return free


START, GOAL = np.array([-1.0, 0.3]), np.array([1.0, 0.3])
REAL = arm_free((1.6, 0.0), 0.3)
GROWN = arm_free((1.6, 0.0), 0.3 + 0.02)   # grown by about what a 0.01 rad step sweeps


def _dense_free(waypoints: np.ndarray, free, step: float = DENSE) -> bool:  # type: ignore[no-untyped-def]
    return all(segment_is_free(a, b, free, step) for a, b in pairwise(waypoints))


def test_toy_arm_goes_around_the_disk() -> None:
    assert not segment_is_free(START, GOAL, REAL, 0.01)        # the straight path collides
    path = plan_path(START, GOAL, *BOX2, GROWN, max_step=0.01, seed=7, time_budget=5)
    assert path.planner == "RRTConnect" and path.verified and len(path.waypoints) > 2
    assert np.array_equal(path.waypoints[0], START) and np.array_equal(path.waypoints[-1], GOAL)
    assert _dense_free(path.waypoints, REAL)
    assert np.all(path.waypoints >= -np.pi) and np.all(path.waypoints <= np.pi)


def test_same_seed_same_path() -> None:
    a = plan_path(START, GOAL, *BOX2, GROWN, seed=11)
    b = plan_path(START, GOAL, *BOX2, GROWN, seed=11)
    assert np.array_equal(a.waypoints, b.waypoints)


def test_free_straight_segment_is_kept() -> None:
    path = plan_path([-1.0, 2.0], [1.0, 2.0], *BOX2, REAL)
    assert path.planner == "straight" and path.waypoints.shape == (2, 2)


def test_no_path_is_a_clear_failure_within_the_budget() -> None:
    """A wall across the whole box between start and goal: no path exists."""
    def wall(q: np.ndarray) -> bool:
        return not (-0.1 < q[0] < 0.1)

    t0 = time.perf_counter()
    with pytest.raises(NoPathError, match=r"within 0.5 s"):
        plan_path(START, GOAL, *BOX2, wall, time_budget=0.5)
    assert time.perf_counter() - t0 < 5.0


def test_start_or_goal_in_collision_or_outside() -> None:
    inside = np.array([0.0, 0.0])   # the first link crosses the disk
    with pytest.raises(NoPathError, match=r"goal configuration .* is in collision"):
        plan_path(START, inside, *BOX2, REAL)
    with pytest.raises(NoPathError, match="outside the joint box"):
        plan_path([4.0, 0.0], GOAL, *BOX2, REAL)
    with pytest.raises(ModelError, match="goal must be 2 values"):
        plan_path(START, [1.0], *BOX2, REAL)
    with pytest.raises(ModelError, match="lower must be below upper"):
        plan_path(START, GOAL, [0, 0], [0, 1], REAL)
    with pytest.raises(ModelError, match="unknown planner 'A\\*'"):
        plan_path(START, GOAL, *BOX2, GROWN, planner="A*")


def test_segment_free_is_used_for_every_motion() -> None:
    """With a segment check, OMPL's motions and the final check ask it (here a dense
    check of the real disk, standing in for a swept check)."""
    calls = []

    def swept(a: np.ndarray, b: np.ndarray) -> bool:
        calls.append((a, b))
        return segment_is_free(a, b, REAL, 0.005)

    path = plan_path(START, GOAL, *BOX2, REAL, segment_free=swept, seed=3)
    assert path.check == "segment_free" and path.planner == "RRTConnect"
    assert len(calls) > len(path.waypoints)
    assert _dense_free(path.waypoints, REAL, 0.005)


def test_through_goals_in_order() -> None:
    goals = [START, GOAL, [0.0, 2.0], START]
    paths = plan_through(goals, *BOX2, GROWN, seed=5)
    assert len(paths) == 3
    for k, path in enumerate(paths):
        assert np.allclose(path.waypoints[0], goals[k])
        assert np.allclose(path.waypoints[-1], goals[k + 1])
        assert _dense_free(path.waypoints, REAL, 1e-3)
    with pytest.raises(NoPathError, match="configurations 1 -> 2"):
        plan_through([START, GOAL, [0.0, 0.0]], *BOX2, REAL)


@given(st.floats(-3, 3), st.floats(-3, 3), st.floats(0.001, 0.5))
def test_segment_check_steps(a: float, b: float, step: float) -> None:
    """The discrete check looks at configurations at most ``step`` apart, ends included."""
    seen: list[float] = []

    def record(q: np.ndarray) -> bool:
        seen.append(float(q[0]))
        return True

    assert segment_is_free([a], [b], record, step)
    points = sorted(seen)
    assert points[0] == pytest.approx(min(a, b)) and points[-1] == pytest.approx(max(a, b))
    assert max(np.diff(points), default=0.0) <= step + 1e-12


def _improv_box(grow_mm: float) -> Obstacle:
    size = (300 + 2 * grow_mm, 300 + 2 * grow_mm, 1400 + 2 * grow_mm)
    return Obstacle("pillar", Shape("box", size, translation(650, 0, 700)), "mm")


def test_improv_arm_around_a_pillar() -> None:
    """The arm swings from one side of a pillar to the other; the straight joint path
    hits it. Planned against the pillar grown by 15 mm (0.01 rad steps move the tool
    under 10 mm), the path is free of the real pillar at 0.001 rad steps."""
    robot = acdm.load(ROOT / "examples" / "improv-6dof.yaml")
    grown = robot.collision_model((_improv_box(15.0),))
    real = robot.collision_model((_improv_box(0.0),))

    free, free_real = collision_free(grown), collision_free(real)

    qa = np.array([-1.2, 1.2, 0.0, 0.8, 0.0, 0.5])
    qb = np.array([1.2, 1.2, 0.0, 0.8, 0.0, 0.5])
    assert not segment_is_free(qa, qb, free_real, 0.01)
    lower = [lim.lower for lim in robot.limits]
    upper = [lim.upper for lim in robot.limits]
    path = plan_path(qa, qb, lower, upper, free, seed=3, time_budget=5.0)
    assert path.planner == "RRTConnect" and path.verified
    assert _dense_free(path.waypoints, free_real, 1e-3)
