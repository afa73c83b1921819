"""The schema of a design-search task file (pydantic, strict): the keys and their
checks, as the file format of :mod:`acdm.design.task` describes them. Lengths are in the
file's ``units.length``, angles in ``units.angle``; :func:`acdm.design.task.load_task`
reads a file against it and converts.
"""

from __future__ import annotations

from typing import Any, Literal

from pydantic import Field, StrictBool, StrictFloat, StrictInt, StrictStr

from acdm.design._files import Number, Strict

__all__ = ["Objective"]

Triple = list[Number]
Objective = Literal["modules", "dof", "mass", "manipulability", "torque_margin", "changes",
                    "cycle_time", "energy"]


def _zeros() -> list[Number]:
    return [0, 0, 0]


def _default_objectives() -> list[Objective]:
    return ["modules", "mass", "manipulability", "torque_margin"]


class _Tolerance(Strict):
    position: StrictInt | StrictFloat | None = Field(default=None, gt=0)
    rotation: Number | None = None


class _TargetSpec(Strict):
    xyz: Triple = Field(min_length=3, max_length=3)
    rpy: Triple | None = Field(default=None, min_length=3, max_length=3)
    tolerance: _Tolerance | None = None
    name: StrictStr | None = None


class _PathSpec(Strict):
    name: StrictStr | None = None
    through: list[StrictStr] = Field(min_length=2)
    duration: StrictInt | StrictFloat | None = Field(default=None, gt=0)
    cartesian: bool = False


class _Payload(Strict):
    mass: StrictInt | StrictFloat = Field(ge=0)
    com: Triple = Field(default_factory=_zeros, min_length=3, max_length=3)


class _Box(Strict):
    min: Triple = Field(min_length=3, max_length=3)
    max: Triple = Field(min_length=3, max_length=3)


class _IK(Strict):
    restarts: StrictInt = Field(default=10, ge=0, le=1000)
    seed: StrictInt = Field(default=0, ge=0)
    max_iterations: StrictInt = Field(default=100, ge=1, le=10_000)
    attempts: StrictInt = Field(default=3, ge=1, le=100)
    every_solution: StrictBool = True


class _Units(Strict):
    length: Literal["mm", "cm", "m"] = "mm"
    angle: Literal["rad", "deg"] = "rad"


class _TaskSpec(Strict):
    name: StrictStr = "task"
    description: StrictStr = ""
    units: _Units = Field(default_factory=_Units)
    targets: list[_TargetSpec] = Field(min_length=1)
    tolerance: _Tolerance = Field(default_factory=_Tolerance)
    payload: _Payload | None = None
    torque_margin: StrictInt | StrictFloat = Field(default=0.0, ge=0, lt=1)
    workspace: _Box | None = None
    objectives: list[Objective] = Field(default_factory=_default_objectives, min_length=1)
    ik: _IK = Field(default_factory=_IK)
    gravity: Triple | None = Field(default=None, min_length=3, max_length=3)
    current: StrictStr | None = None
    collision_free: bool = False
    obstacles: list[Any] | None = None
    paths: list[_PathSpec] | None = None
