"""``acdm check FILE``: validate a robot file or a module catalog file."""

from __future__ import annotations

import argparse
from collections.abc import Mapping

from acdm.catalog import builtin_catalog, load_catalog
from acdm.cli.closed_chain import check_data
from acdm.cli.common import EXIT_OK, Output
from acdm.documents.yamlsource import load_document
from acdm.errors import FileError
from acdm.robots.closed import ParallelRobot
from acdm.robots.dispatch import load


def add_parser(sub: argparse._SubParsersAction[argparse.ArgumentParser],
               common: argparse.ArgumentParser) -> None:
    """Register the ``check`` command."""
    p = sub.add_parser("check", parents=[common], help="validate a robot or catalog file",
                       description="Validate a robot file (it has an 'expression') or a "
                       "module catalog file (it has only 'modules'). Exit 0 when valid, 2 "
                       "with the key path and line of the first fault otherwise.")
    p.add_argument("file", help="robot or catalog file (.yaml, .yml or .json)")
    p.set_defaults(run=run)


def run(args: argparse.Namespace, out: Output) -> int:
    """Check ``args.file`` and print what it holds."""
    doc = load_document(args.file, error=FileError)
    if isinstance(doc.data, Mapping) and "expression" in doc.data:
        robot = load(args.file)
        data = {
            "valid": True, "kind": "robot", "name": robot.name,
            "expression": str(robot.expression), "dof": robot.description.dof,
            "instances": [
                {"name": i.name, "kind": i.kind.value,
                 "type": i.module_type.name if i.module_type else None,
                 "explicit_dh": i.dh is not None}
                for i in robot.instances
            ],
            "units": {"length": robot.units.length, "angle": robot.units.angle},
        }
        extra = ""
        if isinstance(robot, ParallelRobot):  # closed chains: acdm.cli.closed_chain
            closed, extra = check_data(robot)
            data.update(closed)
        out.emit(data, lambda: (
            f"ok: robot {robot.name!r}: {robot.expression}\n"
            f"  {robot.description.dof} {'joints' if extra else 'DOF'}, "
            f"{len(robot.instances)} instances, "
            f"lengths in {robot.units.length}" + (f"\n{extra}" if extra else "")))
        return EXIT_OK
    catalog = load_catalog(args.file)
    builtin = set(builtin_catalog().names)
    user = [name for name in catalog.names if name not in builtin or
            catalog[name] != builtin_catalog()[name]]
    data = {"valid": True, "kind": "catalog", "types": list(catalog.names), "user_types": user}
    out.emit(data, lambda: (
        f"ok: catalog {args.file}: {len(user)} user module type(s): {', '.join(user)}\n"
        f"  merged over the built-in catalog: {len(catalog.names)} types in all"))
    return EXIT_OK
