"""A catalog document (already read) into a :class:`~acdm.catalog.types.Catalog`.

The file format is described in :mod:`acdm.catalog.schema`. Every problem is a
:class:`~acdm.errors.CatalogError` naming the file, the key path (e.g.
``modules.Type4.surfaces.2.rpy``) and the line.
"""

from __future__ import annotations

import math
import os
import warnings
from collections.abc import Mapping, Sequence
from fractions import Fraction
from math import isqrt
from pathlib import Path

import pydantic

from acdm.algebra.ast import Kind
from acdm.catalog.geometry_schema import BoxShapeSpec, CylinderShapeSpec, SphereShapeSpec
from acdm.catalog.layout import box_layout, envelope_bodies
from acdm.catalog.meshes import mesh_path
from acdm.catalog.parts import ModuleBody, Shape, as_matrix4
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

__all__ = ["catalog_from_document", "folder_of", "is_cobra"]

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
    if isinstance(spec, RotaryModuleSpec):
        rj = spec.joint
        lower, upper = rj.range
        return Joint(axis, j.point, lower, upper, rj.max_speed, rj.rated_torque, rj.peak_torque)
    lj = spec.joint
    lower, upper = lj.range if lj.range is not None else (Real(0), spec.envelope[2])
    return Joint(axis, j.point, lower, upper,
                 None if lj.max_speed is None else lj.max_speed.per_second(unit),
                 lj.rated_force, lj.peak_force)


def _degrees(angle: Real) -> float:
    return float(angle.rational) * 180 / math.pi + float(angle.pi) * 180


def _bodies(spec: _Spec, envelope: tuple[float, float, float],
            surfaces: Sequence[tuple[int, Pose]], folder: Path, doc: Document,
            key_path: tuple[str | int, ...]) -> tuple[ModuleBody, ...]:
    """The shapes of a type: its ``geometry``, or boxes of its envelope when its surfaces
    are the envelope's box layout (otherwise the box would not be where the module is:
    no shapes)."""
    kind = Kind(spec.kind)
    if spec.geometry is None:  # boxes of the envelope, when the surfaces are its layout
        layout = dict(box_layout(spec.envelope))
        if all(layout.get(code) == pose for code, pose in surfaces):
            return envelope_bodies(kind, envelope)
        return ()
    parts: dict[bool, tuple[list[Shape], list[Shape]]] = {False: ([], []), True: ([], [])}
    for k, g in enumerate(spec.geometry):
        pose = as_matrix4(g.pose.to_pose().as_matrix())
        if isinstance(g, BoxShapeSpec):
            shape = Shape("box", tuple(float(v) for v in g.size), pose)
        elif isinstance(g, CylinderShapeSpec):
            shape = Shape("cylinder", (float(g.radius), float(g.length)), pose)
        elif isinstance(g, SphereShapeSpec):
            shape = Shape("sphere", (float(g.radius),), pose)
        else:
            where = (*key_path, "geometry", k, "file")
            try:
                file = mesh_path(folder, g.file, where, source=doc.path)
            except CatalogError as exc:
                line, column = doc.locate(where)
                raise CatalogError(exc.message, path=doc.path, key_path=where, line=line,
                                   column=column) from None
            scale = g.scale if isinstance(g.scale, tuple) else (g.scale,) * 3
            shape = Shape("mesh", scale, pose, mesh=file)
        visual, collision = parts[g.moving]
        if g.use in ("both", "visual"):
            visual.append(shape)
        if g.use in ("both", "collision"):
            collision.append(shape)
    return tuple(ModuleBody("head" if moving else ("link" if kind is Kind.L else "housing"),
                            int(moving), tuple(v), tuple(c))
                 for moving, (v, c) in parts.items() if v or c)


def _module_type(name: str, spec: _Spec, unit: str, doc: Document, folder: Path) -> ModuleType:
    key_path: tuple[str | int, ...] = ("modules", name)
    surfaces: dict[int, Pose] = dict(box_layout(spec.envelope)) if spec.layout == "box" else {}
    surfaces.update({code: pose.to_pose() for code, pose in (spec.surfaces or {}).items()})
    envelope = (float(spec.envelope[0]), float(spec.envelope[1]), float(spec.envelope[2]))
    known = spec.mass is not None  # a kinematics-only type: mass unknown (0 kg, flagged)
    mass = MassProperties.uniform_box(spec.mass or 0.0, envelope, unit)
    if spec.com is not None or spec.inertia is not None:
        com = mass.com if spec.com is None else (
            float(spec.com[0]), float(spec.com[1]), float(spec.com[2]))
        mass = MassProperties(spec.mass or 0.0, com, spec.inertia or mass.inertia_kgm2)
    try:
        return ModuleType(
            name=name, kind=Kind(spec.kind), length_unit=unit, envelope=envelope,
            joint=_joint(spec, doc, key_path, unit), surfaces=tuple(surfaces.items()),
            default_surface=spec.default_surface, mass=mass, mass_known=known,
            reduction_ratios=spec.reduction_ratios, voltage_v=spec.voltage,
            interfaces=spec.interfaces,
            repeatability_deg=None if spec.repeatability is None
            else _degrees(spec.repeatability),
            description=spec.description,
            source=spec.source if spec.source is not None else f"user catalog {doc.path}",
            bodies=_bodies(spec, envelope, tuple(surfaces.items()), folder, doc, key_path))
    except CatalogError as exc:  # pragma: no cover - the schema checks all of these first
        line, column = doc.locate(key_path)
        raise CatalogError(exc.message, path=doc.path, key_path=key_path, line=line,
                           column=column) from None


def is_cobra(data: object) -> bool:
    """Whether ``data`` is a CoBRA / Timor module database (its ``modules`` is a list of
    modules with a ``header``) rather than an acdm catalog (``modules`` is a mapping).

    >>> is_cobra({"modules": [{"header": {"ID": "1", "name": "base"}}]})
    True
    >>> is_cobra({"modules": {"Type4": {"kind": "R"}}})
    False
    """
    if not isinstance(data, Mapping):
        return False
    modules = data.get("modules")
    return isinstance(modules, list) and any(
        isinstance(m, Mapping) and "header" in m for m in modules)


def folder_of(source: object) -> Path:
    """The folder of a catalog file (mesh files are relative to it); for a mapping or
    text, the current directory."""
    if isinstance(source, os.PathLike) or (isinstance(source, str) and "\n" not in source
                                           and os.path.isfile(source)):
        return Path(os.fspath(source)).resolve().parent
    return Path.cwd()


def catalog_from_document(doc: Document, *, folder: Path | None = None,
                          strict: bool = False) -> Catalog:
    """Validate ``doc`` against the catalog schema (acdm's own, or a CoBRA module
    database, told apart by content) and build its (unmerged) catalog.

    Args:
        doc: The document.
        folder: Where its mesh files are (and the only place files are read from);
            default: the document's folder, or the current directory.
        strict: Refuse physically inconsistent module data (a CoBRA module's inertia
            breaking the triangle inequality) instead of keeping it as given.

    Raises:
        CatalogError: With the key path and line of the first problem.
    """
    if folder is None:
        folder = folder_of(doc.path)
    if is_cobra(doc.data):
        from acdm.catalog.cobra import catalog_from_cobra

        assert isinstance(doc.data, Mapping)
        return catalog_from_cobra(doc.data, folder=folder, source=doc.path, locate=doc.locate,
                                  strict=strict)
    try:
        spec = CatalogFileSpec.model_validate(doc.data)
    except pydantic.ValidationError as exc:
        raise_validation_error(doc, exc, CatalogError, model=CatalogFileSpec)
    unit = spec.units.length
    return Catalog(tuple(_module_type(name, module, unit, doc, folder)
                         for name, module in spec.modules.items()))
