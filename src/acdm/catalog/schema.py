"""The schema of catalog files (YAML or JSON), validated with pydantic.

A catalog file::

    units: {length: mm}              # optional; mm, cm or m (default mm)
    modules:
      Type4:
        kind: R                      # R, D or L
        envelope: [180, 180, 360]    # x, y, z sizes (length unit), all > 0
        layout: box                  # the standard five surfaces (docs/surfaces.md), and/or
        surfaces:                    # explicit ones (these override box codes / add new ones)
          6: {xyz: [0, 0, 180], rpy: [0, pi/2, 0]}
        default_surface: 1           # optional, default 1
        joint:                       # R and D only (a link has none)
          axis: [0, 0, 1]            # optional, default [0, 0, 1]; normalised if not unit
          point: [0, 0, 0]           # optional, default the origin (length unit)
          range: [-pi, pi]           # R: angles (rad, or with deg/°/rad); D: lengths
          max_speed: 30 rpm          # R: rpm, rad/s, deg/s, bare = rad/s
                                     # D: mm/s, cm/s, m/s, bare = length unit per s
          rated_torque: 900          # R: N·m  (D: rated_force, peak_force in N)
          peak_torque: 2000
        mass: 18.0                   # kg
        # Kinematics only: kind and geometry (envelope, layout/surfaces) are all a type
        # needs. Left out: the joint (axis z through the origin), its range ([-pi, pi];
        # D: [0, the envelope's z size]), speed, torques or forces and the mass are
        # unknown, and the analyses that need them say so (as for CoBRA modules).
        com: [0, 0, 180]             # optional (length unit); default the geometric centre
        inertia: [ixx, iyy, izz, ixy, ixz, iyz]   # optional, kg·m² about the COM;
                                     # default a uniform solid box of the envelope
        reduction_ratios: [160, 120] # optional
        voltage: 48                  # optional, V DC
        interfaces: [RS232, CANopen] # optional
        repeatability: 0.002 deg     # optional angle (bare number = rad)
        description: "..."           # optional
        source: "..."                # optional: where the numbers come from
        geometry: [...]              # optional visual/collision shapes (default: boxes
                                     # of the envelope), see acdm.catalog.geometry_schema
"""

from __future__ import annotations

from fractions import Fraction
from typing import Annotated, Literal

import numpy as np
from pydantic import Field, ValidationInfo, field_validator, model_validator

from acdm.catalog.fields import (
    AngleField,
    AngleRangeField,
    ExactVec3,
    FiniteFloat,
    LengthRangeField,
    LengthVec3,
    LinearSpeedField,
    NameField,
    PoseSpec,
    PositiveFloat,
    PositiveInt,
    PositiveLengthVec3,
    RotarySpeedField,
    StrictModel,
    SurfaceCodeField,
    field_error,
)
from acdm.catalog.geometry_schema import ShapeSpec
from acdm.catalog.layout import BOX_SURFACE_CODES
from acdm.exact import Real

__all__ = [
    "CatalogFileSpec",
    "LinearJointSpec",
    "LinearModuleSpec",
    "LinkModuleSpec",
    "ModuleSpec",
    "RotaryJointSpec",
    "RotaryModuleSpec",
    "UnitsSpec",
]

_Z: tuple[Real, Real, Real] = (Real(0), Real(0), Real(1))
_O: tuple[Real, Real, Real] = (Real(0), Real(0), Real(0))


class UnitsSpec(StrictModel):
    """``units:``: the length unit of every length in the file."""

    length: Literal["mm", "cm", "m"] = "mm"


class _JointSpec(StrictModel):
    axis: ExactVec3 = _Z
    point: LengthVec3 = _O

    @field_validator("axis")
    @classmethod
    def _axis_not_zero(cls, axis: tuple[Real, Real, Real]) -> tuple[Real, Real, Real]:
        if any(not c.is_rational for c in axis):
            raise field_error("axis components must be plain numbers (no pi)")
        if all(c.is_zero for c in axis):
            raise field_error("the joint axis [0, 0, 0] has no direction; give a non-zero "
                              "vector such as [0, 0, 1]")
        return axis


def _not_below(peak: float, info: ValidationInfo, rated: str) -> float:
    rated_value = info.data.get(rated)
    if rated_value is not None and peak < rated_value:
        raise field_error(f"peak {peak} is below {rated} {rated_value}")
    return peak


_HALF_TURN = (Real(pi=Fraction(-1)), Real(pi=Fraction(1)))


class RotaryJointSpec(_JointSpec):
    """The joint of an R module: ``range`` in rad (default ``[-pi, pi]``), torques in
    N·m; speed and torques unknown (``None``) unless given (kinematics-only types)."""

    range: AngleRangeField = _HALF_TURN
    max_speed: RotarySpeedField | None = None
    rated_torque: PositiveFloat | None = None
    peak_torque: PositiveFloat | None = None

    @field_validator("peak_torque")
    @classmethod
    def _peak(cls, value: float, info: ValidationInfo) -> float:
        return _not_below(value, info, "rated_torque")


class LinearJointSpec(_JointSpec):
    """The joint of a D module: ``range`` (stroke) in the length unit (default ``[0,
    z size of the envelope]``), forces in N; speed and forces unknown unless given."""

    range: LengthRangeField | None = None
    max_speed: LinearSpeedField | None = None
    rated_force: PositiveFloat | None = None
    peak_force: PositiveFloat | None = None

    @field_validator("peak_force")
    @classmethod
    def _peak(cls, value: float, info: ValidationInfo) -> float:
        return _not_below(value, info, "rated_force")


class _ModuleSpec(StrictModel):
    envelope: PositiveLengthVec3
    layout: Literal["box"] | None = None
    surfaces: dict[SurfaceCodeField, PoseSpec] | None = None
    default_surface: SurfaceCodeField = 1
    mass: PositiveFloat | None = None
    com: LengthVec3 | None = None
    inertia: tuple[FiniteFloat, FiniteFloat, FiniteFloat, FiniteFloat, FiniteFloat,
                   FiniteFloat] | None = None
    reduction_ratios: tuple[PositiveInt, ...] = ()
    voltage: PositiveFloat | None = None
    interfaces: tuple[Annotated[str, Field(min_length=1, strict=True)], ...] = ()
    repeatability: AngleField | None = None
    description: Annotated[str, Field(strict=True)] = ""
    source: Annotated[str, Field(strict=True)] | None = None
    geometry: list[ShapeSpec] | None = None

    @field_validator("default_surface")
    @classmethod
    def _known_surface(cls, code: int, info: ValidationInfo) -> int:
        codes = set(BOX_SURFACE_CODES) if info.data.get("layout") == "box" else set()
        codes |= set(info.data.get("surfaces") or ())
        if codes and code not in codes:
            raise field_error(f"default surface {code} is not one of the surface codes "
                              f"{', '.join(map(str, sorted(codes)))}")
        return code

    @field_validator("inertia")
    @classmethod
    def _physical(cls, inertia: tuple[float, ...] | None) -> tuple[float, ...] | None:
        if inertia is None:
            return None
        ixx, iyy, izz, ixy, ixz, iyz = inertia
        matrix = np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])
        moments = np.linalg.eigvalsh(matrix)
        tol = 1e-9 * max(1.0, float(np.abs(moments).max()))
        if moments[0] <= 0 or moments[0] + moments[1] < moments[2] - tol:
            raise field_error("not the inertia of a body: [ixx, iyy, izz, ixy, ixz, iyz] "
                              "must be positive definite with principal moments obeying "
                              "the triangle inequality")
        return inertia

    @field_validator("repeatability")
    @classmethod
    def _non_negative(cls, value: Real | None) -> Real | None:
        if value is not None and value < 0:
            raise field_error(f"repeatability must be ≥ 0, got {value}")
        return value

    @model_validator(mode="after")
    def _has_surfaces(self) -> _ModuleSpec:
        if self.layout is None and not self.surfaces:
            raise field_error("a module needs output surfaces: give 'layout: box' (the "
                              "standard five, see docs/surfaces.md) or 'surfaces:'")
        return self


class RotaryModuleSpec(_ModuleSpec):
    """A rotary joint module (kind R)."""

    kind: Literal["R"]
    joint: RotaryJointSpec = RotaryJointSpec()


class LinearModuleSpec(_ModuleSpec):
    """A displacement (prismatic) joint module (kind D)."""

    kind: Literal["D"]
    joint: LinearJointSpec = LinearJointSpec()


class LinkModuleSpec(_ModuleSpec):
    """A connecting rod / link module (kind L): no joint."""

    kind: Literal["L"]

    @field_validator("geometry")
    @classmethod
    def _fixed(cls, shapes: list[ShapeSpec] | None) -> list[ShapeSpec] | None:
        if shapes and any(s.moving for s in shapes):
            raise field_error("a link has no joint, so none of its shapes can be "
                              "'moving: true'")
        return shapes


ModuleSpec = Annotated[RotaryModuleSpec | LinearModuleSpec | LinkModuleSpec,
                       Field(discriminator="kind")]


class CatalogFileSpec(StrictModel):
    """A whole catalog file."""

    units: UnitsSpec = UnitsSpec()
    modules: dict[NameField, ModuleSpec]
