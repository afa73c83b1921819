"""``acdm export FILE --urdf out.urdf --mjcf out.xml``: URDF and MJCF (MuJoCo) files."""

from __future__ import annotations

import argparse
from pathlib import Path

from acdm.cli.common import EXIT_OK, Output
from acdm.cli.robot_args import add_robot_argument, load_robot
from acdm.errors import ModelError
from acdm.io.mjcf_files import write_mjcf
from acdm.io.urdf_export import write_urdf
from acdm.robots.serial import Robot


def add_parser(sub: argparse._SubParsersAction[argparse.ArgumentParser],
               common: argparse.ArgumentParser) -> None:
    """Register the ``export`` command."""
    p = sub.add_parser("export", parents=[common], help="write URDF and/or MJCF (MuJoCo) files",
                       description="Write the robot as URDF and/or MJCF in SI units (lengths "
                       "converted to metres): a link per module with its mass, centre of mass, "
                       "inertia and visual and collision shapes, joint limits from the module "
                       "ratings. Closed "
                       "chains are written to MJCF as a spanning tree with equality (weld) "
                       "constraints closing the loops and motors on the actuated joints; URDF "
                       "refuses them. Mesh files (STL) are written beside the exported file, "
                       "in meshes/. Give '-' to write to standard output (no meshes).")
    add_robot_argument(p)
    p.add_argument("--urdf", metavar="OUT", help="URDF file to write (.urdf)")
    p.add_argument("--mjcf", metavar="OUT", help="MJCF file to write (.xml)")
    p.set_defaults(run=run)


def _write(target: str, text: str, out: Output) -> str:
    if target == "-":
        out.stdout.write(text)
        return "-"
    path = Path(target)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text, encoding="utf-8")
    return str(path)


def run(args: argparse.Namespace, out: Output) -> int:
    """Export the robot."""
    if not args.urdf and not args.mjcf:
        raise ModelError("give --urdf OUT and/or --mjcf OUT (the files to write)")
    if args.urdf == "-" and args.mjcf == "-":
        raise ModelError("only one of --urdf and --mjcf can write to standard output ('-')")
    robot = load_robot(args)
    texts: dict[str, str] = {}
    if args.urdf:
        texts["urdf"] = robot.to_urdf()  # refuses a closed chain, with the reason
    if args.mjcf:
        texts["mjcf"] = robot.to_mjcf()
    if "-" in (args.urdf, args.mjcf):
        for kind, text in texts.items():
            _write(getattr(args, kind), text, out)
        return EXIT_OK
    written: dict[str, str] = {}
    meshes: list[str] = []
    model = robot.model if isinstance(robot, Robot) else None  # built once, not per file
    for kind, text in texts.items():  # with the mesh files beside each (meshes/)
        if kind == "urdf":
            files = write_urdf(robot.description, args.urdf, model)
        else:  # the text made above: a closed chain's has its assembled keyframe
            files = write_mjcf(robot.description, args.mjcf, model, text=text)
        written[kind] = files[0]
        meshes += [f for f in files[1:] if f not in meshes]
    data = {"robot": robot.name, "files": written, "meshes": meshes, "length_unit": "m",
            "converted_from": robot.units.length, "dof": robot.dof}
    out.emit(data, lambda: "\n".join(
        [f"wrote {kind.upper()}: {path}" for kind, path in written.items()]
        + ([f"wrote {len(meshes)} mesh file(s) in {Path(meshes[0]).parent}"] if meshes else [])))
    return EXIT_OK
