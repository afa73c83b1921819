"""The schema of a CoBRA / Timor module database (``modules.json``), validated with
pydantic.

The format (https://cobra.cps.cit.tum.de, as read by Timor's ``ModulesDB``)::

    {"modules": [
      {"header": {"ID": "21", "name": "PB21", ...},          # more header keys kept
       "bodies": [
         {"ID": "21_body_1", "mass": 0.0, "r_com": [x, y, z],
          "inertia": [[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]],
          "connectors": [{"ID": "21_proximal_connector", "pose": T, "gender": "f",
                          "type": "schunk", "size": [1]}],
          "visual": [G, ...], "collision": [G, ...]}],     # a list or one geometry
       "joints": [
         {"ID": "21_joint_1", "parent": "21_body_1", "child": "21_body_2",
          "type": "revolute", "passive": false, "poseParent": T, "poseChild": T,
          "limits": {"positionLower": -2.97, "positionUpper": 2.97,
                     "peakTorque": 75.5, "velocity": 1.26, "acceleration": 2.6},
          "gearRatio": 160, "motorInertia": 5.2e-05,
          "frictionCoulomb": 7.14, "frictionViscous": 15.68}]}]}

``T`` is a 4×4 homogeneous transform (rows) of a rigid motion: its rotation part
orthonormal with determinant +1 and its last row ``0 0 0 1``, each to within
:data:`RIGID_TOLERANCE` (the invariants of CoBRA's pose schema, with the tolerance of
Timor's ``assert_is_homogeneous_transformation``); a scaled,
mirrored or sheared matrix is refused, never turned into some rotation. A connector
must give its ``pose``; a joint's ``poseParent`` / ``poseChild`` and a geometry's
``pose`` default to the identity (CoBRA's schema default, as Timor reads them). SI
units (m, kg, kg·m², rad, N·m); numbers up to 1e30 in magnitude.
A geometry ``G`` is ``{"type": "box" | "cylinder" | "sphere" | "mesh" | "empty",
"parameters": {...}, "pose": T}`` with ``x, y, z`` (box sizes), ``r, z`` (cylinder
radius and length), ``r`` (sphere) or ``file, scale`` (mesh, relative to the
database's folder). ``poseParent`` is the joint frame in the parent body's frame,
``poseChild`` the child body's frame in the joint frame; the joint turns about (or
slides along) its frame's z axis. Infinite limits (``Infinity``) mean "unlimited".
"""

from __future__ import annotations

import math
from typing import Annotated, Any, Literal

import numpy as np
from pydantic import BeforeValidator, ConfigDict, Field, field_validator

from acdm.catalog.fields import StrictModel, field_error
from acdm.errors import quote
from acdm.exact.bounds import input_problem

__all__ = ["INFINITE_KEYS", "RIGID_TOLERANCE", "BodySpec", "CobraFileSpec", "ConnectorSpec",
           "GeometrySpec", "JointSpec", "ModuleSpec"]

#: Keys whose value may be ``Infinity`` (unlimited); everywhere else numbers are finite.
INFINITE_KEYS = frozenset({"positionLower", "positionUpper", "peakTorque", "velocity",
                           "acceleration"})


#: How far a pose may be from a rigid transform: every entry of ``R·Rᵀ − I``, the
#: determinant's distance from 1 and the last row's from ``0 0 0 1`` at most this
#: (Timor's tolerance; rotations written with 16 digits are within 1e-15).
RIGID_TOLERANCE = 1e-9


def _finite(value: object) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise field_error(f"expected a number, got {quote(value)}")
    if isinstance(value, float) and not math.isfinite(value):
        raise field_error(f"expected a finite number, got {quote(value)}")
    problem = input_problem(value)  # exact for integers: no float overflow
    if problem is not None:
        raise field_error(f"expected a number, {problem}")
    return float(value)


def _number(value: object) -> float:
    """A finite number, or ``Infinity`` / ``-Infinity`` (unlimited)."""
    if isinstance(value, float) and math.isinf(value):
        return value
    return _finite(value)


def _matrix(rows: int, cols: int) -> Any:
    def read(value: object) -> tuple[tuple[float, ...], ...]:
        if not isinstance(value, list | tuple) or len(value) != rows or not all(
                isinstance(r, list | tuple) and len(r) == cols for r in value):
            raise field_error(f"expected a {rows}×{cols} matrix (a list of {rows} rows of "
                              f"{cols} numbers)")
        return tuple(tuple(_finite(v) for v in row) for row in value)
    return read


def _shown(values: np.ndarray) -> str:
    return " ".join(f"{v:.6g}" for v in values)


def _rigid(value: object) -> tuple[tuple[float, ...], ...]:
    """A 4×4 matrix that is a rigid transform (:data:`RIGID_TOLERANCE`), else an error
    that says what it is instead (scaled, mirrored, not orthonormal, bad last row)."""
    rows: tuple[tuple[float, ...], ...] = _matrix(4, 4)(value)
    T = np.array(rows, dtype=np.float64)
    R, tol = T[:3, :3], RIGID_TOLERANCE
    if np.abs(T[3] - (0.0, 0.0, 0.0, 1.0)).max() > tol:
        raise field_error(f"not a rigid transform: the last row must be 0 0 0 1, got "
                          f"{_shown(T[3])}")
    det = float(np.linalg.det(R))
    off = float(np.abs(R @ R.T - np.eye(3)).max())
    if off <= tol and abs(det - 1.0) <= tol:
        return rows
    scale = abs(det) ** (1 / 3)
    scaled = scale > 0 and float(np.abs(R @ R.T / scale**2 - np.eye(3)).max()) <= tol
    if det < 0:
        what = (f"a mirror image (determinant {det:.6g}): a rotation has determinant +1"
                + (f" (and it is scaled by {scale:.6g})" if abs(scale - 1) > tol else ""))
    elif scaled:
        what = f"a rotation scaled by {scale:.6g} (determinant {det:.6g})"
    else:
        what = (f"not orthonormal (R·Rᵀ differs from the identity by up to {off:.3g}, "
                f"determinant {det:.6g})")
        if off <= 1e-4:  # e.g. cos 45° written 0.7071
            what += ", as if its entries were rounded: write them with 12 or more digits"
    raise field_error(f"not a rigid transform: its rotation part (the upper-left 3×3) is "
                      f"{what}; allowed: an orthonormal rotation with determinant +1, to "
                      f"within {tol:g}")


def _vector(n: int) -> Any:
    def read(value: object) -> tuple[float, ...]:
        if not isinstance(value, list | tuple) or len(value) != n:
            raise field_error(f"expected {n} numbers")
        return tuple(_finite(v) for v in value)
    return read


def _text(value: object) -> str:
    if isinstance(value, bool) or not isinstance(value, str | int):
        raise field_error(f"expected a text or an integer ID, got {quote(value)}")
    text = str(value)
    if not text.strip():
        raise field_error("an ID or name may not be empty")
    return text


def _as_list(value: object) -> object:
    return [value] if isinstance(value, dict) else value


Finite = Annotated[float, BeforeValidator(_finite)]
Number = Annotated[float, BeforeValidator(_number)]
Text = Annotated[str, BeforeValidator(_text)]
RigidPose = Annotated[tuple[tuple[float, ...], ...], BeforeValidator(_rigid)]
Matrix3 = Annotated[tuple[tuple[float, ...], ...], BeforeValidator(_matrix(3, 3))]
Vector3 = Annotated[tuple[float, ...], BeforeValidator(_vector(3))]
_IDENTITY = ((1.0, 0.0, 0.0, 0.0), (0.0, 1.0, 0.0, 0.0), (0.0, 0.0, 1.0, 0.0),
             (0.0, 0.0, 0.0, 1.0))


class _Positive(StrictModel):
    @field_validator("*", mode="after")
    @classmethod
    def _positive(cls, value: object) -> object:
        if isinstance(value, float) and not value > 0:
            raise field_error(f"must be a positive length (m), got {quote(value)}")
        return value


class BoxParameters(_Positive):
    """``x, y, z``: full sizes (m)."""

    x: Finite
    y: Finite
    z: Finite


class CylinderParameters(_Positive):
    """``r``: radius, ``z``: length (m); centred on its frame, axis along z."""

    r: Finite
    z: Finite


class SphereParameters(_Positive):
    """``r``: radius (m)."""

    r: Finite


class MeshParameters(StrictModel):
    """``file``: relative to the database folder; ``scale``: one number or three."""

    file: Annotated[str, Field(min_length=1, strict=True)]
    scale: Finite | Vector3 = 1.0

    @field_validator("scale")
    @classmethod
    def _positive_scale(cls, value: float | tuple[float, ...]) -> float | tuple[float, ...]:
        values = value if isinstance(value, tuple) else (value,)
        if not all(v > 0 for v in values):
            raise field_error(f"mesh scale must be positive, got {quote(value)}")
        return value


class GeometrySpec(StrictModel):
    """One visual or collision geometry."""

    type: Literal["box", "cylinder", "sphere", "mesh", "empty"]
    parameters: dict[str, Any] = Field(default_factory=dict)
    pose: RigidPose = _IDENTITY


class ConnectorSpec(StrictModel):
    """A connector: where another module's connector can be joined."""

    ID: Text
    pose: RigidPose  # required: Timor reads a missing pose as NaN; the identity is a guess
    gender: Literal["f", "m", "h", "female", "male", "hermaphroditic"] = "h"
    type: Annotated[str, Field(strict=True)] = ""
    size: Finite | list[Finite] | None = None


class BodySpec(StrictModel):
    """A rigid body of a module."""

    ID: Text
    mass: Finite
    r_com: Vector3
    inertia: Matrix3
    connectors: Annotated[list[ConnectorSpec], BeforeValidator(_as_list)] = Field(
        default_factory=list)
    visual: Annotated[list[GeometrySpec], BeforeValidator(_as_list)] = Field(
        default_factory=list)
    collision: Annotated[list[GeometrySpec], BeforeValidator(_as_list)] = Field(
        default_factory=list)

    @field_validator("mass")
    @classmethod
    def _mass(cls, value: float) -> float:
        if value < 0:
            raise field_error(f"mass must be >= 0 kg, got {quote(value)}")
        return value


class LimitsSpec(StrictModel):
    """Joint limits (rad or m, N·m or N, rad/s or m/s, rad/s² or m/s²)."""

    positionLower: Number = -math.inf
    positionUpper: Number = math.inf
    peakTorque: Number = math.inf
    velocity: Number = math.inf
    acceleration: Number = math.inf


class JointSpec(StrictModel):
    """A joint between two bodies of a module."""

    ID: Text
    parent: Text
    child: Text
    type: Literal["revolute", "continuous", "prismatic", "fixed"]
    passive: bool = False
    poseParent: RigidPose = _IDENTITY
    poseChild: RigidPose = _IDENTITY
    limits: LimitsSpec = Field(default_factory=LimitsSpec)
    gearRatio: Finite = 1.0
    motorInertia: Finite = 0.0
    frictionCoulomb: Finite = 0.0
    frictionViscous: Finite = 0.0

    @field_validator("passive")
    @classmethod
    def _active(cls, value: bool) -> bool:
        if value:
            raise field_error("passive joints are not supported (as in Timor); every joint "
                              "of a module is actuated")
        return value

    @field_validator("gearRatio")
    @classmethod
    def _ratio(cls, value: float) -> float:
        if value <= 0:
            raise field_error(f"gear ratio must be positive, got {quote(value)}")
        return value

    @field_validator("motorInertia", "frictionCoulomb", "frictionViscous")
    @classmethod
    def _non_negative(cls, value: float) -> float:
        if value < 0:
            raise field_error(f"must be >= 0, got {quote(value)}")
        return value


class HeaderSpec(StrictModel):
    """``ID`` and ``name``; further keys (date, author, cost, ...) are kept as notes."""

    model_config = ConfigDict(extra="allow", frozen=True)

    ID: Text
    name: Text

    @field_validator("name")
    @classmethod
    def _usable_name(cls, value: str) -> str:
        # The name is the module type's: robot files, inventories and lookups write it
        # (spaces inside are fine, "Revolute Joint"); YAML would strip outer spaces.
        if value != value.strip() or not value.isprintable():
            raise field_error(f"a module name may not begin or end with spaces or hold "
                              f"control characters (a robot file could not name it), got "
                              f"{value!r}")
        return value


class ModuleSpec(StrictModel):
    """One module."""

    header: HeaderSpec
    bodies: list[BodySpec] = Field(min_length=1)
    joints: list[JointSpec] = Field(default_factory=list)


class CobraFileSpec(StrictModel):
    """A whole module database; top-level keys besides ``modules`` and
    ``ignore_collisions`` are kept as notes.

    ``ignore_collisions`` (not in the 2022 schema; Timor reads it from the top level of
    ``modules.json``, default ``via_joint``) says which pairs of bodies are never checked
    for collisions (:mod:`acdm.collision.pairs`).
    """

    model_config = ConfigDict(extra="allow", frozen=True)

    modules: list[ModuleSpec] = Field(min_length=1)
    ignore_collisions: Literal["rigid", "via_joint", "rigid_via_joint"] = "via_joint"
