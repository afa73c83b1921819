"""``acdm catalog``: the module types as a table (built-in, or merged with a user file)."""

from __future__ import annotations

import argparse
import math

from acdm.algebra.ast import Kind
from acdm.catalog import Catalog, Joint, ModuleType, builtin_catalog, load_catalog
from acdm.catalog.records import type_record
from acdm.cli.common import EXIT_OK, Output


def add_parser(sub: argparse._SubParsersAction[argparse.ArgumentParser],
               common: argparse.ArgumentParser) -> None:
    """Register the ``catalog`` command."""
    p = sub.add_parser("catalog", parents=[common], help="list the module types",
                       description="List the module types: the built-in catalog (the paper's "
                       "Types 1-3, the 100 mm link, linear axes), merged with a user catalog "
                       "file if given.")
    p.add_argument("--catalog", metavar="FILE", help="a user catalog (YAML or JSON) or a "
                   "CoBRA / Timor module database (modules.json), or a module set that "
                   "ships with acdm by its name (acdm:improv, acdm:geometric-primitives)")
    p.add_argument("--show", metavar="TYPE", help="one type in full: joints, bodies and "
                   "shapes, connectors, and what acdm keeps but does not use")
    p.set_defaults(run=run)


def _num(value: float | None, unit: str = "") -> str:
    return "-" if value is None else f"{value:g}{unit}"


def _joint_cells(j: Joint, unit: str) -> tuple[str, str, str]:
    if j.kind is Kind.D:
        return (f"{float(j.lower):g}..{float(j.upper):g} {unit}",
                _num(j.max_speed, f" {unit}/s"),
                f"{_num(j.rated_effort)} / {_num(j.peak_effort)} N")
    rng = f"±{math.degrees(float(j.upper)):g}°" if j.lower == -j.upper else (
        f"{math.degrees(float(j.lower)):g}..{math.degrees(float(j.upper)):g}°")
    speed = "-" if j.max_speed is None else f"{j.max_speed * 60 / (2 * math.pi):g} rpm"
    return rng, speed, f"{_num(j.rated_effort)} / {_num(j.peak_effort)} N·m"


def _row(mt: ModuleType) -> list[str]:
    size = "×".join(f"{v:g}" for v in mt.envelope) + f" {mt.length_unit}"
    surfaces = ",".join(map(str, mt.surface_codes))
    name = mt.name + (" (!)" if mt.defect else "")
    if not mt.joints:
        return [name, mt.kind.value, size, f"{mt.mass.mass_kg:g}", "-", "-", "-", "-",
                surfaces]
    cells = [_joint_cells(j, mt.length_unit) for j in mt.joints]
    rng, speed, effort = (" | ".join(dict.fromkeys(c[i] for c in cells)) for i in range(3))
    ratios = "/".join(map(str, mt.reduction_ratios)) or "/".join(dict.fromkeys(
        f"{j.gear_ratio:g}" for j in mt.joints if j.gear_ratio is not None)) or "-"
    kind = mt.kind.value + (f" ({mt.dof} joints)" if mt.dof > 1 else "")
    return [name, kind, size, f"{mt.mass.mass_kg:g}",
            effort, speed, rng, ratios, surfaces]


def format_type(mt: ModuleType) -> str:
    """One module type in full: joints, bodies and shapes, connectors, notes."""
    lines = [f"{mt.name}: kind {mt.kind.value}, {mt.dof} joint(s), lengths in "
             f"{mt.length_unit}, mass {mt.mass.mass_kg:g} kg",
             f"  {mt.description}" if mt.description else "",
             f"  source: {mt.source}" if mt.source else ""]
    if mt.defect:
        lines.append(f"  warning: {mt.defect} (used as given; --strict refuses)")
    for k, j in enumerate(mt.joints, start=1):
        rng, speed, effort = _joint_cells(j, mt.length_unit)
        axis = ", ".join(f"{float(v):.6g}" for v in j.axis)
        point = ", ".join(f"{float(v):.6g}" for v in j.point)
        extra = ", ".join(f"{name} {value:g}" for name, value in (
            ("gear ratio", j.gear_ratio), ("max acceleration", j.max_acceleration),
            ("motor inertia kg·m²", j.motor_inertia_kgm2),
            ("Coulomb friction", j.friction_coulomb), ("viscous friction", j.friction_viscous))
            if value is not None)
        lines.append(f"  joint {k}{f' ({j.name})' if j.name else ''}: "
                     f"{'R' if j.kind is not Kind.D else 'D'} axis [{axis}] through [{point}], "
                     f"range {rng}, speed {speed}, rated / peak {effort}"
                     + (f"; {extra}" if extra else ""))
    for b in mt.bodies:
        where = "fixed to the mount" if b.joint == 0 else f"after joint {b.joint}"
        mass = "" if b.mass is None else f", {b.mass.mass_kg:g} kg"
        shapes = "; ".join(f"{role} {s.kind} {'×'.join(f'{v:g}' for v in s.dims)}"
                           + (f" ({s.mesh})" if s.mesh else "")
                           for role, items in (("visual", b.visual), ("collision", b.collision))
                           for s in items) or "no shapes"
        lines.append(f"  body {b.name} ({where}{mass}): {shapes}")
    for c in mt.connectors:
        use = "mount" if c.code is None else f"surface {c.code}" + (
            " (default)" if c.code == mt.default_surface else "")
        lines.append(f"  connector {c.describe()} on body {c.body}: {use}")
    lines.extend(f"  note: {n}" for n in mt.notes)
    return "\n".join(line for line in lines if line)


def format_catalog(catalog: Catalog) -> str:
    """The catalog as an aligned text table; ``(!)`` marks a type with physically
    inconsistent data (used as given), explained below the table."""
    head = ["type", "kind", "envelope", "mass kg", "rated / peak", "max speed", "range",
            "ratios", "surfaces"]
    rows = [head] + [_row(mt) for mt in catalog]
    widths = [max(len(r[i]) for r in rows) for i in range(len(head))]
    lines = ["  ".join(c.ljust(w) for c, w in zip(r, widths, strict=True)).rstrip() for r in rows]
    lines.insert(1, "  ".join("-" * w for w in widths))
    lines.extend(f"(!) {mt.name}: {mt.defect} (used as given; --strict refuses)"
                 for mt in catalog if mt.defect)
    return "\n".join(lines)


def run(args: argparse.Namespace, out: Output) -> int:
    """Print the catalog."""
    from acdm.catalog.portable import catalog_source

    source = catalog_source(args.catalog, path="--catalog") if args.catalog else None
    catalog = (load_catalog(source, strict=bool(getattr(args, "strict", False)))
               if source else builtin_catalog())
    if args.show is not None:
        mt = catalog[args.show]
        out.emit(type_record(mt), lambda: format_type(mt))
        return EXIT_OK
    out.emit({"types": [type_record(mt) for mt in catalog]}, lambda: format_catalog(catalog))
    return EXIT_OK
