"""``acdm fk FILE --q ...``: forward kinematics."""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING, Any

from acdm.cli.common import EXIT_OK, Output
from acdm.cli.robot_args import (
    add_collision_options,
    add_end_effector_option,
    add_robot_argument,
    collision_robot,
    load_robot,
    parse_q,
)
from acdm.kinematics.forward import fkine_segments
from acdm.report.formatting import pose_text
from acdm.robots.serial import Robot

if TYPE_CHECKING:  # importing acdm.collision at run time would load its kernels
    from acdm.collision import Contact


def add_parser(sub: argparse._SubParsersAction[argparse.ArgumentParser],
               common: argparse.ArgumentParser) -> None:
    """Register the ``fk`` command."""
    p = sub.add_parser("fk", parents=[common], help="forward kinematics: tool pose for q",
                       description="Print the tool pose (4×4, robot length unit) for joint "
                       "values q (rad for R joints unless --deg; length unit for D joints).")
    add_robot_argument(p)
    p.add_argument("--q", required=True, metavar="VALUES",
                   help='joint values, e.g. "0, 0.2, pi/2, 0, 0, 0"')
    p.add_argument("--deg", action="store_true", help="rotary joint values are in degrees")
    p.add_argument("--all", action="store_true", help="also print every module's output frame")
    add_collision_options(p, "also check self-collision (the adjacent rule) and obstacles "
                          "at q, with coal: colliding pairs and the closest ones")
    p.add_argument("--modes", choices=("nearest", "all"), default="nearest",
                   help="closed chains: 'all' seeks every real assembly mode (the exact "
                   "polynomial of a planar 3-RPR, else random starts until no new one "
                   "appears); default: the mode nearest the reference assembly")
    add_end_effector_option(p)
    p.set_defaults(run=run)


def run(args: argparse.Namespace, out: Output) -> int:
    """Compute and print the pose(s)."""
    robot = load_robot(args)
    if args.collisions:
        robot, obstacles = collision_robot(args, robot)
    if not isinstance(robot, Robot):  # closed chains: acdm.cli.closed_chain
        from acdm.cli.closed_chain import run_fk

        return run_fk(robot, args, out)
    kinds = tuple(lim.kind for lim in robot.limits)
    q = parse_q(args.q, robot.dof, degrees=args.deg, kinds=kinds)
    ees = [args.ee] if args.ee is not None else (
        [None] if len(robot.end_effectors) == 1 else list(robot.end_effectors))
    poses = {str(ee or robot.end_effectors[0]): robot.fkine(q, ee) for ee in ees}
    frames = fkine_segments(robot.model, q) if args.all else None
    data = {"q": q.tolist(), "length_unit": robot.units.length,
            "tool": {k: v.tolist() for k, v in poses.items()}}
    names = ["base", *(seg.name for seg in robot.model.segments)]  # N2.1, N2.2: parts
    if frames is not None:
        data["frames"] = {n: f.tolist() for n, f in zip(names, frames, strict=True)}
    contacts = robot.collisions(q, obstacles=obstacles) if args.collisions else None
    if contacts is not None:
        data["collisions"] = _collision_data(contacts)

    def text() -> str:
        lines = [f"q = {q.tolist()} (rad / {robot.units.length})"]
        for name, T in poses.items():
            lines += [f"tool pose of {name} ({robot.units.length}):", pose_text(T)]
        if frames is not None:
            for n, F in zip(names, frames, strict=True):
                lines += [f"frame after {n}:", pose_text(F)]
        if contacts is not None:
            lines += _collision_text(contacts, robot.units.length)
        return "\n".join(lines)

    out.emit(data, text)
    return EXIT_OK


def _collision_data(contacts: tuple[Contact, ...]) -> dict[str, Any]:
    hits = [c for c in contacts if c.colliding]
    return {"in_collision": bool(hits), "checked_pairs": len(contacts),
            "colliding": [{"a": c.a, "b": c.b, "distance": c.distance} for c in hits],
            "closest": [{"a": c.a, "b": c.b, "distance": c.distance}
                        for c in contacts if not c.colliding][:5]}


def _collision_text(contacts: tuple[Contact, ...], unit: str) -> list[str]:
    hits = [c for c in contacts if c.colliding]
    if not contacts:
        return ["collisions: no pairs to check (no collision shapes two joints apart)"]
    if not hits:
        c = contacts[0]
        return [f"collisions: none among {len(contacts)} checked pairs; closest: {c.a} – {c.b}"
                f" at {c.distance:.4g} {unit}"]
    lines = [f"IN COLLISION: {len(hits)} of {len(contacts)} checked pairs:"]
    lines += [f"  {c.a} – {c.b}: penetration {-c.distance:.4g} {unit}" if c.distance < 0
              else f"  {c.a} – {c.b}: touching" for c in hits]
    return lines
