"""A CoBRA task as frozen data: header, obstacles, goals and constraints.

Everything is in CoBRA's units: metres, radians, seconds, kg, N·m; poses are 4×4
homogeneous transforms (rows) in the world frame. What each goal and constraint means
(when it is checked, against what) is stated on its class; the judge
(:mod:`acdm.tasks.judge`) implements exactly that.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

from acdm.tasks.tolerance import ToleratedPose

__all__ = ["AllGoalsFulfilled", "At", "BasePlacement", "CollisionFree", "Constraint",
           "EndEffector", "Follow", "Goal", "GoalOrder", "Header", "JointLimits",
           "LocalConstraint", "Obstacle", "ObstacleShape", "Pause", "Reach", "ReturnTo",
           "SelfCollisionFree", "Task"]

Matrix = tuple[tuple[float, ...], ...]
JointPart = Literal["q", "dq", "ddq", "tau"]

#: The largest translational and rotational speed (m/s, rad/s; every component of the
#: end effector's twist in world axes) at which a ``reach`` goal counts as standing
#: still (Timor 1.1.1's default).
REACH_SPEED = 1e-3
#: The largest L2 distance between q (and dq, ddq) for a ``returnTo`` goal.
RETURN_DISTANCE = 1e-4


@dataclass(frozen=True)
class Header:
    """Task metadata.

    Attributes:
        id: The task's ``ID`` (Timor 1.1.1; a string such as ``simple/PTP_1``) or the
            2022 schema's integer ``taskID``, as text.
        name: ``taskName``.
        time_step: ``timeStepSize`` (s, default 0.01).
        gravity: World-frame gravity (m/s², default ``(0, 0, −9.81)``).
        meta: The other header keys (version, authors, date, tags, …), each with its
            value as JSON text.
    """

    id: str
    name: str = ""
    time_step: float = 0.01
    gravity: tuple[float, float, float] = (0.0, 0.0, -9.81)
    meta: tuple[tuple[str, str], ...] = ()


@dataclass(frozen=True)
class ObstacleShape:
    """One geometry of an obstacle.

    Attributes:
        kind: ``box`` (``size`` = full x, y, z), ``cylinder`` (radius, length along its
            z, centred), ``sphere`` (radius) or ``mesh`` (``size`` = scale x, y, z).
        size: As above, metres.
        pose: The geometry's pose in the world frame (4×4).
        mesh: The mesh file (resolved, inside the task's folder), meshes only.
    """

    kind: Literal["box", "cylinder", "sphere", "mesh"]
    size: tuple[float, ...]
    pose: Matrix
    mesh: str | None = None


@dataclass(frozen=True)
class Obstacle:
    """An obstacle: its collision geometry is what the robot must not hit.

    Attributes:
        id: ``ID``.
        name: ``name``.
        collision: The geometries checked for collisions.
        visual: The geometries to draw (not checked).
        pose: The obstacle's own ``pose`` if given (display only: Timor places each
            geometry by its own pose).
    """

    id: str
    name: str
    collision: tuple[ObstacleShape, ...]
    visual: tuple[ObstacleShape, ...] = ()
    pose: Matrix | None = None


# -- constraints ---------------------------------------------------------------------

@dataclass(frozen=True)
class JointLimits:
    """``joint``: at every time step, ``q`` within the joints' position limits, and
    ``|dq|``, ``|ddq|``, ``|tau|`` within the velocity, acceleration and peak-torque
    limits, for the parts listed. ``tau`` is the inverse dynamics of the trajectory
    with the task's gravity, plus the motors' rotor inertia (``gear² · I_m · ddq``)
    and friction (``viscous · dq + coulomb · sin(atan(100 · dq))``), as Timor
    commands it."""

    parts: tuple[JointPart, ...]


@dataclass(frozen=True)
class SelfCollisionFree:
    """``selfCollisionFree``: no two robot bodies with at least two joints between them
    collide, at any time step."""


@dataclass(frozen=True)
class CollisionFree:
    """``collisionFree``: no self-collision and no robot body (the base included)
    collides with an obstacle's collision geometry, at any time step."""


@dataclass(frozen=True)
class AllGoalsFulfilled:
    """``allGoalsFulfilled``: every goal is achieved (with its own constraints)."""


@dataclass(frozen=True)
class GoalOrder:
    """``allGoalsFulfilledInOrder``: the goals listed appear in ``goal2time`` in this
    order of their times (only their times count, not whether they are achieved)."""

    order: tuple[str, ...]


@dataclass(frozen=True)
class BasePlacement:
    """``basePlacement``: the solution's base pose is accepted by ``pose``."""

    pose: ToleratedPose


@dataclass(frozen=True)
class EndEffector:
    """``endEffector``: at every time step the tool's speed ``|v|`` (m/s) lies in
    ``[v_min, v_max]``, its angular speed ``|ω|`` (rad/s) in ``[o_min, o_max]``, and
    (if given) its pose is accepted by ``pose``."""

    pose: ToleratedPose | None = None
    v_min: float = float("-inf")
    v_max: float = float("inf")
    o_min: float = float("-inf")
    o_max: float = float("inf")


LocalConstraint = JointLimits | SelfCollisionFree | CollisionFree | EndEffector
Constraint = LocalConstraint | AllGoalsFulfilled | GoalOrder | BasePlacement


# -- goals ---------------------------------------------------------------------------

@dataclass(frozen=True)
class At:
    """``at``: at the goal's time (``goal2time``), the tool pose is accepted by
    ``pose``. A goal's ``constraints`` must hold at every time step up to its time."""

    id: str
    pose: ToleratedPose
    constraints: tuple[LocalConstraint, ...] = ()


@dataclass(frozen=True)
class Reach:
    """``reach``: as ``at``, and the tool stands still: every component of its twist
    (world axes) at most :data:`REACH_SPEED`."""

    id: str
    pose: ToleratedPose
    constraints: tuple[LocalConstraint, ...] = ()


@dataclass(frozen=True)
class ReturnTo:
    """``returnTo``: at the goal's time, q, dq and ddq are each within
    :data:`RETURN_DISTANCE` (L2) of those at goal ``target``'s time (``None``: at
    t = 0)."""

    id: str
    target: str | None = None
    constraints: tuple[LocalConstraint, ...] = ()


@dataclass(frozen=True)
class Pause:
    """``pause``: from the last time step at or before ``t_goal − duration`` up to the
    goal's time, q stays exactly as at the start and dq, ddq are exactly zero."""

    id: str
    duration: float
    constraints: tuple[LocalConstraint, ...] = ()


@dataclass(frozen=True)
class Follow:
    """``follow``: the tool passes through ``poses`` in order, ending at the goal's
    time. With ``times`` (s, from the start of the path) pose ``k`` must be accepted at
    ``t_goal − times[-1] + times[k]``; without, going back from the goal's time each
    pose (last first) is accepted at some step, no later than where the next one was."""

    id: str
    poses: tuple[ToleratedPose, ...]
    times: tuple[float, ...] | None = None
    constraints: tuple[LocalConstraint, ...] = ()


Goal = At | Reach | ReturnTo | Pause | Follow


@dataclass(frozen=True)
class Task:
    """A CoBRA task.

    Attributes:
        header: Metadata, time step and gravity.
        obstacles: What the robot must not hit (with ``collisionFree``).
        goals: What the robot must do, in file order.
        constraints: What must hold for the whole solution, in file order.
        path: The file it was read from (``"<mapping>"`` for data).
    """

    header: Header
    obstacles: tuple[Obstacle, ...] = ()
    goals: tuple[Goal, ...] = ()
    constraints: tuple[Constraint, ...] = ()
    path: str = field(default="<mapping>", compare=False)

    @property
    def id(self) -> str:
        """The task's ID."""
        return self.header.id

    def goal(self, goal_id: str) -> Goal:
        """The goal with ID ``goal_id`` (KeyError if none)."""
        for g in self.goals:
            if g.id == goal_id:
                return g
        raise KeyError(goal_id)

    def base_placement(self) -> BasePlacement | None:
        """The task's base placement constraint, if it has one."""
        return next((c for c in self.constraints if isinstance(c, BasePlacement)), None)
