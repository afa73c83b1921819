"""The checks of a task that need a candidate's robot: collisions, paths, ``changes``.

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

__all__ = ["after_targets", "collision_reason", "motion", "task_checks"]

Array = NDArray[np.float64]


class _Robots:
    """Robots of the candidates of one batch, built on first use."""

    def __init__(self, problem: Any) -> None:
        self.problem = problem
        self.built: dict[str, Any] = {}

    def __call__(self, candidate: Candidate) -> Any:
        from acdm.design.build import build_robot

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


def _path_trajectories(robot: Any, Q: Array, goal: Any, task: Any, scale: float
                       ) -> list[Any]:
    """The legs of one path at ``scale`` × their fastest times (or the path's duration)."""
    legs = list(zip(goal.through[:-1], goal.through[1:], strict=True))
    fastest = [robot.fastest_time(Q[a], Q[b]) for a, b in legs]
    total = sum(fastest)
    out = []
    for (a, b), t in zip(legs, fastest, strict=True):
        duration = t * scale if goal.duration is None else (
            goal.duration * (t / total if total > 0 else 1.0 / len(legs)))
        if goal.cartesian:
            out.append(robot.ctraj(task.targets[a].pose, task.targets[b].pose, Q[a],
                                   duration=max(duration, 1e-3)))
        else:
            out.append(robot.jtraj(Q[a], Q[b], duration=duration))
    return out


def motion(problem: Any, robot: Any, Q: Array) -> tuple[str, str, dict[str, Any]]:
    """The task's paths on ``robot`` from its solutions ``Q`` at the targets: ``("",
    "", {cycle_time, energy})``, or ``("motion", reason, {})``."""
    from scipy.integrate import trapezoid

    from acdm.dynamics.bodies import Payload

    task = problem.task
    payload = Payload(task.payload_kg, task.payload_com) if task.payload_kg else None
    allowed = 1.0 - task.torque_margin
    cycle, energy = 0.0, 0.0
    for goal in task.paths:
        why = ""
        for attempt in range(4 if goal.duration is None else 1):
            why = ""
            time_used, work = 0.0, 0.0
            for leg in _path_trajectories(robot, Q, goal, task, 1.25 ** attempt):
                if hasattr(leg, "ok") and not leg.ok:
                    why = (f"{goal.name}: the straight tool line cannot be followed (IK "
                           f"fails at {leg.failed_time:.3g} s)")
                    break
                sim = robot.simulate(leg, payload=payload, gravity=task.gravity)
                traj = sim.trajectory
                speed = float(np.nanmax(sim.speed_ratio)) if sim.speed_ratio.size else 0.0
                torque = float(np.nanmax(sim.torque_ratio)) if sim.torque_ratio.size else 0.0
                if speed > 1 + 1e-9 or torque > allowed * (1 + 1e-9):
                    what = (f"a joint speed reaches {speed:.0%} of its rating" if speed > 1
                            + 1e-9 else f"a joint torque reaches {torque:.0%} of its rating, "
                            f"more than {allowed:.0%}")
                    why = f"{goal.name}: {what} (inverse dynamics along the path)"
                    break
                power = np.abs(np.sum(sim.tau * traj.qd, axis=1))
                work += float(trapezoid(power, traj.t))
                time_used += traj.duration
            if not why:
                break
        if why:
            return "motion", why, {}
        cycle += time_used
        energy += work
    return "", "", {"cycle_time": round(cycle, 9), "energy": round(energy, 9)}


def after_targets(problem: Any, robot: Any, Q: Array) -> tuple[str, str, dict[str, Any]]:
    """What a candidate that reached every target still needs: its paths (stage
    ``motion``) and ``changes``; ``("", "", fields)`` when it passes."""
    task = problem.task
    extra: dict[str, Any] = {}
    if task.paths:
        stage, reason, fields = motion(problem, robot, Q)
        if stage:
            return stage, reason, {}
        extra.update(fields)
    if task.current is not None:
        from acdm.reconfig.api import reconfiguration

        extra["changes"] = reconfiguration(task.current, robot.description,
                                           collisions=False).cost
    return "", "", extra


def task_checks(problem: Any) -> Checks:
    """The hooks of ``problem``'s task (see the module docstring)."""
    task = problem.task
    robots = _Robots(problem)
    checks = Checks()
    if task.collision_free:
        def at_target(candidate: Candidate, chain: NumericChain, target: int, q: Array) -> str:
            return collision_reason(robots(candidate), q, task.obstacles)

        checks.at_target = at_target
    if task.current is not None or task.paths:
        def feasible(candidate: Candidate, chain: NumericChain, Q: Array
                     ) -> tuple[str, str, dict[str, Any]]:
            return after_targets(problem, robots(candidate), Q)

        checks.feasible = feasible
    return checks
