"""``Robot.ikine(..., collision_free=True)`` on an arm of a search family (IK-Geo's 1D
search, acdm.robots.ik_methods): every exact solution of ``ikine_all`` is tried first,
nearest to ``q0`` first, and the one returned is the first of them free of collisions,
its reason naming the search (before, only the closed families did this and the
search families went to the random restarts)."""

from __future__ import annotations

import numpy as np

import acdm
from acdm.catalog.parts import Shape, translation
from acdm.description.obstacles import Obstacle
from acdm.ik.closed.every import CLOSED_FAMILIES, SEARCH_FAMILIES
from acdm.robot import Robot


def test_collision_free_ik_tries_every_search_solution_first() -> None:
    robot = acdm.load("examples/improv-two-parallel.yaml")
    assert isinstance(robot, Robot)
    family = robot.ik_structure().family
    assert family == "two parallel" and family in SEARCH_FAMILIES
    assert family not in CLOSED_FAMILIES
    lo, hi = robot.qlim
    Q = np.random.default_rng(1).uniform(lo, hi, (8, 6))
    checked = 0
    for q in Q:
        T = robot.fkine(q)
        frames = robot.fkine_all(q)
        # a ball at the elbow of q's solution: the other branches may pass it by
        ball = Obstacle("ball", Shape("sphere", (40.0,), translation(*frames[3][:3, 3])), "mm")
        every = robot.ikine_all(T, q)
        assert every.method == "search"
        exact = every.q[every.exact]
        for x in exact:  # exact: the target to 1e-9 of the reach (and rad)
            F = robot.fkine(x)
            assert np.linalg.norm(F[:3, 3] - T[:3, 3]) <= 1e-9 * every_reach(robot)
        hits = np.array([robot.in_collision(x, obstacles=[ball]) for x in exact])
        if hits.all() or not hits[0]:  # wanted: the nearest hit, another one free
            continue
        k = int(np.flatnonzero(~hits)[0])
        expected = exact[k]  # the free one nearest to q
        free = robot.ikine(T, q0=q, collision_free=True, obstacles=[ball])
        assert free.success and free.iterations == 0 and free.restarts == 0
        position = int(np.flatnonzero(every.exact)[k]) + 1
        assert free.reason == (f"converged, collision-free (search: solution {position} of "
                               f"{len(every)}, nearest to q0 first)")
        assert np.array_equal(free.q, expected)
        assert not robot.in_collision(free.q, obstacles=[ball])
        checked += 1
    assert checked >= 3


def every_reach(robot: Robot) -> float:
    """The length scale ``ikine_all``'s ``exact`` is relative to."""
    return float(robot.ik_context.branch().length_scale)
