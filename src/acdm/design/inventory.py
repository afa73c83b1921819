"""The module inventory of a design search: which modules there are, and how many.

An inventory file (YAML or JSON)::

    name: paper-modules
    units: {length: mm}              # the robots' length unit (default mm)
    catalogs: [my-modules.yaml]      # optional user catalogs, relative to this file
    count: 1                         # optional: every type of the catalogs, 1 of each
    modules:                         # type: count, or type: {count, surfaces}
      Type1: 2
      Type2: {count: 2, surfaces: [1, 2]}
      Link100: 1
    surfaces: [1, 2, 4]              # surface codes any module may use (default: all)
    base: {type: Type1, surface: 2}  # optional fixed first module (surface optional)
    dof: {min: 6, max: 6}            # or dof: 6
    module_count: {min: 6, max: 7}   # or module_count: 6
    tool_surface: default            # last module: its default surface, or "any"
    tool: {xyz: [0, 0, 50]}          # optional tool frame on the last module
    arms: 2                          # trees: 2 arms on a common trunk (default 1: serial)
    trunk: {min: 1, max: 2}          # trees: the trunk's module count
    arm_modules: {min: 1, max: 3}    # trees: each arm's module count

Each module of the inventory can be used at most ``count`` times; the base module is
one of them. With a top-level ``count: N``, every module type of the catalog files (a
CoBRA module database: ``catalogs: [modules/improv/modules.json]``) is in the inventory
N times, except those ``modules`` lists (their own count; 0 leaves one out); a type
whose data is physically inconsistent (:attr:`acdm.catalog.ModuleType.defect`, IMPROV's
L5) is used as given with a :class:`~acdm.errors.ModuleDataWarning` (an error with
``--strict``). A type with several joints (``N``, e.g. a
PowerBall) is one module of the chain, its joints counted in ``dof``. Where the types
carry connectors (CoBRA), only joins whose connectors fit are enumerated
(:mod:`acdm.design.fit`). A surface code is the surface of a module the *next* module is joined to
(``R^x_y``); the last module's is where the tool is (its default surface unless
``tool_surface: any``).

Surface symmetry. For a rotary type whose range covers a full turn and whose centre of
mass lies on its axis, two output surfaces related by a rotation about the joint axis
give the same mechanism (the joint variable absorbs the rotation). Such surfaces form
one *symmetry class*; the enumeration uses the smallest code of each class
(:attr:`Stock.classes`). The search still deduplicates by the kinematic signature
(:mod:`acdm.design.signature`), which this shortcut never contradicts.

>>> inv = load_inventory({"modules": {"Type1": 2, "Type3": 1}, "dof": 3})
>>> [(s.type, s.count, s.classes) for s in inv.stock]
[('Type1', 2, ((1,), (2, 3, 4, 5))), ('Type3', 1, ((1,), (2, 3, 4, 5)))]
"""

from __future__ import annotations

import hashlib
import os
import warnings
from collections.abc import Mapping
from dataclasses import replace
from typing import Any, Literal

from pydantic import Field, StrictInt, StrictStr

from acdm.catalog import Catalog, ModuleType, load_catalog
from acdm.catalog.symmetry import surface_classes
from acdm.catalog.user import load_named_catalogs
from acdm.design._files import PoseSpec as _PoseSpec
from acdm.design._files import RangeSpec as _Range
from acdm.design._files import Reader, Strict, read_document
from acdm.design.inventory_data import CatalogText, Inventory, Stock
from acdm.design.parallel_spec import ParallelSpecModel, check_parallel
from acdm.documents.paths import AllowPaths
from acdm.errors import AcdmError, FileError, ModuleDataWarning

__all__ = ["CatalogText", "Inventory", "Stock", "load_inventory", "surface_classes"]


class _StockSpec(Strict):
    count: StrictInt = Field(ge=0)
    surfaces: list[StrictInt] | None = None


class _BaseSpec(Strict):
    type: StrictStr
    surface: StrictInt | None = None


class _UnitsSpec(Strict):
    length: Literal["mm", "cm", "m"] = "mm"


class _InventorySpec(Strict):
    name: StrictStr = "inventory"
    description: StrictStr = ""
    units: _UnitsSpec = Field(default_factory=_UnitsSpec)
    catalogs: list[StrictStr] = Field(default_factory=list)
    count: StrictInt | None = Field(default=None, ge=0)
    modules: dict[StrictStr, StrictInt | _StockSpec] = Field(default_factory=dict)
    surfaces: list[StrictInt] | None = None
    base: StrictStr | _BaseSpec | None = None
    dof: StrictInt | _Range | None = None
    module_count: StrictInt | _Range | None = None
    tool_surface: Literal["default", "any"] = "default"
    tool: _PoseSpec | None = None
    arms: StrictInt = Field(default=1, ge=1, le=4)
    trunk: StrictInt | _Range | None = None
    arm_modules: StrictInt | _Range | None = None
    parallel: ParallelSpecModel | None = None


def _range(reader: Reader, value: int | _Range | None, key: str, default: tuple[int, int]
           ) -> tuple[int, int]:
    if value is None:
        return default
    if isinstance(value, int):
        if value < 0:
            reader.fail(f"{key} must be ≥ 0, got {value}", (key,))
        return value, value
    if value.min > value.max:
        reader.fail(f"{key}: min {value.min} is greater than max {value.max}", (key,))
    return value.min, value.max


def _catalogs(reader: Reader, names: list[str], allow_paths: AllowPaths
              ) -> tuple[Catalog, tuple[CatalogText, ...]]:
    doc = reader.doc
    named_by = doc.path if doc.path not in ("<mapping>", "<string>") else None
    catalog, files = load_named_catalogs(names, named_by, allow_paths, locate=doc.locate,
                                         error=FileError, confine=doc.path != "<mapping>")
    texts = [CatalogText(str(file), text, hashlib.sha256(text.encode()).hexdigest(),
                         file.suffix.lower() or ".yaml") for file, text in files]
    return catalog, tuple(texts)


def _module_type(reader: Reader, catalog: Catalog, name: str, key_path: tuple[str | int, ...]
                 ) -> ModuleType:
    try:
        return catalog[name]
    except AcdmError as exc:
        message = getattr(exc, "message", str(exc))
        reader.fail(message, key_path)


def _listed(reader: Reader, catalog: Catalog, spec: _InventorySpec,
            texts: tuple[CatalogText, ...]) -> dict[str, int | _StockSpec]:
    """The modules the inventory uses: with ``count``, every type of its catalog files
    (not the built-in ones) that count each, unless ``modules`` says otherwise; a type
    with physically inconsistent data (:attr:`ModuleType.defect`) is used as given, with
    a warning (:func:`_warn_data`)."""
    if spec.count is None:
        if not spec.modules:
            reader.fail("the inventory names no modules: add 'modules: {TYPE: COUNT}', or "
                        "'count: N' for N of every module type of its catalogs",
                        ("modules",))
        return dict(spec.modules)
    if not texts:
        reader.fail("'count' gives every module type of the inventory's catalog files a "
                    "count, but it names none: add 'catalogs: [modules.json]'", ("count",))
    listed: dict[str, int | _StockSpec] = {}
    for text in texts:
        for name in load_catalog(text.path, base=Catalog()).names:
            if name in listed:
                continue
            if name in spec.modules:  # in the database's order, with its own count
                listed[name] = spec.modules[name]
                continue
            listed[name] = spec.count
    for name, value in spec.modules.items():
        if name not in listed:
            listed[name] = value
    return listed


def _warn_data(reader: Reader, name: str, defect: str) -> None:
    """A database's physically inconsistent module (IMPROV's L5): the vendor's data,
    used as given with a warning (as a robot file's use of it is,
    :class:`~acdm.errors.ModuleDataWarning`); an error when such warnings are errors
    (``--strict``)."""
    try:
        warnings.warn(ModuleDataWarning(
            f"module type {name!r} has physically inconsistent data, used as given: "
            f"{defect} (--strict refuses it; 'modules: {{{name}: 0}}' leaves it out)", name),
            stacklevel=3)
    except ModuleDataWarning:
        reader.fail(f"module type {name!r} has physically inconsistent data: {defect} "
                    f"(--strict; 'modules: {{{name}: 0}}' leaves it out)", ("modules", name))


def _stock(reader: Reader, catalog: Catalog, listed: Mapping[str, int | _StockSpec],
           spec: _InventorySpec, unit: str) -> tuple[Stock, ...]:
    out = []
    for name, value in listed.items():
        mt = _module_type(reader, catalog, name, ("modules", name)).in_length_unit(unit)
        if isinstance(value, int) and value < 0:
            reader.fail(f"count must be ≥ 0, got {value}", ("modules", name))
        item = _StockSpec(count=value) if isinstance(value, int) else value
        if mt.defect and item.count > 0:
            _warn_data(reader, name, mt.defect)
        wanted = item.surfaces if item.surfaces is not None else spec.surfaces
        key = ("modules", name, "surfaces") if item.surfaces is not None else ("surfaces",)
        valid = mt.surface_codes
        if wanted is None:
            codes = valid
        else:
            bad = [c for c in wanted if c not in valid]
            if bad and item.surfaces is not None:
                reader.fail(f"module type {name!r} has no surface {bad[0]}; valid codes: "
                            f"{', '.join(map(str, valid))}", key)
            codes = tuple(sorted({c for c in wanted if c in valid}))
            if not codes:
                reader.fail(f"none of the surface codes {sorted(wanted)} exists on module "
                            f"type {name!r} (valid codes: {', '.join(map(str, valid))})", key)
        outputs = tuple((c, con) for c in codes if (con := mt.connector(c)) is not None)
        out.append(Stock(type=name, kind=mt.kind.value, count=item.count, surfaces=codes,
                         default_surface=mt.default_surface,
                         classes=_by_connector(surface_classes(mt, codes), mt),
                         mass=mt.mass.mass_kg,
                         joints=mt.dof if mt.kind.value == "N" else -1,
                         mount=mt.connector(None), outputs=outputs,
                         unrated=any(j.rated_effort is None for j in mt.joints)))
    return tuple(out)


def _by_connector(classes: tuple[tuple[int, ...], ...], mt: ModuleType
                  ) -> tuple[tuple[int, ...], ...]:
    """The symmetry classes split where their surfaces' connectors differ (type, size,
    gender): such surfaces take different modules, so one cannot stand for the other.
    Unchanged for types without connectors."""
    out: list[tuple[int, ...]] = []
    for cls in classes:
        groups: dict[object, list[int]] = {}
        for code in cls:
            c = mt.connector(code)
            groups.setdefault(None if c is None else (c.type, c.size, c.gender),
                              []).append(code)
        out.extend(tuple(g) for g in groups.values())
    return tuple(sorted(out))


def _base(reader: Reader, spec: _InventorySpec, stock: tuple[Stock, ...]
          ) -> tuple[int, int | None] | None:
    if spec.base is None:
        return None
    base = _BaseSpec(type=spec.base) if isinstance(spec.base, str) else spec.base
    key: tuple[str | int, ...] = ("base",) if isinstance(spec.base, str) else ("base", "type")
    names = [s.type for s in stock]
    if base.type not in names:
        reader.fail(f"base module {base.type!r} is not in the inventory's modules "
                    f"({', '.join(names)})", key)
    index = names.index(base.type)
    if stock[index].count < 1:
        reader.fail(f"base module {base.type!r} has count 0 in the inventory", key)
    if base.surface is not None and base.surface not in stock[index].surfaces:
        reader.fail(f"base surface {base.surface} is not allowed for {base.type!r}; "
                    f"allowed: {', '.join(map(str, stock[index].surfaces))}",
                    ("base", "surface"))
    return index, base.surface


def load_inventory(source: str | os.PathLike[str] | Mapping[str, Any], *,
                   allow_paths: AllowPaths = ()) -> Inventory:
    """Read and check an inventory file (path, YAML text or mapping).

    ``allow_paths``: folders besides the inventory's own (and below) where the catalogs
    it names may be (:mod:`acdm.documents.paths`).

    Raises:
        FileError: Anything invalid, with the file, key path and line.
        CatalogError: An invalid user catalog the inventory names.
    """
    doc, spec = read_document(source, _InventorySpec, "inventory", ("modules", "count"))
    reader = Reader(doc)
    unit = spec.units.length
    catalog, texts = _catalogs(reader, spec.catalogs, allow_paths)
    listed = _listed(reader, catalog, spec, texts)
    stock = _stock(reader, catalog, listed, spec, unit)
    total = sum(s.count for s in stock)
    joints = sum(s.count * s.dof for s in stock)
    dof = _range(reader, spec.dof, "dof", (1, joints))
    fewest = 1 if any(s.dof > 1 for s in stock) else max(1, dof[0])
    modules = _range(reader, spec.module_count, "module_count", (fewest, total))
    if modules[0] < 1:
        reader.fail("module_count must allow at least 1 module", ("module_count",))
    if dof[0] > joints:
        reader.fail(f"the inventory has {joints} joints but dof asks for at least "
                    f"{dof[0]}", ("dof",))
    if modules[0] > total:
        reader.fail(f"the inventory has {total} modules but module_count asks for at least "
                    f"{modules[0]}", ("module_count",))
    tool = None
    if spec.tool is not None:
        reader.vector(spec.tool.xyz, ("tool", "xyz"))
        reader.vector(spec.tool.rpy, ("tool", "rpy"), angle=True)
        tool = {"xyz": list(spec.tool.xyz), "rpy": list(spec.tool.rpy)}
    trunk = arm = None
    if spec.arms == 1 and (spec.trunk is not None or spec.arm_modules is not None):
        reader.fail("'trunk' and 'arm_modules' are for trees: add 'arms: 2' (or more)",
                    ("trunk",) if spec.trunk is not None else ("arm_modules",))
    multi = [s.type for s in stock if s.kind == "N" and s.count > 0]
    if multi and (spec.arms > 1 or spec.parallel is not None):
        reader.fail(f"module type {multi[0]!r} has several joints: such modules are "
                    "enumerated in serial chains only (drop "
                    f"{'arms' if spec.arms > 1 else 'parallel'!r} or the module)",
                    ("arms",) if spec.arms > 1 else ("parallel",))
    if spec.arms > 1:
        trunk = _range(reader, spec.trunk, "trunk", (1, max(1, modules[1] - spec.arms)))
        arm = _range(reader, spec.arm_modules, "arm_modules", (1, modules[1]))
        if trunk[0] < 1 or arm[0] < 1:
            reader.fail("a tree's trunk and arms have at least one module each",
                        ("trunk",) if trunk[0] < 1 else ("arm_modules",))
    par = None
    if spec.parallel is not None:
        if spec.arms > 1:
            reader.fail("'parallel' and 'arms' cannot be combined: a parallel inventory's "
                        "arm is 'parallel.arm_modules'", ("parallel",))
        par = check_parallel(reader, spec.parallel, {s.type: s.kind for s in stock})
    inv = Inventory(name=spec.name, path=doc.path, length_unit=unit, stock=stock,
                    base=_base(reader, spec, stock), dof=dof, modules=modules,
                    tool_surface=spec.tool_surface, tool=tool, catalogs=texts,
                    arms=spec.arms, trunk_modules=trunk, arm_modules=arm, parallel=par)
    parts: tuple[object, ...] = (inv.stock, inv.base, inv.dof, inv.modules, inv.tool_surface,
                                 inv.tool, inv.length_unit, [c.digest for c in texts])
    if inv.arms > 1:  # (serial inventories keep the digest they always had)
        parts = (*parts, inv.arms, inv.trunk_modules, inv.arm_modules)
    if par is not None:
        parts = (*parts, par)
    digest = hashlib.sha256(repr(parts).encode()).hexdigest()
    return replace(inv, digest=digest)
