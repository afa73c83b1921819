"""The task of a design search: what the robot must do, and what "best" means.

A task file (YAML or JSON)::

    name: five-points
    units: {length: mm, angle: rad}       # of this file (converted to the robots' unit)
    targets:                              # poses (xyz + rpy) or positions (xyz only)
      - {xyz: [600, 0, 800]}
      - {xyz: [400, 400, 600], rpy: [pi, 0, 0]}
      - {xyz: [500, -300, 300], tolerance: {position: 2}}
    tolerance: {position: 0.5, rotation: 0.01}   # defaults (length unit, rad)
    payload: {mass: 5, com: [0, 0, 0]}    # kg; centre in the tool frame
    torque_margin: 0.2                    # keep 20 % of every rated torque in reserve
    workspace: {min: [-1500, -1500, 0], max: [1500, 1500, 2000]}  # optional free box
    objectives: [modules, mass, manipulability, torque_margin]
    current: robot.yaml                   # the robot assembled now (for ``changes``)
    ik: {restarts: 10, seed: 0, max_iterations: 100, attempts: 3, every_solution: true}
    gravity: [0, 0, -9.80665]             # m/s², base frame (optional)
    collision_free: true                  # no self-collision, no obstacle touched
    obstacles:                            # the cell (robot base frame, this file's units)
      - {name: table, shape: box, size: [800, 800, 20], pose: {xyz: [600, 0, -10]}}

Paths (motion, not only poses)::

    paths:
      - {name: pick-and-place, through: [front, "pick (tool down)", left], duration: 3}
      - {through: [high, front], cartesian: true}   # a straight tool line, fastest

A path runs through targets (by name, in order) from the candidate's solution at each.
Without ``cartesian`` each leg is a joint-space quintic between the solutions; with it
the tool moves on a straight line (IK sample by sample, :mod:`acdm.motion.cartesian`).
Its ``duration`` (s) is shared among the legs in proportion to their fastest times;
without one, each leg takes its fastest time within the joint speed ratings, made up to
three times 25 % longer while the torques exceed their limit. Along every path the
speeds must stay within the modules' ratings and the torques from inverse dynamics
(RNEA, with the payload) within ``(1 − torque_margin) · rated``, or the candidate is
rejected at stage ``motion``. Objectives ``cycle_time`` (s, the paths' total duration)
and ``energy`` (J, the mechanical energy: joint power ``|τ · q̇|`` integrated over the
paths, as in the CoBRA benchmark's cost functions) read them.

With ``collision_free``, a solution at a target counts only when the modules' collision
shapes (:mod:`acdm.collision`, coal) touch neither each other (the adjacent rule) nor an
obstacle; another IK solution is tried otherwise (``ik.attempts``). ``obstacles`` are
read as in a robot file (:mod:`acdm.io.obstacles`: boxes, cylinders, spheres, meshes).

Objectives (:data:`OBJECTIVES`): ``modules`` (fewest), ``dof`` (fewest), ``mass``
(lowest, kg), ``manipulability`` (highest worst case over the targets) and
``torque_margin`` (largest worst case, ``1 − |τ|/rated`` over joints and targets) and
``changes`` (lowest cost of the build plan from the ``current`` robot, a robot file
relative to the task file: :func:`acdm.reconfiguration`, default costs).

>>> task = load_task({"targets": [{"xyz": [500, 0, 600]}], "payload": {"mass": 5}})
>>> task.targets[0].position_only, task.payload_kg, task.objectives[0]
(True, 5.0, 'modules')
"""

from __future__ import annotations

import hashlib
import os
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
from numpy.typing import NDArray

from acdm.catalog.types import metres_per
from acdm.description import RobotDescription
from acdm.description.obstacles import Obstacle
from acdm.design._files import Reader, read_document
from acdm.design.task_schema import _TaskSpec, _Tolerance
from acdm.documents.paths import AllowPaths, named_file
from acdm.errors import AcdmError, FileError
from acdm.kinematics.transforms import rpy as rpy_matrix

__all__ = ["OBJECTIVES", "IKSettings", "PathGoal", "Target", "Task", "load_task"]

#: Objective name → ``"min"`` or ``"max"``.
OBJECTIVES: dict[str, str] = {"modules": "min", "dof": "min", "mass": "min",
                              "manipulability": "max", "torque_margin": "max",
                              "changes": "min", "cycle_time": "min", "energy": "min"}

@dataclass(frozen=True)
class Target:
    """One target, in the task file's length unit (converted by :meth:`Task.in_unit`).

    Attributes:
        name: Label (``"target 1"`` unless named).
        pose: ``(4, 4)`` pose of the tool in the robot's base frame.
        position_only: Only the position must be reached (no ``rpy`` given).
        tol_position: Position tolerance (length unit).
        tol_rotation: Rotation tolerance (rad).
    """

    name: str
    pose: NDArray[np.float64]
    position_only: bool
    tol_position: float
    tol_rotation: float

    @property
    def mask(self) -> tuple[int, ...]:
        """The IK mask: position only, or the whole pose."""
        return (1, 1, 1, 0, 0, 0) if self.position_only else (1, 1, 1, 1, 1, 1)


@dataclass(frozen=True)
class PathGoal:
    """A motion goal: through targets (indices into :attr:`Task.targets`) in order.

    Attributes:
        name: Label.
        through: Target indices.
        duration: Seconds, or ``None`` for the fastest within the ratings.
        cartesian: Straight tool lines between the targets (else joint-space moves).
    """

    name: str
    through: tuple[int, ...]
    duration: float | None
    cartesian: bool


@dataclass(frozen=True)
class IKSettings:
    """IK options of the search: ``restarts`` and ``max_iterations`` per solve, the
    ``seed``, and how many solves (``attempts``, with different seeds) may be tried per
    target to find a solution that also meets the torque and workspace checks;
    ``every_solution``: where the chain has a closed form for a target
    (:mod:`acdm.design.branches`), a solution that fails a check is followed by every
    other one, instead of further solves."""

    restarts: int = 10
    seed: int = 0
    max_iterations: int = 100
    attempts: int = 3
    every_solution: bool = True


@dataclass(frozen=True)
class Task:
    """A checked task (see the module docstring). Lengths in :attr:`length_unit`.

    Attributes:
        name: Name of the task.
        path: File it was read from.
        length_unit: Unit of every length below.
        targets: The targets.
        payload_kg: Payload mass (kg).
        payload_com: Payload centre in the tool frame (length unit).
        torque_margin: Fraction of each rated torque kept in reserve (0 ≤ m < 1).
        workspace: ``(min, max)`` corners of the obstacle-free box, or ``None``.
        objectives: Objective names, in priority order (ranking ties).
        ik: IK settings.
        gravity: Gravity in the base frame (m/s²), or ``None`` for standard gravity.
        current: The robot assembled now (``changes`` counts the plan from it), or
            ``None``.
        digest: Hash of the task's content (for ``--resume`` checks).
        collision_free: Solutions must be free of collisions.
        obstacles: The cell's obstacles (robot base frame, :attr:`length_unit`).
        paths: Motion goals through the targets.
    """

    name: str
    path: str
    length_unit: str
    targets: tuple[Target, ...]
    payload_kg: float
    payload_com: tuple[float, float, float]
    torque_margin: float
    workspace: tuple[tuple[float, ...], tuple[float, ...]] | None
    objectives: tuple[str, ...]
    ik: IKSettings
    gravity: tuple[float, float, float] | None
    current: RobotDescription | None = field(default=None, compare=False)
    digest: str = field(default="", compare=False)
    collision_free: bool = False
    obstacles: tuple[Obstacle, ...] = ()
    paths: tuple[PathGoal, ...] = ()

    def in_unit(self, unit: str) -> Task:
        """The same task with lengths in ``unit`` (the robots' length unit)."""
        f = float(metres_per(self.length_unit) / metres_per(unit))
        if f == 1.0:
            return self
        targets = []
        for t in self.targets:
            pose = t.pose.copy()
            pose[:3, 3] *= f
            targets.append(replace(t, pose=pose, tol_position=t.tol_position * f))
        box = None if self.workspace is None else (
            tuple(v * f for v in self.workspace[0]), tuple(v * f for v in self.workspace[1]))
        com = (self.payload_com[0] * f, self.payload_com[1] * f, self.payload_com[2] * f)
        return replace(self, length_unit=unit, targets=tuple(targets), workspace=box,
                       payload_com=com,
                       obstacles=tuple(o.in_length_unit(unit) for o in self.obstacles))


def _targets(reader: Reader, spec: _TaskSpec) -> tuple[Target, ...]:
    degrees = spec.units.angle == "deg"
    default_pos = float(spec.tolerance.position) if spec.tolerance.position else 0.5
    default_rot = 0.01 if spec.tolerance.rotation is None else reader.number(
        spec.tolerance.rotation, ("tolerance", "rotation"), angle=True, degrees=degrees)
    if default_rot <= 0:
        reader.fail("the rotation tolerance must be > 0", ("tolerance", "rotation"))
    out = []
    for i, t in enumerate(spec.targets):
        at = ("targets", i)
        xyz = reader.vector(t.xyz, (*at, "xyz"))
        pose = np.eye(4)
        pose[:3, 3] = xyz
        if t.rpy is not None:
            r = reader.vector(t.rpy, (*at, "rpy"), angle=True, degrees=degrees)
            pose[:3, :3] = np.asarray(rpy_matrix(r[0], r[1], r[2]), dtype=np.float64)[:3, :3]
        tol = t.tolerance or _Tolerance()
        tp = float(tol.position) if tol.position is not None else default_pos
        tr = default_rot if tol.rotation is None else reader.number(
            tol.rotation, (*at, "tolerance", "rotation"), angle=True, degrees=degrees)
        if tr <= 0:
            reader.fail("the rotation tolerance must be > 0", (*at, "tolerance", "rotation"))
        out.append(Target(t.name or f"target {i + 1}", pose, t.rpy is None, tp, tr))
    return tuple(out)


def _paths(reader: Reader, spec: _TaskSpec, targets: tuple[Target, ...]
           ) -> tuple[PathGoal, ...]:
    out = []
    names = [t.name for t in targets]
    for i, p in enumerate(spec.paths or []):
        through = []
        for k, name in enumerate(p.through):
            if name not in names:
                reader.fail(f"path {p.name or i + 1} goes through {name!r}, which is not a "
                            f"target; targets: {', '.join(names)}", ("paths", i, "through", k))
            through.append(names.index(name))
        for k in range(1, len(through)):
            if through[k] == through[k - 1]:
                reader.fail("a path goes through the same target twice in a row",
                            ("paths", i, "through", k))
        out.append(PathGoal(p.name or f"path {i + 1}", tuple(through),
                            None if p.duration is None else float(p.duration), p.cartesian))
    objectives = set(spec.objectives)
    if not out and objectives & {"cycle_time", "energy"}:
        reader.fail("the objectives 'cycle_time' and 'energy' need paths: add 'paths: "
                    "[{through: [target, target, ...]}]'", ("objectives",))
    return tuple(out)


def _current(reader: Reader, spec: _TaskSpec, allow_paths: AllowPaths
             ) -> RobotDescription | None:
    """The ``current`` robot (a robot file in the task file's folder or below, or in
    ``allow_paths``: :mod:`acdm.documents.paths`)."""
    if spec.current is None:
        if "changes" in spec.objectives:
            reader.fail("the objective 'changes' needs the robot assembled now: add "
                        "'current: robot.yaml' (a robot file)", ("objectives",))
        return None
    from acdm.io.robot_file import load_description

    doc = reader.doc
    line, column = doc.locate(("current",))
    file = named_file(spec.current, doc.path if doc.path not in ("<mapping>", "<string>")
                      else None, allow_paths, key_path=("current",), error=FileError,
                      line=line, column=column, confine=doc.path != "<mapping>")
    try:
        return load_description(file, allow_paths=allow_paths)
    except AcdmError as exc:
        reader.fail(f"the current robot is not valid: {exc}", ("current",))


def load_task(source: str | os.PathLike[str] | Mapping[str, Any], *,
              allow_paths: AllowPaths = ()) -> Task:
    """Read and check a task file (path, YAML text or mapping); the ``current`` robot
    file it names must be in its folder or below, or in ``allow_paths``.

    Raises:
        FileError: Anything invalid, with the file, key path and line.
    """
    doc, spec = read_document(source, _TaskSpec, "task", "targets")
    reader = Reader(doc)
    com = (0.0, 0.0, 0.0)
    if spec.payload is not None:
        c = reader.vector(spec.payload.com, ("payload", "com"))
        com = (c[0], c[1], c[2])
    box = None
    if spec.workspace is not None:
        lo = reader.vector(spec.workspace.min, ("workspace", "min"))
        hi = reader.vector(spec.workspace.max, ("workspace", "max"))
        for axis in range(3):
            if lo[axis] >= hi[axis]:
                reader.fail(f"workspace min {lo[axis]} is not below max {hi[axis]} on axis "
                            f"{'xyz'[axis]}", ("workspace", "min", axis))
        box = (lo, hi)
    gravity = None
    if spec.gravity is not None:
        g = reader.vector(spec.gravity, ("gravity",))
        gravity = (g[0], g[1], g[2])
    if len(set(spec.objectives)) != len(spec.objectives):
        reader.fail("an objective is listed twice", ("objectives",))
    current = _current(reader, spec, allow_paths)
    obstacles: tuple[Obstacle, ...] = ()
    if spec.obstacles:
        from acdm.io.obstacles import load_obstacles

        data: Any = doc.data
        obstacles = load_obstacles(doc.path if doc.path not in ("<mapping>", "<string>")
                                   else data)
    targets = _targets(reader, spec)
    paths = _paths(reader, spec, targets)
    if spec.collision_free is False and obstacles:
        reader.fail("obstacles are only checked with 'collision_free: true'", ("obstacles",))
    task = Task(name=spec.name, path=doc.path, length_unit=spec.units.length,
                targets=targets,
                payload_kg=float(spec.payload.mass) if spec.payload else 0.0,
                payload_com=com, torque_margin=float(spec.torque_margin), workspace=box,
                objectives=tuple(spec.objectives),
                ik=IKSettings(spec.ik.restarts, spec.ik.seed, spec.ik.max_iterations,
                              spec.ik.attempts, spec.ik.every_solution),
                gravity=gravity, current=current, collision_free=spec.collision_free,
                obstacles=obstacles, paths=paths)
    from acdm.io.robot_writer import robot_mapping

    parts: tuple[object, ...] = (
        task.length_unit, [(t.name, t.pose.round(12).tolist(), t.position_only,
                            t.tol_position, t.tol_rotation) for t in task.targets],
        task.payload_kg, task.payload_com, task.torque_margin, task.workspace,
        task.objectives, task.ik, task.gravity)
    if current is not None:  # (tasks without one keep the digest they always had)
        parts = (*parts, robot_mapping(current))
    if task.collision_free:
        parts = (*parts, "collision_free", [repr(o) for o in obstacles])
    if task.paths:
        parts = (*parts, "paths", task.paths)
    content = repr(parts)
    return replace(task, digest=hashlib.sha256(content.encode()).hexdigest())
