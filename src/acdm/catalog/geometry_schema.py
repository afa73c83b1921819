"""The ``geometry:`` key of a module type in an acdm catalog file (pydantic schema).

::

    geometry:                      # optional; default: boxes of the envelope
      - {shape: box, size: [90, 90, 91], pose: {xyz: [0, 0, 45.5]}}
      - {shape: cylinder, radius: 45, length: 90, pose: {xyz: [0, 0, 136]}, moving: true}
      - {shape: sphere, radius: 40, moving: true, use: collision}
      - {shape: mesh, file: meshes/head.stl, scale: 0.001, moving: true, use: visual}

- Sizes in the file's length unit; ``pose`` (``{xyz, rpy}``, default the module frame)
  places the shape in the module frame at ``q = 0``: a box and a cylinder are centred
  on the pose's origin (a cylinder along its z), as in URDF.
- ``moving: true``: the shape is after the joint (a joint module's moving head);
  default ``false``: fixed to the mount frame (a housing, a link).
- ``use``: ``both`` (default), ``visual`` or ``collision``.
- ``file``: relative to the catalog file's folder, inside it; STL, OBJ, PLY or VRML
  (``.wrl``). ``scale``: file numbers to the length unit, one number or three.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field

from acdm.catalog.fields import (
    PoseSpec,
    PositiveFloat,
    PositiveLengthField,
    PositiveLengthVec3,
    StrictModel,
)

__all__ = ["BoxShapeSpec", "CylinderShapeSpec", "MeshShapeSpec", "ShapeSpec", "SphereShapeSpec"]


class _ShapeBase(StrictModel):
    pose: PoseSpec = Field(default_factory=PoseSpec)
    moving: bool = False
    use: Literal["both", "visual", "collision"] = "both"


class BoxShapeSpec(_ShapeBase):
    """A box of full sizes ``size: [x, y, z]``."""

    shape: Literal["box"]
    size: PositiveLengthVec3


class CylinderShapeSpec(_ShapeBase):
    """A cylinder along its z axis."""

    shape: Literal["cylinder"]
    radius: PositiveLengthField
    length: PositiveLengthField


class SphereShapeSpec(_ShapeBase):
    """A sphere."""

    shape: Literal["sphere"]
    radius: PositiveLengthField


class MeshShapeSpec(_ShapeBase):
    """A mesh file."""

    shape: Literal["mesh"]
    file: Annotated[str, Field(min_length=1, strict=True)]
    scale: PositiveFloat | tuple[PositiveFloat, PositiveFloat, PositiveFloat] = 1.0


ShapeSpec = Annotated[BoxShapeSpec | CylinderShapeSpec | SphereShapeSpec | MeshShapeSpec,
                      Field(discriminator="shape")]
