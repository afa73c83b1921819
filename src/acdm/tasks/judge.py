"""Judge a motion against a CoBRA task, as Timor 1.1.1 does.

A solution is **valid** when every task constraint holds (Timor's ``Solution.valid``):

- ``joint``: q, |dq|, |ddq|, |tau| within limits at every step (kinds ``q``, ``dq``,
  ``ddq``, ``tau``);
- ``selfCollisionFree`` / ``collisionFree``: at every step (``self_collision``,
  ``collision``);
- ``endEffector``: at every step (``end_effector``);
- ``basePlacement``: the base pose (``base_placement``);
- ``allGoalsFulfilled``: every goal achieved — its own condition at its time and its
  constraints at every step up to its time (``goal``, or the constraint's kind with the
  goal's ID);
- ``allGoalsFulfilledInOrder``: the listed goals' times in order (``goal_order``).

A goal outside ``allGoalsFulfilled`` does not make a solution invalid (as in Timor);
:attr:`Verdict.achieved` lists the goals achieved either way. Each failure is reported
once, at the first step where it occurs.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from acdm.robots.serial import Robot
from acdm.tasks import model as m
from acdm.tasks.costs import cost, parse_cost_function
from acdm.tasks.motion import Motion
from acdm.tasks.solution import Solution, Trajectory

__all__ = ["Failure", "Verdict", "evaluate", "judge"]


@dataclass(frozen=True)
class Failure:
    """One reason a solution is not valid.

    Attributes:
        kind: ``goal``, ``goal_order``, ``q``, ``dq``, ``ddq``, ``tau``,
            ``self_collision``, ``collision``, ``end_effector`` or ``base_placement``.
        goal: The goal concerned (a goal's own constraint or condition), else ``None``.
        t: The first time (s) at which it fails, ``None`` when not tied to a time.
    """

    kind: str
    goal: str | None = None
    t: float | None = None


@dataclass(frozen=True)
class Verdict:
    """The judgement of a solution.

    Attributes:
        valid: Whether every task constraint holds.
        cost: The solution's cost by its cost function (computed even when invalid).
        failures: Why it is not valid (empty when valid).
        achieved: The IDs of the goals achieved (with their constraints).
    """

    valid: bool
    cost: float
    failures: tuple[Failure, ...] = ()
    achieved: tuple[str, ...] = ()

    def to_json(self) -> dict[str, Any]:
        """``{"valid", "cost", "failures": [{"kind", "goal", "t"}]}``."""
        return {"valid": self.valid, "cost": self.cost,
                "failures": [{"kind": f.kind, "goal": f.goal, "t": f.t}
                             for f in self.failures]}


def _first(bad: np.ndarray, t: np.ndarray, upto: int) -> float | None:
    hits = np.flatnonzero(bad[:upto + 1])
    return float(t[hits[0]]) if hits.shape[0] else None


def _local(c: m.LocalConstraint, mo: Motion, upto: int) -> list[tuple[str, float]]:
    """Failures ``(kind, t)`` of a per-step constraint over steps ``0 … upto``."""
    out: list[tuple[str, float]] = []
    if isinstance(c, m.JointLimits):
        r = mo.ratings
        checks = {"q": lambda: (mo.q < r["q_lo"]) | (mo.q > r["q_hi"]),
                  "dq": lambda: np.abs(mo.dq) > r["dq"],
                  "ddq": lambda: np.abs(mo.ddq) > r["ddq"],
                  "tau": lambda: np.abs(mo.torques) > r["tau"]}
        for part in c.parts:
            t = _first(np.asarray(checks[part]().any(axis=1), dtype=bool), mo.t, upto)
            if t is not None:
                out.append((part, t))
    elif isinstance(c, m.SelfCollisionFree | m.CollisionFree):
        self_only = isinstance(c, m.SelfCollisionFree)
        t = _first(mo.self_collisions if self_only else mo.collisions, mo.t, upto)
        if t is not None:
            out.append(("self_collision" if self_only else "collision", t))
    else:
        v = np.linalg.norm(mo.twist[:, :3], axis=1)
        w = np.linalg.norm(mo.twist[:, 3:], axis=1)
        bad = (v < c.v_min) | (v > c.v_max) | (w < c.o_min) | (w > c.o_max)
        if c.pose is not None:
            pose = c.pose
            bad = bad | np.array([not pose.accepts(mo.tool_at(i)) for i in range(upto + 1)]
                                 + [False] * (len(mo.t) - upto - 1))
        t = _first(bad, mo.t, upto)
        if t is not None:
            out.append(("end_effector", t))
    return out


class _Goals:
    """Whether each goal is achieved (computed once per goal)."""

    def __init__(self, task: m.Task, mo: Motion, goal2time: dict[str, float]) -> None:
        self.task, self.mo, self.goal2time = task, mo, goal2time
        self.cache: dict[str, Failure | None] = {}

    def failure(self, goal: m.Goal) -> Failure | None:
        if goal.id not in self.cache:
            self.cache[goal.id] = self._check(goal)
        return self.cache[goal.id]

    def _check(self, g: m.Goal) -> Failure | None:
        mo = self.mo
        t_goal = self.goal2time.get(g.id)
        i = None if t_goal is None else mo.index(t_goal)
        if t_goal is None or i is None:
            return Failure("goal", g.id, t_goal)
        if not self._condition(g, i, t_goal):
            return Failure("goal", g.id, t_goal)
        for c in g.constraints:
            for kind, t in _local(c, mo, i):
                return Failure(kind, g.id, t)
        return None

    def _condition(self, g: m.Goal, i: int, t_goal: float) -> bool:
        mo = self.mo
        if isinstance(g, m.At | m.Reach):
            if not g.pose.accepts(mo.tool_at(i)):
                return False
            return not isinstance(g, m.Reach) or float(np.max(np.abs(mo.twist[i]))) \
                <= m.REACH_SPEED
        if isinstance(g, m.ReturnTo):
            t_other = 0.0 if g.target is None else self.goal2time.get(g.target)
            j = None if t_other is None else mo.index(t_other)
            if j is None:
                return False
            return all(float(np.linalg.norm(a[i] - a[j])) <= m.RETURN_DISTANCE
                       for a in (mo.q, mo.dq, mo.ddq))
        if isinstance(g, m.Pause):
            before = np.flatnonzero(mo.t <= t_goal - g.duration + 1e-9)
            if before.shape[0] == 0:
                return False
            k = int(before[-1])
            return bool(np.all(mo.q[k:i + 1] == mo.q[k]) and not mo.dq[k:i + 1].any()
                        and not mo.ddq[k:i + 1].any())
        return self._follow(g, i, t_goal)

    def _follow(self, g: m.Follow, i: int, t_goal: float) -> bool:
        mo = self.mo
        if g.times is not None:
            start = t_goal - g.times[-1]
            for pose, dt in zip(g.poses, g.times, strict=True):
                k = mo.index(start + dt)
                if k is None or not pose.accepts(mo.tool_at(k)):
                    return False
            return True
        k = i
        for pose in reversed(g.poses):
            while not pose.accepts(mo.tool_at(k)):
                k -= 1
                if k < 0:
                    return False
        return True


def evaluate(task: m.Task, robot: Robot, base_pose: ArrayLike, trajectory: Trajectory,
             cost_function: str = "", *, acceleration_limits: bool = False) -> Verdict:
    """Judge ``robot`` at ``base_pose`` (4×4 world ← base, m) following ``trajectory``
    in ``task``: the function a solver calls on a candidate (the robot is built once,
    e.g. by :func:`acdm.tasks.assembly.build_robot`; the base pose and the trajectory
    vary). ``robot`` must compute in metres. ``acceleration_limits``: also apply the
    modules' joint acceleration limits (Timor 1.1.1 does not; see
    :class:`~acdm.tasks.motion.Motion`).

    Raises:
        TaskFileError: An unknown cost function, or a trajectory whose joint count is
            not the robot's.
    """
    from acdm.errors import TaskFileError

    parse_cost_function(cost_function)
    t, q, dq, ddq = trajectory.arrays()
    if q.shape[1] != robot.dof:
        raise TaskFileError(f"the trajectory has {q.shape[1]} joint values per step, the "
                            f"robot {robot.dof} joints", key_path=("trajectory", "q"))
    mo = Motion(task, robot, base_pose, t, q, dq, ddq,
                acceleration_limits=acceleration_limits)
    goal2time = dict(trajectory.goal2time)
    goals = _Goals(task, mo, goal2time)
    failures: list[Failure] = []
    last = len(t) - 1
    for c in task.constraints:
        if isinstance(c, m.AllGoalsFulfilled):
            failures.extend(f for g in task.goals if (f := goals.failure(g)) is not None)
        elif isinstance(c, m.GoalOrder):
            claimed = [gid for gid, _ in sorted(goal2time.items(), key=lambda kv: kv[1])]
            if [gid for gid in claimed if gid in c.order] != list(c.order):
                failures.append(Failure("goal_order"))
        elif isinstance(c, m.BasePlacement):
            if not c.pose.accepts(mo.base):
                failures.append(Failure("base_placement"))
        else:
            failures.extend(Failure(kind, None, at) for kind, at in _local(c, mo, last))
    unique = tuple(dict.fromkeys(failures))
    achieved = tuple(g.id for g in task.goals if goals.failure(g) is None)
    value = cost(cost_function, mo, len(achieved), len(task.goals))
    return Verdict(not unique, value, unique, achieved)


def judge(task: m.Task, solution: Solution, robot: Robot, *,
          acceleration_limits: bool = False) -> Verdict:
    """Judge ``solution`` (built as ``robot``, e.g. by
    :func:`acdm.tasks.assembly.build_robot`) against ``task``."""
    return evaluate(task, robot, np.array(solution.base_pose, dtype=np.float64),
                    solution.trajectory, solution.cost_function,
                    acceleration_limits=acceleration_limits)
