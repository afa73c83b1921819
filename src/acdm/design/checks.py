"""The checks of a task that need a candidate's robot: collisions and ``changes``.

:func:`task_checks` gives the hooks :mod:`acdm.design.fast` calls (nothing when the
task asks for none of them). The robot is built once per candidate, only for the
candidates that reached that check.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from acdm.design.enumerate import Candidate
from acdm.design.fast import Checks
from acdm.design.numeric import NumericChain

__all__ = ["collision_reason", "task_checks"]

Array = NDArray[np.float64]


class _Robots:
    """Robots of the candidates of one batch, built on first use."""

    def __init__(self, problem: Any) -> None:
        self.problem = problem
        self.built: dict[str, Any] = {}

    def __call__(self, candidate: Candidate) -> Any:
        from acdm.design.evaluate import build_robot

        robot = self.built.get(candidate.key)
        if robot is None:
            if len(self.built) > 256:
                self.built.clear()
            robot = self.built[candidate.key] = build_robot(self.problem.inventory, candidate)
        return robot


def collision_reason(robot: Any, q: Array, obstacles: tuple[Any, ...]) -> str:
    """Why ``q`` is not collision-free (the first colliding pair, in words), or ``""``."""
    if not robot.in_collision(q, obstacles=obstacles):
        return ""
    hits = [c for c in robot.collisions(q, obstacles=obstacles) if c.colliding]
    if not hits:  # pragma: no cover - in_collision and collisions agree
        return "the robot is in collision"
    first = hits[0]
    a, b = first.a.split(":")[0], first.b
    what = (f"module {a} touches {b.split(':', 1)[1]}" if b.startswith("obstacle:")
            else f"module {a} hits module {b.split(':')[0]} (self-collision)")
    more = f" ({len(hits) - 1} more colliding pair(s))" if len(hits) > 1 else ""
    return f"{what}, by {-first.distance:.3g} {robot.units.length}{more}"


def task_checks(problem: Any) -> Checks:
    """The hooks of ``problem``'s task (see the module docstring)."""
    task = problem.task
    robots = _Robots(problem)
    checks = Checks()
    if task.collision_free:
        def at_target(candidate: Candidate, chain: NumericChain, target: int, q: Array) -> str:
            return collision_reason(robots(candidate), q, task.obstacles)

        checks.at_target = at_target
    if task.current is not None:
        def feasible(candidate: Candidate, chain: NumericChain, Q: Array
                     ) -> tuple[str, str, dict[str, Any]]:
            from acdm.reconfig.api import reconfiguration

            cost = reconfiguration(task.current, robots(candidate).description).cost
            return "", "", {"changes": cost}

        checks.feasible = feasible
    return checks
