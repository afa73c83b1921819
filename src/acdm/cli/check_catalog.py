"""``acdm check CATALOG``: an acdm catalog file or a CoBRA / Timor module database.

An acdm catalog is reported as the types it adds to (or changes in) the built-in
catalog; a CoBRA database (told by content: ``modules`` is a list of modules with a
``header``) as its modules, each with its kind, joints and connectors. Both list the
module types whose data is physically inconsistent (IMPROV's ``L5``: an inertia
breaking the triangle inequality) as warnings: such a type is used as given;
``--strict`` refuses the file (exit 2, with the key path and line).
"""

from __future__ import annotations

import argparse
from typing import Any

from acdm.catalog import Catalog, builtin_catalog, load_catalog
from acdm.catalog.loader import is_cobra
from acdm.catalog.types import ModuleType
from acdm.documents.yamlsource import load_document
from acdm.errors import CatalogError

__all__ = ["check_catalog"]


def check_catalog(args: argparse.Namespace) -> tuple[dict[str, Any], str]:
    """What ``args.file`` (a catalog) holds, as (JSON data, text).

    Raises:
        CatalogError: The first fault, with key path and line; with ``args.strict``
            also physically inconsistent module data.
    """
    from acdm.catalog.cobra_schema import INFINITE_KEYS

    strict = bool(getattr(args, "strict", False))
    doc = load_document(args.file, error=CatalogError, infinite_keys=INFINITE_KEYS)
    if is_cobra(doc.data):
        return _cobra(args.file, load_catalog(args.file, base=Catalog(), strict=strict))
    catalog = load_catalog(args.file, strict=strict)
    builtin = builtin_catalog()
    user = [name for name in catalog.names if name not in builtin.names or
            catalog[name] != builtin[name]]
    warned = _warnings(catalog)
    text = "\n".join([
        f"ok: catalog {args.file}: {len(user)} user module type(s): {', '.join(user)}",
        f"  merged over the built-in catalog: {len(catalog.names)} types in all",
        *_warning_lines(warned)])
    return {"format": "acdm", "types": list(catalog.names), "user_types": user,
            "warnings": warned}, text


def _warnings(catalog: Catalog) -> dict[str, str]:
    return {t.name: t.defect for t in catalog if t.defect}


def _warning_lines(warned: dict[str, str]) -> list[str]:
    return [f"  warning: {name}: {why} (used as given; --strict refuses)"
            for name, why in warned.items()]


def _module(mt: ModuleType) -> dict[str, Any]:
    return {"name": mt.name, "kind": mt.kind.value, "dof": mt.dof,
            "joints": [j.name for j in mt.joints],
            "connectors": [{"id": c.id, "code": c.code, "gender": c.gender, "type": c.type,
                            "size": list(c.size)} for c in mt.connectors],
            "bodies": len(mt.bodies)}


def _cobra(path: str, catalog: Catalog) -> tuple[dict[str, Any], str]:
    modules = [_module(mt) for mt in catalog]
    warned = _warnings(catalog)
    joints = sum(m["dof"] for m in modules)
    connectors = sum(len(m["connectors"]) for m in modules)
    by_kind: dict[str, list[str]] = {}
    for m in modules:
        by_kind.setdefault(m["kind"], []).append(m["name"])
    kinds = {"L": "links", "R": "revolute", "D": "prismatic", "N": "multi-joint"}
    lines = [f"ok: CoBRA module database {path}: {len(modules)} modules, {joints} joints, "
             f"{connectors} connectors",
             *(f"  {kinds[k]} ({len(names)}): {', '.join(names)}"
               for k, names in by_kind.items()),
             *_warning_lines(warned)]
    data = {"format": "cobra", "modules": modules, "types": [m["name"] for m in modules],
            "joints": joints, "connectors": connectors, "warnings": warned}
    return data, "\n".join(lines)
