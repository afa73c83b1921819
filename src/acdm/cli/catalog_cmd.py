"""``acdm catalog``: the module types as a table (built-in, or merged with a user file)."""

from __future__ import annotations

import argparse
import math

from acdm.algebra.ast import Kind
from acdm.catalog import Catalog, ModuleType, builtin_catalog, load_catalog
from acdm.catalog.records import type_record
from acdm.cli.common import EXIT_OK, Output


def add_parser(sub: argparse._SubParsersAction[argparse.ArgumentParser],
               common: argparse.ArgumentParser) -> None:
    """Register the ``catalog`` command."""
    p = sub.add_parser("catalog", parents=[common], help="list the module types",
                       description="List the module types: the built-in catalog (the paper's "
                       "Types 1-3, the 100 mm link, linear axes), merged with a user catalog "
                       "file if given.")
    p.add_argument("--catalog", metavar="FILE", help="a user catalog (YAML or JSON)")
    p.set_defaults(run=run)


def _row(mt: ModuleType) -> list[str]:
    j = mt.joint
    size = "×".join(f"{v:g}" for v in mt.envelope) + f" {mt.length_unit}"
    if j is None:
        return [mt.name, mt.kind.value, size, f"{mt.mass.mass_kg:g}", "-", "-", "-", "-",
                ",".join(map(str, mt.surface_codes))]
    if mt.kind is Kind.R:
        rng = f"±{math.degrees(float(j.upper)):g}°" if j.lower == -j.upper else (
            f"{math.degrees(float(j.lower)):g}..{math.degrees(float(j.upper)):g}°")
        speed = f"{j.max_speed * 60 / (2 * math.pi):g} rpm"
        effort = f"{j.rated_effort:g} / {j.peak_effort:g} N·m"
    else:
        rng = f"{float(j.lower):g}..{float(j.upper):g} {mt.length_unit}"
        speed = f"{j.max_speed:g} {mt.length_unit}/s"
        effort = f"{j.rated_effort:g} / {j.peak_effort:g} N"
    ratios = "/".join(map(str, mt.reduction_ratios)) or "-"
    return [mt.name, mt.kind.value, size, f"{mt.mass.mass_kg:g}", effort, speed, rng, ratios,
            ",".join(map(str, mt.surface_codes))]


def format_catalog(catalog: Catalog) -> str:
    """The catalog as an aligned text table."""
    head = ["type", "kind", "envelope", "mass kg", "rated / peak", "max speed", "range",
            "ratios", "surfaces"]
    rows = [head] + [_row(mt) for mt in catalog]
    widths = [max(len(r[i]) for r in rows) for i in range(len(head))]
    lines = ["  ".join(c.ljust(w) for c, w in zip(r, widths, strict=True)).rstrip() for r in rows]
    lines.insert(1, "  ".join("-" * w for w in widths))
    return "\n".join(lines)


def run(args: argparse.Namespace, out: Output) -> int:
    """Print the catalog."""
    catalog = load_catalog(args.catalog) if args.catalog else builtin_catalog()
    out.emit({"types": [type_record(mt) for mt in catalog]}, lambda: format_catalog(catalog))
    return EXIT_OK
