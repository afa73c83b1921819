"""``acdm check FILE``: validate any file acdm reads, each against its own schema.

The kind is told by the file: a ``.urdf`` (or ``.xml``) file is a URDF; a ``.csv`` file
a D-H table; a YAML/JSON file is a robot file when it has ``expression``, a design task
when it has ``targets``, a D-H table when it has ``joints``, a design inventory when its
``modules`` are counts (or it has ``dof``/``module_count``), and a module catalog when
its ``modules`` are module types, or a list of modules with a ``header`` (a CoBRA /
Timor module database, :mod:`acdm.cli.check_catalog`).
"""

from __future__ import annotations

import argparse
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from acdm.catalog.cobra_schema import INFINITE_KEYS
from acdm.catalog.loader import is_cobra
from acdm.catalog.portable import is_portable, shipped_set
from acdm.cli import check_task
from acdm.cli.check_catalog import check_catalog
from acdm.cli.closed_chain import check_data
from acdm.cli.common import EXIT_OK, Output, add_progress_option, show_progress
from acdm.cli.robot_args import add_collision_options, collision_robot, load_robot
from acdm.collision.survey import CollisionSurvey, survey
from acdm.documents.yamlsource import load_document
from acdm.errors import FileError
from acdm.robots.closed import ParallelRobot

KINDS = ("robot", "catalog", "inventory", "task", "dh-table", "urdf", "cobra-task")
_INVENTORY_KEYS = ("dof", "module_count", "tool_surface", "base", "count")


def add_parser(sub: argparse._SubParsersAction[argparse.ArgumentParser],
               common: argparse.ArgumentParser) -> None:
    """Register the ``check`` command."""
    p = sub.add_parser("check", parents=[common], help="validate any file acdm reads",
                       description="Validate a robot file, a module catalog, a design "
                       "inventory or task, a D-H table or a URDF file, each against its "
                       "own schema (the kind is told by the file; --kind names it). Exit 0 "
                       "when valid, 2 with the key path and line of the first fault.")
    p.add_argument("file", help="the file (.yaml, .yml, .json, .csv or .urdf), or the name "
                   "of a module set that ships with acdm (acdm:improv)")
    p.add_argument("--kind", choices=KINDS, default=None,
                   help="what the file is (default: told by its suffix and keys)")
    p.add_argument("--convention", choices=("standard", "modified"), default=None,
                   help="D-H tables: the convention, when the table does not say")
    p.add_argument("--package-path", action="append", default=[], metavar="DIR",
                   help="URDF files: folder to look up package:// meshes in (repeatable; "
                   "before ROS_PACKAGE_PATH)")
    add_collision_options(p, "robot files: also sample the joint space and report the share "
                          "of configurations in collision (itself, or an obstacle)")
    p.add_argument("--samples", type=int, default=100_000, metavar="N",
                   help="configurations to sample with --collisions (default 100000)")
    p.add_argument("--seed", type=int, default=0, help="random seed of the samples")
    check_task.add_options(p)
    add_progress_option(p)
    p.set_defaults(run=run)


def file_kind(path: str) -> str:
    """What ``path`` holds (one of :data:`KINDS`), from its suffix and top-level keys.

    Raises:
        FileError: a YAML/JSON file that is none of them (with what each kind has).
    """
    suffix = Path(path).suffix.lower()
    if suffix in (".urdf", ".xml"):
        return "urdf"
    if suffix == ".csv":
        return "dh-table"
    doc = load_document(path, error=FileError, infinite_keys=INFINITE_KEYS)
    data = doc.data if isinstance(doc.data, Mapping) else {}
    if "expression" in data:
        return "robot"
    if check_task.is_cobra_task(data):
        return "cobra-task"
    if "targets" in data:
        return "task"
    if "joints" in data:
        return "dh-table"
    if is_cobra(data):
        return "catalog"
    modules = data.get("modules")
    if modules is None and "count" in data:  # every type of its catalogs, N of each
        return "inventory"
    if isinstance(modules, Mapping):
        counts = all(isinstance(v, int) or (isinstance(v, Mapping) and "count" in v)
                     for v in modules.values())
        if any(k in data for k in _INVENTORY_KEYS) or (modules and counts):
            return "inventory"
        return "catalog"
    raise FileError("not a file acdm reads: a robot file has 'expression', a module "
                    "catalog or a design inventory has 'modules' (a CoBRA module database: "
                    "a list of modules with a 'header'), a design task has "
                    "'targets' (a CoBRA task: a 'header' with 'taskID', and 'goals' or "
                    "'constraints'), a D-H table has 'joints' (or is a .csv file), a URDF "
                    "is a .urdf file", path=doc.path)


def run(args: argparse.Namespace, out: Output) -> int:
    """Check ``args.file`` and print what it holds."""
    if is_portable(args.file) and not Path(args.file).exists():  # a shipped set's name
        args.file = str(shipped_set(args.file, path=args.file, error=FileError))
    kind = args.kind or file_kind(args.file)
    if kind == "cobra-task" or getattr(args, "solution", None) is not None:
        if kind != "cobra-task":
            raise FileError(f"--solution needs a CoBRA task file; {args.file} is a {kind} "
                            "file", path=args.file)
        return check_task.run(args, out)  # CoBRA tasks and solutions: acdm.cli.check_task
    data, text = _CHECKS[kind](args, out)
    out.emit({"valid": True, "kind": kind, **data}, lambda: text)
    return EXIT_OK


def _robot(args: argparse.Namespace, out: Output) -> tuple[dict[str, Any], str]:
    robot = load_robot(args)
    data: dict[str, Any] = {
        "name": robot.name, "expression": str(robot.expression), "dof": robot.description.dof,
        "instances": [
            {"name": i.name, "kind": i.kind.value,
             "type": i.module_type.name if i.module_type else None,
             "explicit_dh": i.dh is not None}
            for i in robot.instances
        ],
        "units": {"length": robot.units.length, "angle": robot.units.angle},
    }
    extra = ""
    if getattr(args, "collisions", False):
        serial, obstacles = collision_robot(args, robot)
        found = survey(serial.collision_model(obstacles), serial.qlim, samples=args.samples,
                       seed=args.seed, progress=show_progress(args, out))
        home = bool(serial.in_collision(np.zeros(serial.dof), obstacles=obstacles))
        data["collisions"] = {
            "samples": found.samples, "colliding": found.colliding, "share": found.share,
            "seed": found.seed, "home_in_collision": home,
            "pairs": [{"a": a, "b": b, "count": n} for (a, b), n in found.pairs]}
        extra = _survey_text(found, home)
    if isinstance(robot, ParallelRobot):  # closed chains: acdm.cli.closed_chain
        closed, extra = check_data(robot)
        data.update(closed)
    closed_chain = isinstance(robot, ParallelRobot)
    text = (f"ok: robot {robot.name!r}: {robot.expression}\n"
            f"  {robot.description.dof} {'joints' if closed_chain else 'DOF'}, "
            f"{len(robot.instances)} instances, lengths in {robot.units.length}"
            + (f"\n{extra}" if extra else ""))
    return data, text


def _survey_text(found: CollisionSurvey, home: bool) -> str:
    lines = [f"  collisions: {found.share:.1%} of {found.samples} sampled configurations "
             f"(seed {found.seed}) collide; q = 0 {'collides' if home else 'is free'}"]
    for (a, b), n in found.pairs[:5]:
        lines.append(f"    {a} – {b}: in {n / found.samples:.1%} of the samples")
    return "\n".join(lines)


def _catalog(args: argparse.Namespace, _: Output) -> tuple[dict[str, Any], str]:
    return check_catalog(args)


def _inventory(args: argparse.Namespace, _: Output) -> tuple[dict[str, Any], str]:
    from acdm.design.inventory import load_inventory

    inv = load_inventory(args.file, allow_paths=getattr(args, "allow_path", None) or ())
    stock = [{"type": s.type, "kind": s.kind, "count": s.count, "surfaces": list(s.surfaces)}
             for s in inv.stock]
    text = (f"ok: design inventory {inv.name!r}: {sum(s.count for s in inv.stock)} modules "
            f"of {len(inv.stock)} types ({', '.join(f'{s.count}× {s.type}' for s in inv.stock)})"
            f"\n  dof {inv.dof[0]}..{inv.dof[1]}, modules {inv.modules[0]}..{inv.modules[1]}, "
            f"lengths in {inv.length_unit}"
            + (f"\n  trees of {inv.arms} arms" if inv.arms > 1 else "")
            + (f"\n  parallel mechanisms of {', '.join(map(str, inv.parallel.legs))} legs, "
               f"{inv.parallel.leg_modules[0]}..{inv.parallel.leg_modules[1]} modules each"
               if inv.parallel is not None else ""))
    return {"name": inv.name, "stock": stock, "dof": list(inv.dof),
            "module_count": list(inv.modules), "length_unit": inv.length_unit}, text


def _task(args: argparse.Namespace, _: Output) -> tuple[dict[str, Any], str]:
    from acdm.design.task import load_task

    task = load_task(args.file, allow_paths=getattr(args, "allow_path", None) or ())
    text = (f"ok: design task {task.name!r}: {len(task.targets)} targets, objectives "
            f"{', '.join(task.objectives)}\n  payload {task.payload_kg:g} kg, lengths in "
            f"{task.length_unit}")
    return {"name": task.name, "targets": [t.name for t in task.targets],
            "objectives": list(task.objectives), "payload_kg": task.payload_kg,
            "length_unit": task.length_unit}, text


def _dh_table(args: argparse.Namespace, _: Output) -> tuple[dict[str, Any], str]:
    from acdm.io.dh_import import import_dh_table

    description = import_dh_table(args.file, convention=args.convention)
    text = (f"ok: D-H table {args.file}: {description.dof} joints, robot "
            f"{description.name!r}: {description.expression}")
    return {"name": description.name, "dof": description.dof,
            "expression": str(description.expression)}, text


def _urdf(args: argparse.Namespace, _: Output) -> tuple[dict[str, Any], str]:
    from acdm.io.urdf_import import import_urdf

    result = import_urdf(args.file, mimic="free", package_paths=args.package_path)
    d = result.description
    notes = "".join(f"\n  note: {n}" for n in result.notes)
    frames = f" and {len(result.frames)} frame(s)" if result.frames else ""
    text = (f"ok: URDF {args.file}: robot {d.name!r}, {d.dof} joints, "
            f"{len(result.links)} links{frames}{notes}")
    return {"name": d.name, "dof": d.dof, "links": len(result.links),
            "frames": [f.name for f in result.frames],
            "expression": str(d.expression), "notes": list(result.notes)}, text


_CHECKS = {"robot": _robot, "catalog": _catalog, "inventory": _inventory, "task": _task,
           "dh-table": _dh_table, "urdf": _urdf}
