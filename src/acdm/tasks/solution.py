"""CoBRA solutions: which robot (module set, assembly, base pose), how it moves (a
time-stamped joint trajectory with the time of every goal) and by which cost it is rated.

Read with :func:`read_solution` (the 2022 ``SolutionSchema.json``'s structure, as Timor
1.1.1 writes it), written with :func:`write_solution` (JSON that Timor 1.1.1's
``SolutionBase.from_json_file`` loads). Units: s, rad (m for prismatic joints), metres.
"""

from __future__ import annotations

import itertools
import json
import math
import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Annotated, Any

import numpy as np
import pydantic
from numpy.typing import NDArray
from pydantic import BeforeValidator, Field, model_validator

from acdm.catalog.fields import StrictModel, field_error
from acdm.documents import load_document, raise_validation_error
from acdm.errors import TaskFileError, quote
from acdm.tasks.schema import Pose

__all__ = ["Assembly", "Solution", "Trajectory", "is_solution", "read_solution",
           "solution_data", "write_solution"]

Matrix = tuple[tuple[float, ...], ...]
Array = NDArray[np.float64]

#: Keys of a solution that acdm keeps and writes back but does not use.
META_KEYS = ("version", "author", "email", "affiliation", "publication", "date",
             "computationTime", "processorName", "notes", "tags")
#: Their values (as JSON text) for a solution a solver made.
DEFAULT_META: tuple[tuple[str, str], ...] = tuple(
    (k, json.dumps(v)) for k, v in zip(META_KEYS, (
        "2022", [""], [""], [""], "", "2022-01-01", -1.0, "", "", []), strict=True))


@dataclass(frozen=True)
class Assembly:
    """A robot assembled from a module set (CoBRA's ``moduleSet``, ``moduleOrder``,
    ``moduleConnection``, ``baseConnection``).

    Attributes:
        module_set: The database's name (``IMPROV``, …).
        module_order: Module IDs of the database, one per module instance.
        module_connection: ``(i, connector of i, j, connector of j)``: instance ``i``'s
            connector joined to ``j``'s (indices into ``module_order``, connector IDs);
            ``None``: the instances form a chain in ``module_order``.
        base_connection: ``(i, connector, 0)``: instance ``i``'s connector on the base
            pose; ``None`` or empty: the first instance's mount connector.
    """

    module_set: str
    module_order: tuple[str, ...]
    module_connection: tuple[tuple[int, str, int, str], ...] | None = None
    base_connection: tuple[tuple[int, str, int], ...] | None = None


@dataclass(frozen=True)
class Trajectory:
    """A joint trajectory.

    Attributes:
        t: Time of every step (s), strictly increasing.
        q: Joint values per step (rad; m for prismatic joints).
        dq: Joint rates per step, or ``None`` (then ``np.gradient`` of q over t).
        ddq: Joint accelerations per step, or ``None`` (then the gradient of dq).
        goal2time: ``(goal ID, time)`` at which each goal is claimed.
    """

    t: tuple[float, ...]
    q: tuple[tuple[float, ...], ...]
    dq: tuple[tuple[float, ...], ...] | None = None
    ddq: tuple[tuple[float, ...], ...] | None = None
    goal2time: tuple[tuple[str, float], ...] = ()

    @classmethod
    def of(cls, t: Any, q: Any, dq: Any = None, ddq: Any = None,
           goal2time: Mapping[str, float] | None = None) -> Trajectory:
        """From arrays (a solver's output)."""
        def rows(a: Any) -> tuple[tuple[float, ...], ...] | None:
            return None if a is None else tuple(tuple(float(v) for v in r)
                                                 for r in np.atleast_2d(np.asarray(a, float)))
        q_rows = rows(q)
        assert q_rows is not None
        return cls(tuple(float(v) for v in np.ravel(t)), q_rows, rows(dq), rows(ddq),
                   tuple((str(k), float(v)) for k, v in (goal2time or {}).items()))

    def arrays(self) -> tuple[Array, Array, Array, Array]:
        """``t (N,)``, ``q``, ``dq``, ``ddq`` ``(N, dof)`` as float arrays, the missing
        rates by numerical gradient (as Timor)."""
        t = np.array(self.t, dtype=np.float64)
        q = np.array(self.q, dtype=np.float64).reshape(len(self.t), -1)
        if self.dq is not None:
            dq = np.array(self.dq, dtype=np.float64).reshape(q.shape)
        else:
            dq = (np.asarray(np.gradient(q, t, axis=0), dtype=np.float64) if len(t) > 1
                  else np.zeros_like(q))
        if self.ddq is not None:
            ddq = np.array(self.ddq, dtype=np.float64).reshape(q.shape)
        else:
            ddq = (np.asarray(np.gradient(dq, t, axis=0), dtype=np.float64) if len(t) > 1
                   else np.zeros_like(q))
        return t, q, dq, ddq


@dataclass(frozen=True)
class Solution:
    """A CoBRA solution.

    Attributes:
        task_id: The task it solves (the task's ``ID``).
        cost_function: CoBRA's cost descriptor, e.g. ``"cyc"``, ``"mechEnergy,qDist_0.5"``
            (see :mod:`acdm.tasks.costs`).
        assembly: The robot.
        base_pose: The robot base's pose in the world (4×4, m).
        trajectory: How it moves.
        cost: The cost the file states (``None``: not given).
        meta: The other keys (:data:`META_KEYS`: version, author, date, …) with their
            values as JSON text (default: :data:`DEFAULT_META`).
    """

    task_id: str
    cost_function: str
    assembly: Assembly
    base_pose: Matrix
    trajectory: Trajectory
    cost: float | None = None
    meta: tuple[tuple[str, str], ...] = field(default=DEFAULT_META)


# -- the file's structure ---------------------------------------------------------------

def _number(value: object) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(
            value):
        raise field_error(f"expected a finite number, got {quote(value)}")
    return float(value)


def _vector(value: object) -> tuple[float, ...]:
    if not isinstance(value, list | tuple):
        raise field_error("expected a list of numbers")
    return tuple(_number(v) for v in value)


def _id(value: object) -> str:
    if isinstance(value, bool) or not isinstance(value, str | int) or value == "":
        raise field_error(f"expected an ID (a string or an integer), got {quote(value)}")
    return str(value)


Num = Annotated[float, BeforeValidator(_number)]
Vector = Annotated[tuple[float, ...], BeforeValidator(_vector)]
Ident = Annotated[str, BeforeValidator(_id)]


class TrajectorySpec(StrictModel):
    """``trajectory``: ``t`` (a list, or one number: the sample time), ``q``, ``dq``,
    ``ddq``, ``goal2time``."""

    t: Vector | Num
    q: list[Vector]
    dq: list[Vector] | None = None
    ddq: list[Vector] | None = None
    goal2time: dict[str, Num] = Field(default_factory=dict)

    @model_validator(mode="after")
    def _shapes(self) -> TrajectorySpec:
        n = len(self.q)
        if n == 0:
            raise field_error("the trajectory needs at least one step in q")
        dof = len(self.q[0])
        if any(len(row) != dof for row in self.q):
            raise field_error(f"every row of q needs {dof} joint values")
        t = self.times()
        if len(t) != n:
            raise field_error(f"{len(t)} times but {n} rows of q")
        if any(b <= a for a, b in itertools.pairwise(t)):
            raise field_error("the times t must increase strictly")
        for key in ("dq", "ddq"):
            rows = getattr(self, key)
            if rows is not None and (len(rows) != n or any(len(r) != dof for r in rows)):
                raise field_error(f"{key} must have the shape of q ({n} × {dof})")
        for goal, at in self.goal2time.items():
            if not t[0] - 1e-9 <= at <= t[-1] + 1e-9:
                raise field_error(f"goal {quote(goal)} at t = {at} lies outside the trajectory "
                                  f"[{t[0]}, {t[-1]}]")
        return self

    def times(self) -> tuple[float, ...]:
        """The times, a sample time expanded to ``k · dt``."""
        if isinstance(self.t, tuple):
            return self.t
        return tuple(k * float(self.t) for k in range(len(self.q)))


class SolutionFileSpec(StrictModel):
    """A solution file (the 2022 schema's required keys, Timor's optional ones)."""

    taskID: Ident
    version: str
    costFunction: str
    moduleSet: Annotated[str, Field(min_length=1)]
    moduleOrder: Annotated[list[Ident], Field(min_length=1)]
    moduleConnection: list[tuple[int, Ident, int, Ident]] | None = None
    baseConnection: list[tuple[int, Ident, int]] | None = None
    basePose: Annotated[list[Pose], Field(min_length=1, max_length=1)]
    cost: Num
    date: str
    author: list[str]
    email: list[str]
    affiliation: list[str]
    computationTime: Num
    processorName: str
    publication: str = ""
    notes: str = ""
    tags: list[str] = Field(default_factory=list)
    trajectory: TrajectorySpec


def is_solution(data: object) -> bool:
    """Whether ``data`` looks like a CoBRA solution (``taskID``, ``moduleOrder`` and
    ``trajectory``)."""
    return isinstance(data, Mapping) and all(k in data for k in ("taskID", "moduleOrder",
                                                                 "trajectory"))


def read_solution(source: str | os.PathLike[str] | Mapping[str, Any]) -> Solution:
    """Read a CoBRA solution (a JSON file or its data).

    Raises:
        TaskFileError: Invalid content, with the key path and line (one base pose only:
            a solution with several bases is refused).
    """
    doc = load_document(source, error=TaskFileError)
    try:
        spec = SolutionFileSpec.model_validate(doc.data)
    except pydantic.ValidationError as exc:
        raise_validation_error(doc, exc, TaskFileError, model=SolutionFileSpec)
    from acdm.tasks.costs import parse_cost_function

    try:
        parse_cost_function(spec.costFunction)
    except TaskFileError as exc:
        line, column = doc.locate(("costFunction",))
        raise TaskFileError(exc.message, path=doc.path, key_path=("costFunction",),
                            line=line, column=column) from None
    tr = spec.trajectory
    trajectory = Trajectory(
        tr.times(), tuple(tr.q), None if tr.dq is None else tuple(tr.dq),
        None if tr.ddq is None else tuple(tr.ddq), tuple(tr.goal2time.items()))
    assembly = Assembly(
        spec.moduleSet, tuple(spec.moduleOrder),
        None if spec.moduleConnection is None else tuple(spec.moduleConnection),
        None if spec.baseConnection is None else tuple(spec.baseConnection))
    dumped = spec.model_dump()
    meta = tuple((k, json.dumps(dumped[k])) for k in META_KEYS)
    return Solution(spec.taskID, spec.costFunction, assembly, spec.basePose[0], trajectory,
                    spec.cost, meta)


def solution_data(solution: Solution) -> dict[str, Any]:
    """The solution as CoBRA JSON data (keys as Timor 1.1.1 writes them; defaults for
    the metadata a solver left out)."""
    meta: dict[str, Any] = {k: json.loads(v) for k, v in DEFAULT_META}
    if solution.cost is None:
        raise TaskFileError("a solution is written with its cost: judge it first "
                            "(acdm.tasks.judge) and give Solution(cost=verdict.cost)",
                            key_path=("cost",))
    meta.update({k: json.loads(v) for k, v in solution.meta})
    tr = solution.trajectory
    trajectory: dict[str, Any] = {"t": list(tr.t), "q": [list(r) for r in tr.q]}
    if tr.dq is not None:
        trajectory["dq"] = [list(r) for r in tr.dq]
    if tr.ddq is not None:
        trajectory["ddq"] = [list(r) for r in tr.ddq]
    if tr.goal2time:  # as Timor: no key when no goal has a time
        trajectory["goal2time"] = dict(tr.goal2time)
    a = solution.assembly
    data: dict[str, Any] = {"taskID": solution.task_id,
                            "cost": solution.cost,
                            "costFunction": solution.cost_function, **meta,
                            "moduleSet": a.module_set, "moduleOrder": list(a.module_order)}
    if a.module_connection is not None:
        data["moduleConnection"] = [list(c) for c in a.module_connection]
    if a.base_connection is not None:
        data["baseConnection"] = [list(c) for c in a.base_connection]
    data["basePose"] = [[list(r) for r in solution.base_pose]]
    data["trajectory"] = trajectory
    return data


def _compact(value: Any) -> str:
    """JSON of ``value`` with the trajectory's rows one per line."""
    if isinstance(value, dict) and "q" in value:
        parts = []
        for k, v in value.items():
            if isinstance(v, list) and v and isinstance(v[0], list):
                rows = ",\n  ".join(json.dumps(r, allow_nan=False) for r in v)
                parts.append(f" {json.dumps(k)}: [\n  {rows}]")
            else:
                parts.append(f" {json.dumps(k)}: {json.dumps(v, allow_nan=False)}")
        return "{\n" + ",\n".join(parts) + "}"
    return json.dumps(value, allow_nan=False)


def write_solution(solution: Solution, path: str | os.PathLike[str]) -> None:
    """Write ``solution`` as a CoBRA JSON file (see :func:`solution_data`): one key per
    line, each row of numbers on one line."""
    data = solution_data(solution)
    lines = [f"{json.dumps(k)}: {_compact(v)}" for k, v in data.items()]
    text = "{\n" + ",\n".join(lines) + "\n}"
    with open(path, "w", encoding="utf-8") as f:
        f.write(text + "\n")
