"""A catalog document (already read) into a :class:`~acdm.catalog.types.Catalog`.

The file format is described in :mod:`acdm.catalog.schema`. Every problem is a
:class:`~acdm.errors.CatalogError` naming the file, the key path (e.g.
``modules.Type4.surfaces.2.rpy``) and the line.
"""

from __future__ import annotations

import math
import warnings
from fractions import Fraction
from math import isqrt

import pydantic

from acdm.algebra.ast import Kind
from acdm.catalog.layout import box_layout
from acdm.catalog.schema import (
    CatalogFileSpec,
    LinearModuleSpec,
    LinkModuleSpec,
    RotaryModuleSpec,
)
from acdm.catalog.types import Catalog, Joint, MassProperties, ModuleType, Pose, Vec3
from acdm.documents.validation import raise_validation_error
from acdm.documents.yamlsource import Document
from acdm.errors import AcdmWarning, CatalogError
from acdm.exact import Real

__all__ = ["catalog_from_document"]

_Spec = RotaryModuleSpec | LinearModuleSpec | LinkModuleSpec


def _exact_sqrt(value: Fraction) -> Fraction | None:
    num, den = isqrt(value.numerator), isqrt(value.denominator)
    if num * num == value.numerator and den * den == value.denominator:
        return Fraction(num, den)
    return None


def _unit_axis(axis: Vec3, doc: Document, key_path: tuple[str | int, ...]) -> Vec3:
    """``axis`` divided by its norm (exactly when the norm is rational), with a warning."""
    norm2 = sum((c.rational**2 for c in axis), Fraction(0))
    if norm2 == 1:
        return axis
    root = _exact_sqrt(norm2)
    if root is not None:
        unit = tuple(Real(c.rational / root) for c in axis)
    else:
        length = math.sqrt(norm2)
        unit = tuple(Real.of(float(c.rational) / length) for c in axis)
    line, _ = doc.locate(key_path)
    where = f"{doc.path}{'' if line is None else f':{line}'}: {'.'.join(map(str, key_path))}"
    shown = ", ".join(str(c) if len(str(c)) <= 12 else f"{float(c):.6g}" for c in axis)
    new = ", ".join(f"{float(c):.6g}" for c in unit)
    warnings.warn(f"{where}: joint axis [{shown}] is not a unit vector; normalised to "
                  f"[{new}]" + ("" if root is not None else " (rounded to float)"),
                  AcdmWarning, stacklevel=4)
    return unit[0], unit[1], unit[2]


def _joint(spec: _Spec, doc: Document, key_path: tuple[str | int, ...], unit: str
           ) -> Joint | None:
    if isinstance(spec, LinkModuleSpec):
        return None
    j = spec.joint
    axis = _unit_axis(j.axis, doc, (*key_path, "joint", "axis"))
    lower, upper = j.range
    if isinstance(spec, RotaryModuleSpec):
        rj = spec.joint
        return Joint(axis, j.point, lower, upper, rj.max_speed, rj.rated_torque, rj.peak_torque)
    lj = spec.joint
    return Joint(axis, j.point, lower, upper, lj.max_speed.per_second(unit), lj.rated_force,
                 lj.peak_force)


def _degrees(angle: Real) -> float:
    return float(angle.rational) * 180 / math.pi + float(angle.pi) * 180


def _module_type(name: str, spec: _Spec, unit: str, doc: Document) -> ModuleType:
    key_path: tuple[str | int, ...] = ("modules", name)
    surfaces: dict[int, Pose] = dict(box_layout(spec.envelope)) if spec.layout == "box" else {}
    surfaces.update({code: pose.to_pose() for code, pose in (spec.surfaces or {}).items()})
    envelope = (float(spec.envelope[0]), float(spec.envelope[1]), float(spec.envelope[2]))
    mass = MassProperties.uniform_box(spec.mass, envelope, unit)
    if spec.com is not None or spec.inertia is not None:
        com = mass.com if spec.com is None else (
            float(spec.com[0]), float(spec.com[1]), float(spec.com[2]))
        mass = MassProperties(spec.mass, com, spec.inertia or mass.inertia_kgm2)
    try:
        return ModuleType(
            name=name, kind=Kind(spec.kind), length_unit=unit, envelope=envelope,
            joint=_joint(spec, doc, key_path, unit), surfaces=tuple(surfaces.items()),
            default_surface=spec.default_surface, mass=mass,
            reduction_ratios=spec.reduction_ratios, voltage_v=spec.voltage,
            interfaces=spec.interfaces,
            repeatability_deg=None if spec.repeatability is None
            else _degrees(spec.repeatability),
            description=spec.description,
            source=spec.source if spec.source is not None else f"user catalog {doc.path}")
    except CatalogError as exc:  # pragma: no cover - the schema checks all of these first
        line, column = doc.locate(key_path)
        raise CatalogError(exc.message, path=doc.path, key_path=key_path, line=line,
                           column=column) from None


def catalog_from_document(doc: Document) -> Catalog:
    """Validate ``doc`` against the catalog schema and build its (unmerged) catalog.

    Raises:
        CatalogError: With the key path and line of the first problem.
    """
    try:
        spec = CatalogFileSpec.model_validate(doc.data)
    except pydantic.ValidationError as exc:
        raise_validation_error(doc, exc, CatalogError, model=CatalogFileSpec)
    unit = spec.units.length
    return Catalog(tuple(_module_type(name, module, unit, doc)
                         for name, module in spec.modules.items()))
