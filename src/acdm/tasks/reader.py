"""Read a CoBRA task file into a :class:`~acdm.tasks.model.Task`.

The file is read with the project's safe reader (:func:`acdm.documents.load_document`:
duplicate keys, ``NaN``/``Infinity``, oversized files refused, every key located),
then checked in two passes, both before any work:

1. what acdm cannot honour is refused with the key path, line and what is supported:
   goal types ``pick``, ``place``, ``leave``, ``cover`` (Timor 1.1.1 has none of them
   either), the constraint ``goalsBySameRobot``, ``frames`` and ``nominalParent``
   (named frames), ``objects``, forces and torques on a followed path, and the
   projections Timor does not evaluate (``phi``, ``R P Y``, ``Alpha Beta Gamma``,
   ``A B C D``);
2. the structure is validated with pydantic (:mod:`acdm.tasks.schema`): unknown keys,
   missing keys, bad poses (not 4×4, not rigid), intervals with lower > upper.

Then goal IDs must be unique, ``returnToGoal`` and a goal order must name goals, goal
constraints must be local ones (joint limits, collisions, end effector), and mesh files
must lie in the task's *package folder*: the folder that the task's ID is relative to
(Timor's rule: ``…/simple/PTP_3.json`` with ID ``simple/PTP_3`` has its package folder
above ``simple/``), or the task file's folder when the path does not end in the ID.
"""

from __future__ import annotations

import json
import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import pydantic

from acdm.catalog.cobra_schema import GeometrySpec
from acdm.documents import load_document, raise_validation_error
from acdm.documents.yamlsource import Document
from acdm.errors import CatalogError, TaskFileError, quote
from acdm.tasks import model as m
from acdm.tasks.schema import (
    BaseSpec,
    EndEffectorSpec,
    FlagSpec,
    FollowSpec,
    JointSpec,
    OrderSpec,
    PauseSpec,
    PoseGoalSpec,
    ReturnToSpec,
    TaskFileSpec,
    TolerancedPoseSpec,
)
from acdm.tasks.tolerance import PROJECTIONS, UNSUPPORTED_PROJECTIONS, Projection, ToleratedPose

__all__ = ["is_task", "read_task", "task_from_document"]

KeyPath = tuple[str | int, ...]

GOAL_TYPES = ("at", "reach", "returnTo", "pause", "follow")
CONSTRAINT_TYPES = ("joint", "selfCollisionFree", "collisionFree", "allGoalsFulfilled",
                    "allGoalsFulfilledInOrder", "basePlacement", "endEffector",
                    "validAssembly")


def is_task(data: object) -> bool:
    """Whether ``data`` looks like a CoBRA task: a ``header`` with ``ID``/``taskID`` or
    ``timeStepSize``, and ``goals`` or ``constraints``.

    >>> is_task({"header": {"ID": "x"}, "goals": []}), is_task({"modules": []})
    (True, False)
    """
    if not isinstance(data, Mapping):
        return False
    header = data.get("header")
    return (isinstance(header, Mapping)
            and any(k in header for k in ("ID", "taskID", "timeStepSize"))
            and ("goals" in data or "constraints" in data))


class _Reader:
    def __init__(self, doc: Document) -> None:
        self.doc = doc

    def fail(self, message: str, key_path: Sequence[str | int]) -> TaskFileError:
        line, column = self.doc.locate(tuple(key_path))
        return TaskFileError(message, path=self.doc.path, key_path=tuple(key_path),
                             line=line, column=column)

    # -- pass 1: what acdm cannot honour ----------------------------------------------

    def refuse_unsupported(self, data: Mapping[str, Any]) -> None:
        for key in ("frames", "objects"):
            if data.get(key):
                raise self.fail(f"'{key}' is not supported by acdm (nor evaluated by Timor "
                                "1.1.1); give poses in the world frame", (key,))
        for i, goal in enumerate(_items(data.get("goals"))):
            self._goal(goal, ("goals", i))
        self._constraints(data.get("constraints"), ("constraints",))
        self._poses(data, ())

    def _goal(self, goal: object, at: KeyPath) -> None:
        if not isinstance(goal, Mapping) or "type" not in goal:
            return  # pydantic says what is missing
        kind = goal["type"]
        if kind not in GOAL_TYPES:
            raise self.fail(
                f"goal type {quote(kind)} is not supported; supported: {', '.join(GOAL_TYPES)} "
                "(pick, place, leave and cover are drafts of the 2022 schema that Timor "
                "1.1.1 does not evaluate either)", (*at, "type"))
        for key in ("externalForce", "externalTorque"):
            if key in goal:
                raise self.fail("external forces on a followed path are not supported",
                                (*at, key))
        path = goal.get("trajectory")
        if isinstance(path, Mapping):
            for key in ("force", "torque", "forceTorqueReferenceFrame"):
                if key in path:
                    raise self.fail("forces and torques along a followed path are not "
                                    "supported (only poses and times)",
                                    (*at, "trajectory", key))
        self._constraints(goal.get("constraints"), (*at, "constraints"))

    def _constraints(self, items: object, at: KeyPath) -> None:
        for k, c in enumerate(_items(items)):
            if isinstance(c, Mapping) and "type" in c and c["type"] not in CONSTRAINT_TYPES:
                extra = (" (Timor 1.1.1 does not implement it)"
                         if c["type"] == "goalsBySameRobot" else "")
                raise self.fail(f"constraint type {quote(c['type'])} is not supported{extra}; "
                                f"supported: {', '.join(CONSTRAINT_TYPES)}",
                                (*at, k, "type"))

    def _poses(self, node: object, at: KeyPath) -> None:
        """Every tolerated pose: no named frames, only projections acdm evaluates."""
        if isinstance(node, Mapping):
            if "nominal" in node:
                parent = node.get("nominalParent", "world")
                if parent != "world":
                    raise self.fail(f"nominalParent {quote(parent)}: named frames are not "
                                    "supported; give the nominal pose in the world frame",
                                    (*at, "nominalParent"))
                for k, name in enumerate(_items(node.get("toleranceProjection"))):
                    self._projection(name, (*at, "toleranceProjection", k))
            for key, value in node.items():
                self._poses(value, (*at, key))
        elif isinstance(node, list):
            for k, value in enumerate(node):
                self._poses(value, (*at, k))

    def _projection(self, name: object, at: KeyPath) -> None:
        if not isinstance(name, str) or name in PROJECTIONS:
            return  # not a string: pydantic says so
        valid = ", ".join(PROJECTIONS)
        if name in UNSUPPORTED_PROJECTIONS:
            hint = " (use phi_cyl or phi_sph)" if name == "phi" else ""
            raise self.fail(f"tolerance projection {quote(name)} is in the 2022 schema but not "
                            f"evaluated by Timor 1.1.1 nor acdm{hint}; supported: {valid}", at)
        raise self.fail(f"unknown tolerance projection {quote(name)}; valid: {valid}", at)

    # -- pass 3: build ---------------------------------------------------------------

    def pose(self, spec: TolerancedPoseSpec, at: KeyPath) -> ToleratedPose:
        frames = spec.toleranceFrame or ["nominal"] * len(spec.toleranceProjection)
        out = []
        for k, (name, (lo, hi), frame) in enumerate(zip(
                spec.toleranceProjection, spec.tolerance, frames, strict=True)):
            self._projection(name, (*at, "toleranceProjection", k))
            low, high = PROJECTIONS[name]
            if lo < low or hi > high:
                raise self.fail(f"the tolerance of {quote(name)} must lie in [{low}, {high}], got "
                                f"[{lo}, {hi}]", (*at, "tolerance", k))
            out.append(Projection(name, lo, hi, frame))
        return ToleratedPose(spec.nominal, tuple(out))

    def constraint(self, c: Any, at: KeyPath, local: bool) -> m.Constraint | None:
        if isinstance(c, JointSpec):
            return m.JointLimits(tuple(dict.fromkeys(c.parts)))
        if isinstance(c, FlagSpec):
            if c.type == "validAssembly":
                return None  # Timor: always true (acdm builds only valid assemblies)
            flags: dict[str, m.Constraint] = {"selfCollisionFree": m.SelfCollisionFree(),
                                              "collisionFree": m.CollisionFree(),
                                              "allGoalsFulfilled": m.AllGoalsFulfilled()}
            flag = flags[c.type]
            if local and isinstance(flag, m.AllGoalsFulfilled):
                raise self.fail("allGoalsFulfilled is a task constraint, not a goal's",
                                (*at, "type"))
            return flag
        if isinstance(c, EndEffectorSpec):
            inf = float("inf")
            return m.EndEffector(None if c.pose is None else self.pose(c.pose, (*at, "pose")),
                                 -inf if c.v_min is None else c.v_min,
                                 inf if c.v_max is None else c.v_max,
                                 -inf if c.o_min is None else c.o_min,
                                 inf if c.o_max is None else c.o_max)
        if local:
            raise self.fail(f"{c.type} is a task constraint, not a goal's; move it to the "
                            "task's constraints", (*at, "type"))
        if isinstance(c, OrderSpec):
            return m.GoalOrder(tuple(c.order))
        assert isinstance(c, BaseSpec)
        return m.BasePlacement(self.pose(c.pose, (*at, "pose")))

    def constraints(self, items: Sequence[Any], at: KeyPath, local: bool
                    ) -> tuple[Any, ...]:
        built = (self.constraint(c, (*at, k), local) for k, c in enumerate(items))
        return tuple(c for c in built if c is not None)

    def goal(self, g: Any, at: KeyPath) -> m.Goal:
        local = self.constraints(g.constraints, (*at, "constraints"), True)
        if isinstance(g, PoseGoalSpec):
            cls = m.At if g.type == "at" else m.Reach
            return cls(g.ID, self.pose(g.goalPose, (*at, "goalPose")), local)
        if isinstance(g, ReturnToSpec):
            return m.ReturnTo(g.ID, g.returnToGoal, local)
        if isinstance(g, PauseSpec):
            return m.Pause(g.ID, g.duration, local)
        assert isinstance(g, FollowSpec)
        poses = tuple(self.pose(p, (*at, "trajectory", "pose", k))
                      for k, p in enumerate(g.trajectory.pose))
        times = None if g.trajectory.t is None else tuple(g.trajectory.t)
        return m.Follow(g.ID, poses, times, local)

    def shapes(self, items: Sequence[GeometrySpec], folder: Path, at: KeyPath
               ) -> tuple[m.ObstacleShape, ...]:
        from acdm.catalog.cobra_schema import (
            BoxParameters,
            CylinderParameters,
            MeshParameters,
            SphereParameters,
        )
        from acdm.catalog.meshes import mesh_path
        from acdm.tasks.schema import rigid_problem

        out = []
        for k, g in enumerate(items):
            where = (*at, k)
            problem = rigid_problem(g.pose)
            if problem is not None:
                raise self.fail(f"not a homogeneous transform: {problem}", (*where, "pose"))
            try:
                if g.type == "box":
                    b = BoxParameters.model_validate(g.parameters)
                    out.append(m.ObstacleShape("box", (b.x, b.y, b.z), g.pose))
                elif g.type == "cylinder":
                    c = CylinderParameters.model_validate(g.parameters)
                    out.append(m.ObstacleShape("cylinder", (c.r, c.z), g.pose))
                elif g.type == "sphere":
                    s = SphereParameters.model_validate(g.parameters)
                    out.append(m.ObstacleShape("sphere", (s.r,), g.pose))
                elif g.type == "mesh":
                    mp = MeshParameters.model_validate(g.parameters)
                    file = mesh_path(folder, mp.file, (*where, "parameters", "file"),
                                     source=self.doc.path)
                    scale = mp.scale if isinstance(mp.scale, tuple) else (mp.scale,) * 3
                    out.append(m.ObstacleShape("mesh", scale, g.pose, file))
                else:
                    raise self.fail("an obstacle geometry is a box, cylinder, sphere or mesh",
                                    (*where, "type"))
            except CatalogError as exc:
                raise self.fail(exc.message.replace("catalog's folder", "task's folder"),
                                exc.key_path) from None
            except pydantic.ValidationError as exc:
                first = exc.errors(include_url=False)[0]
                loc = ".".join(str(p) for p in first["loc"])
                raise self.fail(f"{g.type} parameters: {loc + ': ' if loc else ''}"
                                f"{first['msg']}", (*where, "parameters")) from None
        return tuple(out)


def _items(value: object) -> list[Any]:
    return value if isinstance(value, list) else []


def package_folder(path: str, task_id: str) -> Path:
    """The folder a task's file names are relative to (see the module docstring)."""
    if path.startswith("<"):
        return Path.cwd()
    file = Path(os.path.abspath(path))
    parts = Path(task_id).parts
    if parts and file.with_suffix("").parts[-len(parts):] == parts:
        return Path(*file.with_suffix("").parts[:-len(parts)])
    return file.parent


def task_from_document(doc: Document) -> m.Task:
    """Check and build the task in ``doc`` (see the module docstring).

    Raises:
        TaskFileError: With the key path and line of the first problem.
    """
    r = _Reader(doc)
    if not isinstance(doc.data, Mapping):
        raise r.fail("a task file is a JSON object", ())
    r.refuse_unsupported(doc.data)
    try:
        spec = TaskFileSpec.model_validate(doc.data)
    except pydantic.ValidationError as exc:
        raise_validation_error(doc, exc, TaskFileError, model=TaskFileSpec)
    h = spec.header
    task_id = h.ID if h.ID is not None else str(h.taskID)
    meta = tuple((k, json.dumps(v)) for k, v in h.model_dump().items()
                 if k not in ("ID", "taskID", "taskName", "timeStepSize", "gravity"))
    header = m.Header(task_id, h.taskName, float(h.timeStepSize),
                      tuple(float(g) for g in h.gravity), meta)  # type: ignore[arg-type]
    folder = package_folder(doc.path, task_id)
    obstacles = tuple(
        m.Obstacle(o.ID, o.name, r.shapes(o.collision, folder, ("obstacles", i, "collision")),
                   r.shapes(o.visual, folder, ("obstacles", i, "visual")), o.pose)
        for i, o in enumerate(spec.obstacles))
    goals = tuple(r.goal(g, ("goals", i)) for i, g in enumerate(spec.goals))
    constraints = r.constraints(spec.constraints, ("constraints",), False)
    seen: set[str] = set()
    for i, g in enumerate(goals):
        if g.id in seen:
            raise r.fail(f"two goals have the ID {quote(g.id)}", ("goals", i, "ID"))
        seen.add(g.id)
    for i, g in enumerate(goals):
        if isinstance(g, m.ReturnTo) and g.target is not None and g.target not in seen:
            raise r.fail(f"returnToGoal {quote(g.target)} names no goal; goals: "
                         f"{', '.join(sorted(seen))}", ("goals", i, "returnToGoal"))
    for k, c in enumerate(constraints):
        if isinstance(c, m.GoalOrder):
            for j, gid in enumerate(c.order):
                if gid not in seen:
                    raise r.fail(f"goal {quote(gid)} of the order names no goal",
                                 ("constraints", k, "order", j))
    if sum(isinstance(c, m.BasePlacement) for c in constraints) > 1:
        raise r.fail("a task has at most one basePlacement constraint", ("constraints",))
    return m.Task(header, obstacles, goals, constraints, path=doc.path)


def read_task(source: str | os.PathLike[str] | Mapping[str, Any]) -> m.Task:
    """Read a CoBRA task (a JSON file, or its data as a mapping).

    Raises:
        TaskFileError: An unreadable or invalid file, or something acdm cannot honour,
            with the key path and line.
    """
    doc = load_document(source, error=TaskFileError)
    if not is_task(doc.data):
        raise TaskFileError("not a CoBRA task: expected a 'header' with 'ID' (or "
                            "'taskID') and 'goals'", path=doc.path)
    return task_from_document(doc)
