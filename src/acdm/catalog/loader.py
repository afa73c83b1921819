"""Read catalog files (YAML, JSON or a mapping) into a :class:`~acdm.catalog.types.Catalog`.

The file format is described in :mod:`acdm.catalog.schema`. Every problem is a
:class:`~acdm.errors.CatalogError` naming the file, the key path (e.g.
``modules.Type4.surfaces.2.rpy``) and the line.
"""

from __future__ import annotations

import functools
import math
import os
import warnings
from collections.abc import Mapping
from fractions import Fraction
from math import isqrt
from pathlib import Path
from typing import Any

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
from acdm.errors import AcdmWarning, CatalogError
from acdm.exact import Real
from acdm.io.validation import raise_validation_error
from acdm.io.yamlsource import Document, load_document

__all__ = ["catalog_from_document", "load_catalog"]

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
    shown = ", ".join(str(c) for c in axis)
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


def _bodies(spec: _Spec, envelope: tuple[float, float, float], folder: Path, doc: Document,
            key_path: tuple[str | int, ...]) -> tuple[ModuleBody, ...]:
    """The shapes of a type: its ``geometry``, or boxes of its envelope."""
    kind = Kind(spec.kind)
    if spec.geometry is None:
        return envelope_bodies(kind, envelope)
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
            source=spec.source if spec.source is not None else f"user catalog {doc.path}",
            bodies=_bodies(spec, envelope, folder, doc, key_path))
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


def _folder(source: object) -> Path:
    """The folder of a catalog file (mesh files are relative to it); for a mapping or
    text, the current directory."""
    if isinstance(source, os.PathLike) or (isinstance(source, str) and "\n" not in source
                                           and os.path.isfile(source)):
        return Path(os.fspath(source)).resolve().parent
    return Path.cwd()


def catalog_from_document(doc: Document, *, folder: Path | None = None) -> Catalog:
    """Validate ``doc`` against the catalog schema (acdm's own, or a CoBRA module
    database, told apart by content) and build its (unmerged) catalog.

    Args:
        doc: The document.
        folder: Where its mesh files are (and the only place files are read from);
            default: the document's folder, or the current directory.

    Raises:
        CatalogError: With the key path and line of the first problem.
    """
    if folder is None:
        folder = _folder(doc.path)
    if is_cobra(doc.data):
        from acdm.catalog.cobra import catalog_from_cobra

        assert isinstance(doc.data, Mapping)
        return catalog_from_cobra(doc.data, folder=folder, source=doc.path, locate=doc.locate)
    try:
        spec = CatalogFileSpec.model_validate(doc.data)
    except pydantic.ValidationError as exc:
        raise_validation_error(doc, exc, CatalogError, model=CatalogFileSpec)
    unit = spec.units.length
    return Catalog(tuple(_module_type(name, module, unit, doc, folder)
                         for name, module in spec.modules.items()))


def _read(source: str | os.PathLike[str] | Mapping[str, Any], name: str | None) -> Catalog:
    from acdm.catalog.cobra_schema import INFINITE_KEYS

    doc = load_document(source, error=CatalogError, name=name, infinite_keys=INFINITE_KEYS)
    return catalog_from_document(doc, folder=_folder(source))


@functools.lru_cache(maxsize=32)
def _read_file(path: str, name: str | None, mtime: int, size: int
               ) -> tuple[Catalog, tuple[Warning | str, ...]]:
    """A catalog file read once per content version (the pure-Python YAML composer that
    locates keys takes about a second for a 50 kB module database)."""
    del mtime, size  # part of the cache key only
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", AcdmWarning)
        catalog = _read(path, name)
    return catalog, tuple(w.message for w in caught)


def load_catalog(
    source: str | os.PathLike[str] | Mapping[str, Any],
    *,
    base: Catalog | None = None,
    name: str | None = None,
) -> Catalog:
    """Read a user catalog and merge it over ``base``.

    Args:
        source: A ``.yaml``/``.yml``/``.json`` path, YAML text, or a mapping (see
            :func:`acdm.io.yamlsource.load_document`): an acdm catalog or a CoBRA /
            Timor module database (``modules.json``, :mod:`acdm.catalog.cobra`).
        base: The catalog the file's types override or extend (see
            :meth:`Catalog.merged_over`); ``None`` means the built-in catalog. Pass
            ``Catalog()`` to get the file's types alone.
        name: What to call the source in messages.

    Returns:
        The merged catalog.

    Raises:
        CatalogError: With file, key path and line, for any invalid content.

    >>> cat = load_catalog({"modules": {"Tiny": {"kind": "L", "envelope": [40, 40, 50],
    ...                     "layout": "box", "mass": 0.2}}})
    >>> cat["Tiny"].surface().xyz, "Type1" in cat
    ((Real('0'), Real('0'), Real('50')), True)
    """
    if isinstance(source, os.PathLike) or (isinstance(source, str) and "\n" not in source
                                           and os.path.isfile(source)):
        path = os.path.abspath(os.fspath(source))
        st = os.stat(path)
        catalog, caught = _read_file(path, name or os.fspath(source), st.st_mtime_ns,
                                     st.st_size)
        for message in caught:  # the warnings of the first read, again
            warnings.warn(message, AcdmWarning, stacklevel=2)
    else:
        catalog = _read(source, name)
    if base is None:
        from acdm.catalog.builtin import builtin_catalog

        base = builtin_catalog()
    return catalog.merged_over(base)
