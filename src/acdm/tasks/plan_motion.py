"""A motion through a task's goals for one robot at one base pose.

For a robot (metres) placed at base pose ``B`` (world ← base) in a task's world,
:class:`GoalPlanner` builds the whole trajectory:

1. **Goal configurations** by IK inside each goal's tolerance
   (:func:`acdm.tasks.goal_configs.configurations`), the branch nearest the previous
   configuration first; the start is the first goal's configuration (the robot is set
   up there: goal 1 is met at ``t = 0``), or the zero configuration when it is free.
2. **Paths** between consecutive configurations: the straight joint segment where it is
   free, else OMPL's RRT-Connect (:func:`acdm.motion.planning.plan_path`), every segment
   checked *continuously* (:meth:`acdm.collision.CollisionModel.segment_free`, sound:
   no collision between the checked configurations either) against the robot itself
   and, when the task has a ``collisionFree`` constraint, the obstacles and the base.
3. **Timing** by TOPP-RA (:func:`acdm.motion.planning.time_parameterise`) at the task's
   time step within the joint ranges, speeds, accelerations (the module's where given,
   else top speed in 0.5 s) and peak torques, torques by inverse dynamics with the
   task's gravity plus the drives' rotor inertia and friction (what Timor checks). The
   motion is at rest at every goal. A ``pause`` holds still one step longer than its
   duration (so the held stretch covers it whatever the rounding).
   An ``endEffector`` pose constraint is a state constraint of the planner (every
   checked configuration keeps it; along straight segments at joint steps of at most
   0.01 rad); the judge checks it at every time step afterwards.
4. **Follow goals**: IK along the poses (each start the previous solution), then the
   path through them timed by TOPP-RA (untimed goals: a spline where it is free, else
   straight pieces; every sample checked by the judge later), or a clamped cubic spline
   through the given times (timed goals: the times must be whole time steps).

``speed`` scales the velocity (and ``speed²`` the acceleration) limits: a solver lowers
it when an end-effector speed limit fails.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from acdm.errors import ModelError
from acdm.motion.drives import drives_of
from acdm.motion.limits import MotionLimits
from acdm.motion.planning import DEFAULT_MAX_STEP, NoPathError, plan_path, segment_is_free
from acdm.motion.timing import TimingError, time_parameterise
from acdm.robots.serial import Robot
from acdm.tasks import model as m
from acdm.tasks.goal_configs import configurations
from acdm.tasks.motion import obstacles_in_base
from acdm.tasks.tolerance import ToleratedPose

__all__ = ["GoalPlanner", "PlannedMotion", "PlanningFailed", "goal_sequence"]

Array = NDArray[np.float64]

#: A follow goal with more poses than this is a dense path (IK continues pose to pose).
DENSE_PATH = 50


class PlanningFailed(ModelError):
    """No motion for this robot and base pose (the message says which goal and why)."""


@dataclass(frozen=True)
class PlannedMotion:
    """A sampled motion: ``t (N,)`` s, ``q``, ``dq``, ``ddq`` ``(N, dof)``, and the time
    of every goal."""

    t: Array
    q: Array
    dq: Array
    ddq: Array
    goal2time: dict[str, float]


def goal_sequence(task: m.Task) -> list[m.Goal]:
    """The goals in the order they are done: file order, with the goals of a
    ``allGoalsFulfilledInOrder`` constraint rearranged into its order."""
    goals = list(task.goals)
    for c in task.constraints:
        if isinstance(c, m.GoalOrder):
            slots = [i for i, g in enumerate(goals) if g.id in c.order]
            wanted = [task.goal(gid) for gid in c.order]
            for i, g in zip(slots, wanted, strict=True):
                goals[i] = g
    return goals


def _constraints(task: m.Task) -> list[m.Constraint]:
    return [*task.constraints, *(c for g in task.goals for c in g.constraints)]


def _checks_obstacles(task: m.Task) -> bool:
    return any(isinstance(c, m.CollisionFree) for c in _constraints(task))


class GoalPlanner:
    """Plans :class:`PlannedMotion` for ``robot`` at ``base`` in ``task``."""

    def __init__(self, task: m.Task, robot: Robot, base: Array, *, seed: int = 0,
                 plan_budget: float = 2.0, speed: float = 1.0) -> None:
        from acdm.collision import collision_model

        self.task, self.robot = task, robot
        self.base = np.asarray(base, dtype=np.float64)
        self.rng = np.random.default_rng(seed)
        self.seed, self.plan_budget = seed, plan_budget
        obstacles = obstacles_in_base(task, self.base) if _checks_obstacles(task) else ()
        self.cm = collision_model(robot.description, robot.model, obstacles)
        self.drives = drives_of(robot.description)
        base_limits = MotionLimits.from_joint_limits(robot.limits, acceleration=None)
        accel = np.where(np.isfinite(self.drives.max_acceleration),
                         self.drives.max_acceleration, base_limits.acceleration)
        lo = np.maximum(base_limits.lower, -2 * np.pi)
        hi = np.minimum(base_limits.upper, 2 * np.pi)
        self.limits = MotionLimits(lo, hi, base_limits.velocity * speed, accel * speed ** 2,
                                   base_limits.torque)
        self.gravity = self.base[:3, :3].T @ np.asarray(task.header.gravity, dtype=np.float64)
        self.dt = float(task.header.time_step)
        self.tool_poses = tuple(c.pose for c in _constraints(task)
                                if isinstance(c, m.EndEffector) and c.pose is not None)

    # -- checks ----------------------------------------------------------------------

    def tool_ok(self, q: Array) -> bool:
        """The tool pose keeps every end-effector pose constraint."""
        if not self.tool_poses:
            return True
        T = self.base @ self.robot.fkine(q, check_limits="ignore")
        return all(p.accepts(T) for p in self.tool_poses)

    def free(self, q: Array) -> bool:
        """``q`` is collision-free, inside the joint box, and its tool pose keeps the
        end-effector pose constraints."""
        q = np.ascontiguousarray(q, dtype=np.float64)
        if np.any(q < self.limits.lower) or np.any(q > self.limits.upper):
            return False
        return not self.cm.collides_one(q) and self.tool_ok(q)

    def segment_free(self, qa: Array, qb: Array) -> bool:
        """The straight joint segment is collision-free (continuous check) and keeps the
        end-effector pose constraints (checked at joint steps of at most
        :data:`~acdm.motion.planning.DEFAULT_MAX_STEP`)."""
        if not self.cm.segment_free(qa, qb):
            return False
        return not self.tool_poses or segment_is_free(qa, qb, self.tool_ok, DEFAULT_MAX_STEP)

    def tau(self, q: Array, dq: Array, ddq: Array) -> Array:
        """Link-side inverse dynamics with the task's gravity (N·m)."""
        return np.asarray(self.robot.rne(q, dq, ddq, gravity=self.gravity,
                                         check_limits="ignore"), dtype=np.float64)

    # -- pieces ----------------------------------------------------------------------

    def goal_options(self, pose: ToleratedPose, near: Array | None, count: int = 4
                     ) -> list[Array]:
        """Configurations for a tolerated pose, nearest to ``near`` first."""
        return configurations(self.robot, self.base, pose, self.free, self.rng, near=near,
                              count=count)

    def path(self, qa: Array, qb: Array, index: int) -> Array:
        """Waypoints of a collision-free path ``qa → qb``."""
        return plan_path(qa, qb, self.limits.lower, self.limits.upper, self.free,
                         segment_free=self.segment_free, time_budget=self.plan_budget,
                         seed=self.seed + index).waypoints

    def _timed(self, segments: Sequence[Array], pauses: Sequence[float]
               ) -> tuple[Array, Array, Array, list[int]]:
        tr = time_parameterise(segments, self.limits, self.dt, tau=self.tau,
                               drives=self.drives, is_free=self.free,
                               segment_free=self.segment_free, pauses=pauses)
        ends = [s.end + math.ceil(p / self.dt - 1e-9)
                for s, p in zip(tr.segments, pauses, strict=True)]
        return tr.q, tr.dq, tr.ddq, ends

    def _follow_configs(self, goal: m.Follow, near: Array | None) -> list[Array]:
        """IK along a follow goal's poses. A dense path (more than
        :data:`DENSE_PATH` poses): each pose's IK continues from the previous pose's
        solution. A short one: several branches per pose, and the sequence whose
        fastest joint step (per second of the goal's times) is least (dynamic
        programming over the branches)."""
        dense = len(goal.poses) > DENSE_PATH
        options: list[list[Array]] = []
        for k, pose in enumerate(goal.poses):
            prev = options[-1][0] if options else near
            found = self.goal_options(pose, prev, count=1 if dense and options else 6)
            if not found:
                raise PlanningFailed(f"goal {goal.id}: pose {k} of its path is not "
                                     "reachable collision-free")
            options.append(found)
        qs = [o[0] for o in options] if dense else self._smoothest(goal, options, near)
        for k in range(1, len(qs)):
            if not self.segment_free(qs[k - 1], qs[k]):
                raise PlanningFailed(f"goal {goal.id}: the path collides between poses "
                                     f"{k - 1} and {k}")
        return qs

    @staticmethod
    def _smoothest(goal: m.Follow, options: list[list[Array]], near: Array | None
                   ) -> list[Array]:
        gaps = (np.diff(goal.times) if goal.times is not None
                else np.ones(len(options) - 1))
        start = near if near is not None else options[0][0]
        cost = [float(np.max(np.abs(q - start))) * 1e-3 for q in options[0]]
        back: list[list[int]] = []
        for k in range(1, len(options)):
            step = [[max(cost[i], float(np.max(np.abs(q - p))) / max(float(gaps[k - 1]),
                                                                     1e-9))
                     for i, p in enumerate(options[k - 1])] for q in options[k]]
            back.append([int(np.argmin(row)) for row in step])
            cost = [min(row) for row in step]
        j = int(np.argmin(cost))
        picked = [j]
        for b in reversed(back):
            j = b[j]
            picked.append(j)
        return [options[k][i] for k, i in enumerate(reversed(picked))]

    def _timed_follow(self, goal: m.Follow, qs: list[Array]) -> tuple[Array, Array, Array]:
        from scipy.interpolate import CubicSpline

        assert goal.times is not None
        times = np.asarray(goal.times, dtype=np.float64) - goal.times[0]
        steps = np.round(times / self.dt)
        if np.any(np.abs(steps * self.dt - times) > 1e-9) or np.any(np.diff(steps) <= 0):
            raise PlanningFailed(f"goal {goal.id}: its path's times are not whole, "
                                 f"increasing steps of timeStepSize {self.dt:g} s")
        spline = CubicSpline(steps * self.dt, np.array(qs), bc_type="clamped")
        grid = np.arange(int(steps[-1]) + 1) * self.dt
        q, dq, ddq = (np.asarray(spline(grid, k), dtype=np.float64) for k in range(3))
        q[steps.astype(int)] = np.array(qs)
        dq[[0, -1]], ddq[[0, -1]] = 0.0, 0.0
        tau = self.drives.torques(self.tau(q, dq, ddq), dq, ddq)
        for what, values, limit in (("faster", dq, self.limits.velocity),
                                    ("more torque", tau, self.limits.torque)):
            over = np.abs(values) > limit
            if over.any():
                joint = int(np.flatnonzero(over.any(axis=0))[0])
                raise PlanningFailed(
                    f"goal {goal.id}: passing its poses at the times given needs joint "
                    f"{joint} {what} than its limit "
                    f"({float(np.max(np.abs(values[:, joint]))):.3g} > "
                    f"{float(limit[joint]):.3g})")
        return q, dq, ddq

    # -- the whole motion ------------------------------------------------------------

    def start(self, goals: Sequence[m.Goal]) -> Array:
        """Where the motion starts: the first goal's configuration, else q = 0 if free,
        else a free random configuration."""
        first = goals[0] if goals else None
        pose = (first.pose if isinstance(first, m.At | m.Reach)
                else first.poses[0] if isinstance(first, m.Follow) else None)
        if pose is not None:
            options = self.goal_options(pose, None)
            if not options:
                raise PlanningFailed(f"goal {first.id if first else ''}: not reachable "
                                     "collision-free from this base")
            return options[0]
        for k in range(200):
            q = (np.zeros(self.robot.dof) if k == 0
                 else self.rng.uniform(self.limits.lower, self.limits.upper))
            if self.free(q):
                return q
        raise PlanningFailed("no collision-free start configuration found")

    def plan(self) -> PlannedMotion:
        """The motion through every goal, in :func:`goal_sequence` order.

        Raises:
            PlanningFailed: A goal not reachable, no path, or no timing within limits.
        """
        goals = goal_sequence(self.task)
        here = self.start(goals)
        at_time: dict[str, Array] = {"<start>": here}
        blocks: list[tuple[Array, Array, Array]] = []
        claims: list[tuple[str, int]] = []  # goal, sample index inside the next blocks
        run: list[Array] = []
        pauses: list[float] = []
        owners: list[str] = []
        offset = 0

        def flush(follow: str = "") -> None:
            """Time the run of segments since the last flush (``follow``: the follow
            goal whose lead-in ends it)."""
            nonlocal offset, run, pauses, owners
            if not run:
                return
            try:
                q, dq, ddq, ends = self._timed(run, pauses)
            except TimingError as exc:
                named = [gid for gid in (*owners, follow) if gid]
                raise PlanningFailed(f"goal{'s' if len(named) > 1 else ''} "
                                     f"{', '.join(named)}: {exc}") from None
            for gid, end in zip(owners, ends, strict=True):
                claims.append((gid, offset + end))
            blocks.append((q, dq, ddq))
            offset += len(q) - 1
            run, pauses, owners = [], [], []

        for index, goal in enumerate(goals):
            try:
                if isinstance(goal, m.At | m.Reach):
                    options = self.goal_options(goal.pose, here)
                    if not options:
                        raise PlanningFailed(f"goal {goal.id}: not reachable "
                                             "collision-free from this base")
                    target, waypoints = self._reach(options, here, index, goal.id)
                    run.append(waypoints)
                    pauses.append(0.0)
                elif isinstance(goal, m.Pause):
                    target = here
                    run.append(np.stack([here, here]))
                    pauses.append((math.ceil(goal.duration / self.dt - 1e-9) + 1) * self.dt)
                elif isinstance(goal, m.ReturnTo):
                    target = (at_time["<start>"] if goal.target is None
                              else at_time.get(goal.target, here))
                    run.append(self.path(here, target, index))
                    pauses.append(0.0)
                else:
                    qs = self._follow_configs(goal, here)
                    run.append(self.path(here, qs[0], index))
                    pauses.append(0.0)
                    owners.append("")  # the lead-in claims no goal
                    flush(goal.id)
                    q, dq, ddq = (self._timed_follow(goal, qs) if goal.times is not None
                                  else self._timed([np.array(qs)], [0.0])[:3])
                    blocks.append((q, dq, ddq))
                    offset += len(q) - 1
                    claims.append((goal.id, offset))
                    here = qs[-1]
                    at_time[goal.id] = here
                    continue
            except (NoPathError, TimingError) as exc:
                raise PlanningFailed(f"goal {goal.id}: {exc}") from None
            owners.append(goal.id)
            here = target
            at_time[goal.id] = here
        flush()
        if sum(len(b[0]) for b in blocks) < 2:  # at least two samples: stand still
            still = np.stack([here, here])
            blocks.append((still, np.zeros_like(still), np.zeros_like(still)))
        q = np.concatenate([blocks[0][0], *(b[0][1:] for b in blocks[1:])])
        dq = np.concatenate([blocks[0][1], *(b[1][1:] for b in blocks[1:])])
        ddq = np.concatenate([blocks[0][2], *(b[2][1:] for b in blocks[1:])])
        t = np.arange(len(q), dtype=np.float64) * self.dt
        return PlannedMotion(t, q, dq, ddq, {gid: float(t[i]) for gid, i in claims if gid})

    def _reach(self, options: list[Array], here: Array, index: int, goal: str
               ) -> tuple[Array, Array]:
        """The first option with a path from ``here`` (nearest first)."""
        last: Exception | None = None
        for q in options:
            try:
                return q, self.path(here, q, index)
            except NoPathError as exc:
                last = exc
        raise PlanningFailed(f"goal {goal}: no path to any of {len(options)} "
                             f"configurations: {last}")
