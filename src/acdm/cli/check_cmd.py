"""``acdm check FILE``: validate a robot file or a module catalog file."""

from __future__ import annotations

import argparse
from collections.abc import Mapping

import numpy as np

from acdm.catalog import builtin_catalog, load_catalog
from acdm.catalog.cobra_schema import INFINITE_KEYS
from acdm.cli.closed_chain import check_data
from acdm.cli.common import EXIT_OK, Output
from acdm.cli.robot_args import add_collision_options, collision_robot
from acdm.collision.survey import CollisionSurvey, survey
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
    add_collision_options(p, "also sample the joint space and report the share of "
                          "configurations in collision (itself, or an obstacle)")
    p.add_argument("--samples", type=int, default=100_000, metavar="N",
                   help="configurations to sample with --collisions (default 100000)")
    p.add_argument("--seed", type=int, default=0, help="random seed of the samples")
    p.add_argument("--progress", action=argparse.BooleanOptionalAction, default=None,
                   help="progress bar on standard error (default: when it is a terminal)")
    p.set_defaults(run=run)


def run(args: argparse.Namespace, out: Output) -> int:
    """Check ``args.file`` and print what it holds."""
    doc = load_document(args.file, error=FileError, infinite_keys=INFINITE_KEYS)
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
        if args.collisions:
            serial, obstacles = collision_robot(args, robot)
            found = survey(serial.collision_model(obstacles), serial.qlim,
                           samples=args.samples, seed=args.seed, progress=args.progress)
            home = bool(serial.in_collision(np.zeros(serial.dof), obstacles=obstacles))
            data["collisions"] = {
                "samples": found.samples, "colliding": found.colliding, "share": found.share,
                "seed": found.seed, "home_in_collision": home,
                "pairs": [{"a": a, "b": b, "count": n} for (a, b), n in found.pairs]}
            extra = _survey_text(found, home)
        if isinstance(robot, ParallelRobot):  # closed chains: acdm.cli.closed_chain
            closed, extra = check_data(robot)
            data.update(closed)
        out.emit(data, lambda: (
            f"ok: robot {robot.name!r}: {robot.expression}\n"
            f"  {robot.description.dof} {'joints' if isinstance(robot, ParallelRobot) else 'DOF'}, "
            f"{len(robot.instances)} instances, "
            f"lengths in {robot.units.length}" + (f"\n{extra}" if extra else "")))
        return EXIT_OK
    catalog = load_catalog(args.file)
    builtin = set(builtin_catalog().names)
    user = [name for name in catalog.names if name not in builtin or
            catalog[name] != builtin_catalog()[name]]
    unusable = {t.name: t.defect for t in catalog if t.defect}
    data = {"valid": True, "kind": "catalog", "types": list(catalog.names), "user_types": user,
            "unusable": unusable}
    out.emit(data, lambda: "\n".join([
        f"ok: catalog {args.file}: {len(user)} user module type(s): {', '.join(user)}",
        f"  merged over the built-in catalog: {len(catalog.names)} types in all",
        *(f"  unusable: {name}: {why}" for name, why in unusable.items())]))
    return EXIT_OK


def _survey_text(found: CollisionSurvey, home: bool) -> str:
    lines = [f"  collisions: {found.share:.1%} of {found.samples} sampled configurations "
             f"(seed {found.seed}) collide; q = 0 {'collides' if home else 'is free'}"]
    for (a, b), n in found.pairs[:5]:
        lines.append(f"    {a} – {b}: in {n / found.samples:.1%} of the samples")
    return "\n".join(lines)
