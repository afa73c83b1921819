"""``acdm import SOURCE -o OUT``: URDF files and D-H tables become acdm robot files.

- ``acdm import robot.urdf -o out/ [--package-path DIR]``: writes ``out/<name>.yaml``
  (robot, with the URDF's joint and link names and frames) and
  ``out/<name>-catalog.yaml`` (one explicit-geometry module type per URDF link), and
  copies the meshes it keeps into ``out/meshes/``.
- ``acdm import table.csv --convention standard|modified -o robot.yaml``: a D-H table
  (CSV or YAML) becomes a robot file with explicit modified D-H parameters.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from acdm.cli.common import EXIT_OK, Output
from acdm.errors import ModelError, quote


def add_parser(sub: argparse._SubParsersAction[argparse.ArgumentParser],
               common: argparse.ArgumentParser) -> None:
    """Register the ``import`` command."""
    p = sub.add_parser("import", parents=[common], help="URDF or D-H table → acdm robot file",
                       description="Convert a URDF (serial chain or tree) into an acdm robot "
                       "file plus a catalog of explicit-geometry modules (-o is a folder), or "
                       "a standard or modified D-H table (.csv, .yaml) into a robot file "
                       "(-o is the .yaml file).")
    p.add_argument("source", help="a .urdf file, or a D-H table (.csv, .yaml, .yml)")
    p.add_argument("-o", "--output", required=True, metavar="OUT",
                   help="folder (URDF) or robot file (D-H table) to write")
    p.add_argument("--convention", choices=("standard", "modified"),
                   help="D-H convention of the table (needed unless the YAML table says)")
    p.add_argument("--length-unit", choices=("mm", "cm", "m"), default="mm",
                   help="length unit of a CSV table (default: mm)")
    p.add_argument("--deg", action="store_true", help="a CSV table's bare angles are degrees")
    p.add_argument("--name", help="robot name (default: from the file)")
    p.add_argument("--mimic", choices=("error", "free"), default="error",
                   help="URDF mimic joints: refuse (default) or import as independent joints")
    p.add_argument("--package-path", action="append", default=[], metavar="DIR",
                   help="folder to look up a URDF's package:// meshes in (repeatable; "
                   "searched before ROS_PACKAGE_PATH)")
    p.set_defaults(run=run)


def _urdf(args: argparse.Namespace) -> dict[str, Any]:
    from dataclasses import replace

    from acdm.io.robot_writer import write_robot_files
    from acdm.io.urdf_import import import_urdf

    result = import_urdf(args.source, mimic=args.mimic, package_paths=args.package_path)
    description = result.description
    if args.name:
        description = replace(description, name=args.name)
    header = [f"Imported by acdm from {Path(args.source).name}; lengths in m.",
              "Instance <- URDF joint -> link:"]
    header += [f"  {inst}: {result.joints[inst] or '(root)'} -> {link}"
               for inst, link in result.links.items()]
    files = write_robot_files(description, result.catalog.types, args.output, header=header)
    return {"robot": description.name, "expression": str(description.expression),
            "dof": description.dof, "files": {"robot": str(files.robot),
                                               "catalog": str(files.catalog)},
            "instances": {inst: {"urdf_joint": result.joints[inst], "urdf_link": link}
                          for inst, link in result.links.items()},
            "frames": {f.name: {"parent": f.parent, "urdf_joint": f.joint}
                       for f in result.frames},
            "meshes": [str(m) for m in files.meshes],
            "dropped": [{"urdf_link": d.link, "use": d.role, "file": d.what, "reason": d.reason}
                        for d in result.dropped],
            "notes": [*result.notes, *files.notes]}


def _table(args: argparse.Namespace) -> dict[str, Any]:
    from acdm.io.dh_import import import_dh_table
    from acdm.io.robot_writer import dump_yaml, robot_mapping

    description = import_dh_table(args.source, convention=args.convention, name=args.name,
                                  length_unit=args.length_unit,
                                  angle_unit="deg" if args.deg else "rad")
    target = Path(args.output)
    if target.suffix.lower() not in (".yaml", ".yml"):
        raise ModelError(f"-o {quote(args.output)}: a D-H table is written as a robot file; give "
                         "a .yaml path")
    target.parent.mkdir(parents=True, exist_ok=True)
    convention = args.convention or "as the file says"
    header = [f"Imported by acdm from the D-H table {Path(args.source).name} "
              f"({convention} convention); modified (Craig) D-H parameters below."]
    target.write_text(dump_yaml(robot_mapping(description), header), encoding="utf-8")
    return {"robot": description.name, "expression": str(description.expression),
            "dof": description.dof, "files": {"robot": str(target)}, "notes": []}


def run(args: argparse.Namespace, out: Output) -> int:
    """Import the file."""
    suffix = Path(args.source).suffix.lower()
    if suffix == ".urdf" or (suffix == ".xml" and not args.convention):
        data = _urdf(args)
    elif suffix in (".csv", ".yaml", ".yml"):
        data = _table(args)
    else:
        raise ModelError(f"{quote(args.source)}: give a .urdf file or a D-H table (.csv, .yaml)")

    def text() -> str:
        lines = [f"{data['robot']}: {data['expression']} ({data['dof']} DOF)"]
        lines += [f"wrote {kind}: {path}" for kind, path in data["files"].items()]
        if data.get("meshes"):
            lines.append(f"copied {len(data['meshes'])} mesh file(s) into "
                         f"{Path(data['meshes'][0]).parent}")
        lines += [f"note: {n}" for n in data["notes"]]
        return "\n".join(lines)

    out.emit(data, text)
    return EXIT_OK
