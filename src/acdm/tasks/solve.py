"""Solve a CoBRA task with one assembly: a base pose, a motion through the goals, and
the verdict of acdm's judge (equal to Timor 1.1.1's, :mod:`acdm.tasks.judge`).

:func:`solve` tries base poses inside the task's ``basePlacement`` tolerance
(:func:`base_candidates`), ranks them by how many goal poses IK reaches from them and by
the joint distance through the goals, plans the whole motion from the best few
(:class:`~acdm.tasks.plan_motion.GoalPlanner`), judges each, and keeps the valid one of
lowest cost: the base pose is optimised for the task's cost over the candidates, not
only the nominal taken. A motion failing an end-effector speed limit, or passing a
follow goal's poses too fast for its samples, is planned again slower (up to
:data:`SLOWER` times, speed halved each time).

What acdm cannot honour is refused by :func:`check_supported` before any work, naming
the key path: an ``endEffector`` constraint with a lowest speed above zero (a motion
that stops at its goals cannot keep it).

>>> from acdm.tasks import load_module_set, build_robot, read_task, Assembly
>>> task = read_task("tests/data/cobra/simple/Empty.json")
>>> modules = load_module_set("src/acdm/catalog/sets/improv/modules.json")
>>> arm = Assembly("IMPROV", ("1", "21", "4", "22", "5", "23", "101"))
>>> attempt = solve(task, build_robot(arm, modules), arm, cost_function="cyc")
>>> attempt.verdict.valid, attempt.solution.cost
(True, 0.01)
"""

from __future__ import annotations

import datetime
import json
import platform
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from acdm.errors import TaskFileError
from acdm.robots.serial import Robot
from acdm.tasks import model as m
from acdm.tasks.goal_configs import configurations
from acdm.tasks.judge import Verdict, evaluate
from acdm.tasks.plan_motion import GoalPlanner, PlanningFailed, goal_sequence
from acdm.tasks.solution import DEFAULT_META, Assembly, Solution, Trajectory
from acdm.tasks.targets import candidate_poses
from acdm.tasks.tolerance import ToleratedPose

__all__ = ["SLOWER", "Attempt", "base_candidates", "check_supported", "score_base", "solve"]

Array = NDArray[np.float64]
Progress = Callable[[str], None]

#: How often a motion is planned again at half the speed.
SLOWER = 3
#: Failures a slower motion can cure.
_SPEED_KINDS = ("end_effector", "goal")


@dataclass(frozen=True)
class Attempt:
    """What :func:`solve` found.

    Attributes:
        solution: The valid solution of lowest cost (its ``cost`` set), or ``None``.
        verdict: Its verdict (or the last one judged when none was valid).
        reason: Why there is no solution (empty when there is).
        bases: Base poses planned from; ``seconds``: time taken.
    """

    solution: Solution | None
    verdict: Verdict | None
    reason: str
    bases: int
    seconds: float


def check_supported(task: m.Task) -> None:
    """Refuse what no acdm solver can honour, before any work.

    Raises:
        TaskFileError: At the key path of the first such constraint.
    """
    found: list[tuple[tuple[str | int, ...], m.Constraint]] = [
        (("constraints", i), c) for i, c in enumerate(task.constraints)]
    for gi, g in enumerate(task.goals):
        found += [(("goals", gi, "constraints", ci), c) for ci, c in enumerate(g.constraints)]
    for key_path, c in found:
        if not isinstance(c, m.EndEffector):
            continue
        for key, lowest in (("v_min", c.v_min), ("o_min", c.o_min)):
            if lowest > 0:
                raise TaskFileError(f"acdm's solver stops at every goal, so it cannot keep "
                                    f"a lowest end-effector speed ({key}) above 0",
                                    path=task.path, key_path=(*key_path, key))


def _goal_points(task: m.Task) -> Array:
    points = []
    for g in task.goals:
        if isinstance(g, m.At | m.Reach):
            points.append(g.pose.matrix()[:3, 3])
        elif isinstance(g, m.Follow):
            points += [p.matrix()[:3, 3] for p in g.poses]
    return np.array(points, dtype=np.float64).reshape(-1, 3)


def _reach(robot: Robot) -> float:
    """An upper bound on the robot's reach (m): the summed distances between
    consecutive frames at q = 0."""
    frames = robot.fkine_all(np.zeros(robot.dof), check_limits="ignore")
    tool = robot.fkine(np.zeros(robot.dof), check_limits="ignore")
    points = np.vstack([frames[:, :3, 3], tool[None, :3, 3]])
    return float(np.sum(np.linalg.norm(np.diff(points, axis=0), axis=1)))


def base_candidates(task: m.Task, robot: Robot, rng: np.random.Generator, count: int
                    ) -> list[Array]:
    """Base poses the task's ``basePlacement`` accepts, the nominal first; where the
    tolerance leaves the position free, also poses around the goals (at the nominal's
    height and up to 0.6 reach below it, 0.2–0.6 reach from the goals' centre, turned
    about z; without goals up to
    0.5 reach from the nominal)."""
    placement = task.base_placement()
    pose = placement.pose if placement is not None else ToleratedPose(
        tuple(tuple(float(v) for v in r) for r in np.eye(4)))
    out = candidate_poses(pose, rng, count)
    points = _goal_points(task)
    reach = _reach(robot)
    centre = points.mean(axis=0) if points.shape[0] else pose.matrix()[:3, 3]
    near = (0.2, 0.6) if points.shape[0] else (0.0, 0.5)
    z = pose.matrix()[2, 3]
    for _ in range(50 * count):
        if len(out) >= 2 * count:
            break
        a, d, yaw = rng.uniform(-np.pi, np.pi), rng.uniform(*near) * reach, \
            rng.uniform(-np.pi, np.pi)
        T = np.eye(4)
        T[:2, :2] = [[np.cos(yaw), -np.sin(yaw)], [np.sin(yaw), np.cos(yaw)]]
        T[:3, 3] = [centre[0] + d * np.cos(a), centre[1] + d * np.sin(a), z]
        if pose.accepts(T):
            out.append(T)
            lower = T.copy()  # and lower, where the height is free too
            lower[2, 3] -= rng.uniform(0.0, 0.6) * reach
            if pose.accepts(lower):
                out.append(lower)
    return out


def score_base(task: m.Task, robot: Robot, base: Array, rng: np.random.Generator, *,
               give_up: bool = False) -> tuple[int, float]:
    """How good a base pose is: ``(goal poses IK misses, joint distance through the
    goals)``, lower is better (IK without collision checks: a quick, optimistic test).
    ``give_up``: stop at the first miss (then ``(1, inf)``)."""
    missed, distance, here = 0, 0.0, None
    for g in goal_sequence(task):
        poses = ([g.pose] if isinstance(g, m.At | m.Reach)
                 else [g.poses[0], g.poses[len(g.poses) // 2], g.poses[-1]]
                 if isinstance(g, m.Follow) else [])
        for pose in poses:
            found = configurations(robot, base, pose, lambda q: True, rng, near=here,
                                   count=1, targets=2, starts=2, restarts=10)
            if not found:
                if give_up:
                    return 1, float("inf")
                missed += 1
                continue
            if here is not None:
                distance += float(np.linalg.norm(found[0] - here))
            here = found[0]
    return missed, distance


def _meta(seconds: float) -> tuple[tuple[str, str], ...]:
    from importlib.metadata import PackageNotFoundError, version

    try:
        acdm_version = version("acdm")
    except PackageNotFoundError:  # run from a checkout without installing
        acdm_version = "(not installed)"
    meta = {k: json.loads(v) for k, v in DEFAULT_META}
    meta.update(author=["acdm"], date=datetime.date.today().isoformat(),
                computationTime=round(seconds, 3), processorName=platform.processor(),
                notes=f"acdm {acdm_version}: base pose, IK, OMPL and TOPP-RA (acdm design)")
    return tuple((k, json.dumps(v)) for k, v in meta.items())


def _plan_and_judge(task: m.Task, robot: Robot, base: Array, cost_function: str,
                    seed: int, plan_budget: float) -> Verdict | tuple[Verdict, Trajectory]:
    speed, verdict = 1.0, None
    for _ in range(SLOWER + 1):
        planned = GoalPlanner(task, robot, base, seed=seed, plan_budget=plan_budget,
                              speed=speed).plan()
        trajectory = Trajectory.of(planned.t, planned.q, planned.dq, planned.ddq,
                                   planned.goal2time)
        verdict = evaluate(task, robot, base, trajectory, cost_function)
        if verdict.valid:
            return verdict, trajectory
        if not all(f.kind in _SPEED_KINDS for f in verdict.failures):
            break
        speed *= 0.5
    assert verdict is not None
    return verdict


def solve(task: m.Task, robot: Robot, assembly: Assembly, *, cost_function: str = "cyc",
          seed: int = 0, bases: int = 12, full: int = 3, plan_budget: float = 2.0,
          progress: Progress | None = None, deadline: float | None = None) -> Attempt:
    """A valid solution of ``task`` with ``robot`` (built from ``assembly``, metres).

    Args:
        task: The task (check it first with :func:`check_supported`).
        robot: The assembly as a robot in metres (:func:`acdm.tasks.build_robot`).
        assembly: What the solution names as its robot.
        cost_function: CoBRA's cost descriptor (``cyc``, ``mechEnergy``, ``qDist``,
            weighted sums such as ``cyc_0.5,mechEnergy_0.1``).
        seed: Seeds the base poses, IK starts and OMPL.
        bases: Base poses scored; ``full``: how many of the best are planned and judged.
        plan_budget: Seconds OMPL may search per segment.
        progress: Called with a line of text at each step.
        deadline: A time (``time.time()``, s) after which no further base pose is
            planned (the valid solution found so far is returned).
    """
    t0 = time.perf_counter()
    check_supported(task)
    rng = np.random.default_rng(seed)
    candidates = base_candidates(task, robot, rng, bases)
    scored = sorted(((score_base(task, robot, b, rng), i) for i, b in enumerate(candidates)),
                    key=lambda s: s[0])
    best: tuple[Verdict, Trajectory, Array] | None = None
    last: Verdict | None = None
    reason, tried = "no base pose reaches every goal", 0
    for (missed, _), i in scored[:full]:
        if (missed and best is None and tried) or (
                deadline is not None and tried and time.time() > deadline):
            break
        base = candidates[i]
        tried += 1
        if progress is not None:
            progress(f"base {tried}/{full}: planning ({missed} goal poses unreached)")
        try:
            out = _plan_and_judge(task, robot, base, cost_function, seed + tried, plan_budget)
        except PlanningFailed as exc:
            reason = str(exc)
            continue
        if isinstance(out, Verdict):
            last = out
            reason = "not valid: " + ", ".join(
                f"{f.kind}{f' (goal {f.goal})' if f.goal else ''}" for f in out.failures)
            continue
        verdict, trajectory = out
        if best is None or verdict.cost < best[0].cost:
            best = (verdict, trajectory, base)
    seconds = time.perf_counter() - t0
    if best is None:
        return Attempt(None, last, reason, tried, seconds)
    verdict, trajectory, base = best
    rows = tuple(tuple(float(v) for v in r) for r in base)
    solution = Solution(task.id, cost_function, assembly, rows, trajectory, verdict.cost,
                        _meta(seconds))
    return Attempt(solution, verdict, "", tried, seconds)
