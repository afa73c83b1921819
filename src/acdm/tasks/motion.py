"""A robot placed in a task's world and moving along a joint trajectory: the quantities
a task is judged on, each computed once and only when asked for.

Frames: the robot computes in its base frame; :class:`Motion` turns poses, twists and
gravity between it and the world with the base pose ``B`` (world ← base). Units: the
robot must compute in metres (:func:`acdm.tasks.assembly.build_robot` builds it so);
q in rad (m for prismatic joints), t in s, torques in N·m.
"""

from __future__ import annotations

from functools import cached_property

import numpy as np
from numpy.typing import ArrayLike, NDArray

from acdm.catalog.parts import Shape, as_matrix4
from acdm.description.obstacles import Obstacle
from acdm.errors import TaskFileError
from acdm.kinematics.transforms import inv_transform
from acdm.motion.drives import drive_torques
from acdm.robots.serial import Robot
from acdm.tasks import model as m

__all__ = ["Motion", "joint_ratings", "obstacles_in_base"]

Array = NDArray[np.float64]


def joint_ratings(robot: Robot) -> dict[str, Array]:
    """Per joint (q order): position limits ``q_lo``, ``q_hi``, the limits of
    ``|dq|``, ``|ddq|``, ``|tau|`` (``inf``: unknown), gear ratio (1 when unknown),
    rotor inertia, Coulomb and viscous friction (0 when unknown)."""
    joints = [j for inst in robot.description.instances if inst.module_type is not None
              for j in inst.module_type.joints]
    if len(joints) != robot.dof:
        raise TaskFileError("every joint of the robot needs its module's ratings")

    def col(get: object, default: float) -> Array:
        assert callable(get)
        return np.array([default if get(j) is None else float(get(j)) for j in joints])

    inf = float("inf")
    return {"q_lo": robot.qlim[0].astype(np.float64), "q_hi": robot.qlim[1].astype(np.float64),
            "dq": col(lambda j: j.max_speed, inf), "ddq": col(lambda j: j.max_acceleration, inf),
            "tau": col(lambda j: j.peak_effort, inf), "gear": col(lambda j: j.gear_ratio, 1.0),
            "rotor": col(lambda j: j.motor_inertia_kgm2, 0.0),
            "coulomb": col(lambda j: j.friction_coulomb, 0.0),
            "viscous": col(lambda j: j.friction_viscous, 0.0)}


def obstacles_in_base(task: m.Task, base: Array) -> tuple[Obstacle, ...]:
    """The task's collision geometries as acdm obstacles in the robot's base frame (m)."""
    to_base = inv_transform(base)
    out = []
    for o in task.obstacles:
        for k, s in enumerate(o.collision):
            pose = to_base @ np.array(s.pose, dtype=np.float64)
            out.append(Obstacle(f"{o.id}.{k}", Shape(s.kind, s.size, as_matrix4(pose),
                                                     mesh=s.mesh), "m"))
    return tuple(out)


class Motion:
    """The robot at base pose ``base`` following ``(t, q, dq, ddq)`` in ``task``'s world.

    Args:
        task: Gives gravity and obstacles.
        robot: A robot computing in metres.
        base: 4×4 world ← base.
        t: ``(N,)`` s; q, dq, ddq: ``(N, dof)``.
        acceleration_limits: Apply the modules' joint acceleration limits to ``ddq``.
            Off by default, as in Timor 1.1.1, whose robots have none (it does not read
            a database's ``acceleration``): then ``|ddq|`` is unlimited.
    """

    def __init__(self, task: m.Task, robot: Robot, base: ArrayLike, t: ArrayLike,
                 q: ArrayLike, dq: ArrayLike, ddq: ArrayLike, *,
                 acceleration_limits: bool = False) -> None:
        if robot.units.length != "m":
            raise TaskFileError(f"a task is judged in metres; the robot computes in "
                                f"{robot.units.length} (build it with units: {{length: m}})")
        self.task, self.robot = task, robot
        self.acceleration_limits = acceleration_limits
        self.base = np.asarray(base, dtype=np.float64).reshape(4, 4)
        self.t = np.asarray(t, dtype=np.float64).reshape(-1)
        shape = (self.t.shape[0], robot.dof)
        self.q, self.dq, self.ddq = (np.ascontiguousarray(np.asarray(a, dtype=np.float64)
                                                          .reshape(shape)) for a in (q, dq, ddq))

    def index(self, t: float) -> int | None:
        """The step at time ``t`` (``np.isclose``, as Timor), ``None`` if not exactly one."""
        hits = np.flatnonzero(np.isclose(self.t, t))
        return int(hits[0]) if hits.shape[0] == 1 else None

    @cached_property
    def ratings(self) -> dict[str, Array]:
        """See :func:`joint_ratings` (``ddq`` unlimited unless ``acceleration_limits``)."""
        ratings = joint_ratings(self.robot)
        if not self.acceleration_limits:
            ratings["ddq"] = np.full(self.robot.dof, np.inf)
        return ratings

    @cached_property
    def tool(self) -> Array:
        """``(N, 4, 4)`` tool poses in the world."""
        T = self.robot.fkine(self.q, check_limits="ignore")
        return np.asarray(np.einsum("ij,njk->nik", self.base, np.asarray(T).reshape(-1, 4, 4)),
                          dtype=np.float64)

    def tool_at(self, i: int) -> Array:
        """The tool pose at step ``i`` (world)."""
        return np.asarray(self.tool[i], dtype=np.float64)

    @cached_property
    def twist(self) -> Array:
        """``(N, 6)`` tool twists ``(v, ω)`` in world axes, v of the tool origin (m/s)."""
        J = np.asarray(self.robot.jacob0(self.q, check_limits="ignore")).reshape(
            -1, 6, self.robot.dof)
        local = np.einsum("nij,nj->ni", J, self.dq)
        R = self.base[:3, :3]
        return np.hstack((local[:, :3] @ R.T, local[:, 3:] @ R.T))

    def link_torques(self) -> Array:
        """``(N, dof)`` inverse dynamics with the task's gravity (no motors, no friction)."""
        g = self.base[:3, :3].T @ np.array(self.task.header.gravity)
        tau = self.robot.rne(self.q, self.dq, self.ddq, gravity=g, check_limits="ignore")
        return np.asarray(tau, dtype=np.float64).reshape(self.q.shape)

    @cached_property
    def torques(self) -> Array:
        """``(N, dof)`` motor torques: :meth:`link_torques` plus rotor inertia
        ``gear² · I_m · ddq`` and friction ``viscous · dq + coulomb · sin(atan(100·dq))``
        (Timor's model)."""
        r = self.ratings
        return drive_torques(self.link_torques(), self.dq, self.ddq, gear_ratio=r["gear"],
                             motor_inertia=r["rotor"], coulomb=r["coulomb"],
                             viscous=r["viscous"])

    @cached_property
    def self_collisions(self) -> NDArray[np.bool_]:
        """``(N,)`` whether the robot hits itself."""
        return np.asarray(self.robot.in_collision(self.q), dtype=bool).reshape(-1)

    @cached_property
    def collisions(self) -> NDArray[np.bool_]:
        """``(N,)`` whether the robot hits itself or an obstacle (its base included)."""
        obstacles = obstacles_in_base(self.task, self.base)
        if not obstacles:
            return self.self_collisions
        # a model of its own, not the robot's cache: a solver tries many base poses, and
        # the robot keeps one model per obstacle set
        from acdm.collision import collision_model

        cm = collision_model(self.robot.description, self.robot.model, obstacles)
        # the model checks every robot shape against the obstacles, the base's too
        return np.asarray(cm.collides(cm.q_array(self.q)), dtype=bool).reshape(-1)

