"""The structure of a CoBRA task file (the 2022 ``TaskSchema.json`` as Timor 1.1.1 reads
it), validated with pydantic.

::

    {"header": {"ID": "simple/PTP_1", "version": "2022", "taskName": "PTP_1",
                "author": [...], "affiliation": [...], "email": [...], "date": "2022-01-25",
                "tags": [...], "timeStepSize": 0.01, "gravity": [0, 0, -9.81]},
     "obstacles": [{"ID": "1001", "name": "...", "collision": [G, ...], "visual": [G, ...]}],
     "constraints": [{"type": "joint", "parts": ["q", "dq", "tau"]}, ...],
     "goals": [{"ID": "1", "type": "at", "goalPose": P, "constraints": [...]}, ...]}

``G`` is a geometry (``type`` box/cylinder/sphere/mesh, ``parameters``, ``pose``), ``P``
a pose with tolerance (``nominal`` 4×4, ``toleranceProjection``, ``tolerance``,
optionally ``toleranceFrame``). The header's ID is Timor's string ``ID`` or the 2022
schema's integer ``taskID``. Types acdm cannot honour are refused before validation by
:mod:`acdm.tasks.reader`, with the key path and what is supported.
"""

from __future__ import annotations

import math
from typing import Annotated, Any, Literal

from pydantic import BeforeValidator, Field, field_validator, model_validator

from acdm.catalog.cobra_schema import Finite, GeometrySpec, Text
from acdm.catalog.fields import StrictModel, field_error
from acdm.errors import quote

__all__ = ["ConstraintSpec", "GoalSpec", "HeaderSpec", "ObstacleSpec", "Pose",
           "TaskFileSpec", "TolerancedPoseSpec", "rigid_problem"]


def rigid_problem(T: tuple[tuple[float, ...], ...]) -> str | None:
    """What makes the 4×4 rows ``T`` no rigid transform (``None`` if it is one): the last
    row must be ``0 0 0 1`` and the rotation orthonormal with determinant +1 (to 1e-6)."""
    if tuple(T[3]) != (0.0, 0.0, 0.0, 1.0):
        return f"the last row must be [0, 0, 0, 1], got {list(T[3])}"
    R = [row[:3] for row in T[:3]]
    for i in range(3):
        for j in range(3):
            dot = sum(R[k][i] * R[k][j] for k in range(3))
            if abs(dot - (1.0 if i == j else 0.0)) > 1e-6:
                return "the rotation part (first 3×3) is not orthonormal"
    det = (R[0][0] * (R[1][1] * R[2][2] - R[1][2] * R[2][1])
           - R[0][1] * (R[1][0] * R[2][2] - R[1][2] * R[2][0])
           + R[0][2] * (R[1][0] * R[2][1] - R[1][1] * R[2][0]))
    if det < 0:
        return "the rotation part (first 3×3) is a reflection (determinant −1)"
    return None


def _pose(value: object) -> tuple[tuple[float, ...], ...]:
    if not isinstance(value, list | tuple) or len(value) != 4 or not all(
            isinstance(r, list | tuple) and len(r) == 4 for r in value):
        raise field_error("expected a pose: a 4×4 matrix (a list of 4 rows of 4 numbers)")
    rows = []
    for row in value:
        numbers = tuple(_number(v) for v in row)
        if not all(math.isfinite(v) for v in numbers):
            raise field_error("a pose's entries must be finite numbers")
        rows.append(numbers)
    T = tuple(rows)
    problem = rigid_problem(T)
    if problem is not None:
        raise field_error(f"not a homogeneous transform: {problem}")
    return T


#: A 4×4 homogeneous transform (rows; metres).
Pose = Annotated[tuple[tuple[float, ...], ...], BeforeValidator(_pose)]


def _interval(value: object) -> tuple[float, float]:
    if not isinstance(value, list | tuple) or len(value) != 2:
        raise field_error("a tolerance is [lower, upper]")
    lo, hi = (_number(v) for v in value)
    if lo > hi:
        raise field_error(f"lower bound {lo} is above the upper bound {hi}")
    return lo, hi


def _number(value: object) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or math.isnan(value):
        raise field_error(f"expected a number, got {quote(value)}")
    return float(value)


Interval = Annotated[tuple[float, float], BeforeValidator(_interval)]


class TolerancedPoseSpec(StrictModel):
    """``poseWithTolerance``."""

    nominal: Pose
    nominalParent: Literal["world"] = "world"
    toleranceProjection: list[Text] = Field(default_factory=list)
    tolerance: list[Interval] = Field(default_factory=list)
    toleranceFrame: list[Literal["nominal", "world"]] | None = None

    @model_validator(mode="after")
    def _lengths(self) -> TolerancedPoseSpec:
        n = len(self.toleranceProjection)
        if len(self.tolerance) != n:
            raise field_error(f"{n} toleranceProjection entries but {len(self.tolerance)} "
                              "tolerance intervals; give one [lower, upper] per projection")
        if self.toleranceFrame is not None and len(self.toleranceFrame) != n:
            raise field_error(f"{n} toleranceProjection entries but "
                              f"{len(self.toleranceFrame)} toleranceFrame entries")
        return self


class HeaderSpec(StrictModel):
    """The task header (the 2022 schema's required keys; ``ID`` or ``taskID``)."""

    ID: Text | None = None
    taskID: Annotated[int, Field(gt=0, strict=True)] | None = None
    version: str
    taskName: str
    author: Annotated[list[str], Field(min_length=1)]
    affiliation: Annotated[list[str], Field(min_length=1)]
    email: Annotated[list[str], Field(min_length=1)]
    tags: list[str] = Field(default_factory=list)
    date: str
    timeStepSize: Annotated[float, Field(gt=0, allow_inf_nan=False)] = 0.01
    gravity: Annotated[tuple[Finite, Finite, Finite], Field()] = (0.0, 0.0, -9.81)

    @model_validator(mode="after")
    def _an_id(self) -> HeaderSpec:
        if self.ID is None and self.taskID is None:
            raise field_error("the header needs the task's 'ID' (Timor) or 'taskID' (2022 "
                              "schema)")
        return self


class ObstacleSpec(StrictModel):
    """An obstacle."""

    ID: Text
    name: str = ""
    collision: Annotated[list[GeometrySpec], Field(min_length=1)]
    visual: list[GeometrySpec] = Field(default_factory=list)
    pose: Pose | None = None
    acknowledgement: str | None = None

    @field_validator("collision", "visual", mode="before")
    @classmethod
    def _as_list(cls, value: object) -> object:
        return [value] if isinstance(value, dict) else value


class JointSpec(StrictModel):
    """``{"type": "joint", "parts": [...]}``."""

    type: Literal["joint"]
    parts: Annotated[list[Literal["q", "dq", "ddq", "tau"]], Field(min_length=1)]


class FlagSpec(StrictModel):
    """A constraint without parameters."""

    type: Literal["selfCollisionFree", "collisionFree", "allGoalsFulfilled",
                  "validAssembly"]


class OrderSpec(StrictModel):
    """``allGoalsFulfilledInOrder``."""

    type: Literal["allGoalsFulfilledInOrder"]
    order: list[Text]


class BaseSpec(StrictModel):
    """``basePlacement``."""

    type: Literal["basePlacement"]
    pose: TolerancedPoseSpec


class EndEffectorSpec(StrictModel):
    """``endEffector``: pose and/or speed limits (m/s, rad/s)."""

    type: Literal["endEffector"]
    pose: TolerancedPoseSpec | None = None
    v_min: Annotated[float, Field(ge=0)] | None = None
    v_max: Annotated[float, Field(ge=0)] | None = None
    o_min: Annotated[float, Field(ge=0)] | None = None
    o_max: Annotated[float, Field(ge=0)] | None = None

    @model_validator(mode="after")
    def _something(self) -> EndEffectorSpec:
        if all(v is None for v in (self.pose, self.v_min, self.v_max, self.o_min,
                                   self.o_max)):
            raise field_error("an endEffector constraint needs one of pose, v_min, v_max, "
                              "o_min, o_max")
        return self


ConstraintSpec = Annotated[JointSpec | FlagSpec | OrderSpec | BaseSpec | EndEffectorSpec,
                           Field(discriminator="type")]


class _GoalBase(StrictModel):
    ID: Text
    constraints: list[ConstraintSpec] = Field(default_factory=list)


class PoseGoalSpec(_GoalBase):
    """``at`` and ``reach``."""

    type: Literal["at", "reach"]
    goalPose: TolerancedPoseSpec


class ReturnToSpec(_GoalBase):
    """``returnTo``."""

    type: Literal["returnTo"]
    returnToGoal: Text | None = None


class PauseSpec(_GoalBase):
    """``pause``: ``duration`` in s."""

    type: Literal["pause"]
    duration: Annotated[float, Field(gt=0, allow_inf_nan=False)]


class PathSpec(StrictModel):
    """A follow goal's ``trajectory``: poses, optionally their times (s)."""

    pose: Annotated[list[TolerancedPoseSpec], Field(min_length=1)]
    t: list[Annotated[float, Field(ge=0, allow_inf_nan=False)]] | None = None

    @model_validator(mode="after")
    def _times(self) -> PathSpec:
        if self.t is not None:
            if len(self.t) != len(self.pose):
                raise field_error(f"{len(self.pose)} poses but {len(self.t)} times")
            if any(b <= a for a, b in zip(self.t, self.t[1:], strict=False)):
                raise field_error("the times must increase strictly")
        return self


class FollowSpec(_GoalBase):
    """``follow``."""

    type: Literal["follow"]
    trajectory: PathSpec


GoalSpec = Annotated[PoseGoalSpec | ReturnToSpec | PauseSpec | FollowSpec,
                     Field(discriminator="type")]


class TaskFileSpec(StrictModel):
    """A whole task file."""

    header: HeaderSpec
    frames: Annotated[list[Any], Field(max_length=0)] | Annotated[
        dict[str, Any], Field(max_length=0)] = Field(default_factory=list)  # Timor writes {}
    obstacles: list[ObstacleSpec] = Field(default_factory=list)
    objects: list[Any] = Field(default_factory=list, max_length=0)
    constraints: list[ConstraintSpec] = Field(default_factory=list)
    goals: list[GoalSpec]
