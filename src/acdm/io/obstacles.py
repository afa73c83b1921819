"""Obstacles in files: the ``obstacles:`` list of a robot file, or of an obstacle (or
task) file of its own.

::

    units: {length: mm, angle: rad}     # of this file (a robot file's own units)
    obstacles:
      - {name: table, shape: box, size: [800, 800, 20], pose: {xyz: [600, 0, -10]}}
      - {name: post, shape: cylinder, radius: 50, length: 1000, pose: {xyz: [-500, 0, 500]}}
      - {name: lamp, shape: sphere, radius: 100, pose: {xyz: [0, 700, 1200]}}
      - {name: fixture, shape: mesh, file: meshes/fixture.stl, scale: 1,
         pose: {xyz: [400, 300, 0], rpy: [0, 0, pi/2]}}

Poses are in the robot's base frame (the frame ``fkine`` reports in), lengths in the
file's length unit; a box's ``size`` is its full sizes and it is centred on its pose,
a cylinder lies along its pose's z axis, centred. A mesh file is relative to the
file's folder and must be inside it; ``scale`` turns its numbers into the length
unit. In an obstacle file of its own, keys other than ``units`` and ``obstacles`` are
ignored, so a task file can hold the obstacles of its cell.

>>> obstacles = load_obstacles({"obstacles": [{"shape": "sphere", "radius": 100,
...                                            "pose": {"xyz": [0, 0, 500]}}]})
>>> obstacles[0].name, obstacles[0].shape.dims, obstacles[0].length_unit
('obstacle1', (100.0,), 'mm')
"""

from __future__ import annotations

import os
from collections.abc import Callable, Mapping, Sequence
from fractions import Fraction
from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, StrictFloat, StrictInt, StrictStr
from pydantic import ValidationError as PydanticValidationError

from acdm.catalog.meshes import mesh_path
from acdm.catalog.parts import Shape, as_matrix4
from acdm.catalog.types import Pose
from acdm.description.obstacles import Obstacle
from acdm.documents.validation import raise_validation_error
from acdm.documents.yamlsource import Document, load_document
from acdm.errors import CatalogError, FileError, ParseError, RobotFileError, quote
from acdm.exact import Real, input_problem, parse_input

__all__ = ["ObstacleSpec", "load_obstacles", "read_obstacles"]

Number = StrictInt | StrictFloat | StrictStr
Triple = Annotated[list[Number], Field(min_length=3, max_length=3)]
KeyPath = tuple[str | int, ...]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


def _zeros() -> list[Number]:
    return [0, 0, 0]


class _PoseSpec(_Strict):
    xyz: Triple = Field(default_factory=_zeros)
    rpy: Triple = Field(default_factory=_zeros)


class ObstacleSpec(_Strict):
    """One obstacle; which size keys it needs depends on ``shape``."""

    name: StrictStr | None = None
    shape: Literal["box", "cylinder", "sphere", "mesh"]
    size: Triple | None = None
    radius: Number | None = None
    length: Number | None = None
    file: StrictStr | None = None
    scale: Number | Triple = 1
    pose: _PoseSpec = Field(default_factory=_PoseSpec)


_NEEDS = {"box": ("size",), "cylinder": ("radius", "length"), "sphere": ("radius",),
          "mesh": ("file",)}

Real_ = Callable[[Number, KeyPath, bool], Real]


def read_obstacles(specs: Sequence[ObstacleSpec], *, real: Real_,
                   fail: Callable[[str, KeyPath], FileError], folder: Path, unit: str,
                   key: KeyPath = ("obstacles",)) -> tuple[Obstacle, ...]:
    """Validated obstacle specs → obstacles in ``unit`` (the file's length unit).

    Args:
        specs: The specs.
        real: Reads a number (``(value, key path, is_angle) -> Real``) as the file does.
        fail: Makes the located error for a message and key path.
        folder: Where mesh files are (and the only place read from).
        unit: The file's length unit.
        key: Key path of the list.
    """
    out = []
    for k, spec in enumerate(specs):
        at = (*key, k)
        for needed in _NEEDS[spec.shape]:
            if getattr(spec, needed) is None:
                raise fail(f"a {spec.shape} obstacle needs '{needed}'", (*at, needed))
        for other in ("size", "radius", "length", "file"):
            if other not in _NEEDS[spec.shape] and getattr(spec, other) is not None:
                raise fail(f"a {spec.shape} obstacle has no '{other}' (it takes "
                           f"{', '.join(_NEEDS[spec.shape])})", (*at, other))

        def positive(value: Number, where: KeyPath) -> float:
            number = float(real(value, where, False))
            if not number > 0:
                raise fail(f"must be a positive length, got {quote(value)}", where)
            return number

        xyz = [real(v, (*at, "pose", "xyz", i), False) for i, v in enumerate(spec.pose.xyz)]
        rpy = [real(v, (*at, "pose", "rpy", i), True) for i, v in enumerate(spec.pose.rpy)]
        pose = as_matrix4(Pose((xyz[0], xyz[1], xyz[2]), (rpy[0], rpy[1], rpy[2])).as_matrix())
        mesh = None
        if spec.shape == "box":
            assert spec.size is not None
            dims: tuple[float, ...] = tuple(positive(v, (*at, "size", i))
                                            for i, v in enumerate(spec.size))
        elif spec.shape == "cylinder":
            assert spec.radius is not None and spec.length is not None
            dims = (positive(spec.radius, (*at, "radius")), positive(spec.length, (*at, "length")))
        elif spec.shape == "sphere":
            assert spec.radius is not None
            dims = (positive(spec.radius, (*at, "radius")),)
        else:
            assert spec.file is not None
            try:
                mesh = mesh_path(folder, spec.file, (*at, "file"))
            except CatalogError as exc:
                raise fail(exc.message, (*at, "file")) from None
            scale = spec.scale if isinstance(spec.scale, list) else [spec.scale] * 3
            dims = tuple(positive(v, (*at, "scale")) for v in scale)
        name = spec.name or f"obstacle{k + 1}"
        out.append(Obstacle(name, Shape(spec.shape, dims, pose, mesh=mesh), unit))
    names = [o.name for o in out]
    for k, name in enumerate(names):
        if name in names[:k]:
            raise fail(f"two obstacles are called {quote(name)}", (*key, k, "name"))
    return tuple(out)


class _Units(_Strict):
    length: Literal["mm", "cm", "m"] = "mm"
    angle: Literal["rad", "deg"] = "rad"


class _FileSpec(BaseModel):
    model_config = ConfigDict(extra="ignore", frozen=True)

    units: _Units = Field(default_factory=_Units)
    obstacles: list[ObstacleSpec]


def load_obstacles(source: str | os.PathLike[str] | Mapping[str, Any], *,
                   unit: str | None = None) -> tuple[Obstacle, ...]:
    """The obstacles of a file (or mapping) with an ``obstacles:`` list, in ``unit``
    (default: the file's own length unit).

    Raises:
        RobotFileError: With the key path and line of the problem.
    """
    doc = load_document(source, error=RobotFileError)
    try:
        spec = _FileSpec.model_validate(doc.data)
    except PydanticValidationError as exc:
        raise_validation_error(doc, exc, RobotFileError)
    folder = (Path(doc.path).resolve().parent if doc.path not in ("<mapping>", "<string>")
              else Path.cwd())
    fail = located(doc)
    deg = spec.units.angle == "deg"

    def real(value: Number, where: KeyPath, angle: bool) -> Real:
        return read_number(value, where, angle, deg, fail)

    out = read_obstacles(spec.obstacles, real=real, fail=fail, folder=folder,
                         unit=spec.units.length)
    return out if unit is None else tuple(o.in_length_unit(unit) for o in out)


def located(doc: Document) -> Callable[[str, KeyPath], FileError]:
    """A function making :class:`RobotFileError` located in ``doc``."""
    def fail(message: str, key_path: KeyPath) -> FileError:
        line, column = doc.locate(key_path)
        return RobotFileError(message, path=doc.path, key_path=key_path, line=line,
                              column=column)
    return fail


def read_number(value: Number, where: KeyPath, angle: bool, degrees: bool,
                fail: Callable[[str, KeyPath], FileError]) -> Real:
    """A number of a file, exactly (``pi/2``, ``90 deg``), never evaluated as code; a bare
    angle is in degrees when ``degrees``."""
    try:
        if isinstance(value, str):
            text = value.strip()
            result = parse_input(text, angle=angle)
            explicit = angle and text.endswith(("deg", "°", "rad"))
        else:
            problem = input_problem(value)
            if problem is not None:
                raise ValueError(problem)
            result, explicit = Real.of(value), False
    except (ParseError, ValueError) as exc:
        what = "an angle such as 0, pi/2 or 90 deg" if angle else "a number"
        detail = exc.message if isinstance(exc, ParseError) else str(exc)
        raise fail(f"{detail}; expected {what}", where) from None
    if angle and degrees and not explicit and not result.pi:
        result = result * Real(pi=Fraction(1, 180))
    return result
