"""``acdm fk FILE --q ...``: forward kinematics."""

from __future__ import annotations

import argparse

from acdm.cli.closed_chain import run_fk
from acdm.cli.common import EXIT_OK, Output
from acdm.cli.robot_args import add_end_effector_option, add_robot_argument, load_robot, parse_q
from acdm.report.formatting import pose_text
from acdm.robots.closed import ParallelRobot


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
    p.add_argument("--modes", choices=("nearest", "all"), default="nearest",
                   help="closed chains: 'all' seeks every real assembly mode (the exact "
                   "polynomial of a planar 3-RPR, else random starts until no new one "
                   "appears); default: the mode nearest the reference assembly")
    add_end_effector_option(p)
    p.set_defaults(run=run)


def run(args: argparse.Namespace, out: Output) -> int:
    """Compute and print the pose(s)."""
    robot = load_robot(args)
    if isinstance(robot, ParallelRobot):  # closed chains: acdm.cli.closed_chain
        return run_fk(robot, args, out)
    kinds = tuple(lim.kind for lim in robot.limits)
    q = parse_q(args.q, robot.dof, degrees=args.deg, kinds=kinds)
    ees = [args.ee] if args.ee is not None else (
        [None] if len(robot.end_effectors) == 1 else list(robot.end_effectors))
    poses = {str(ee or robot.end_effectors[0]): robot.fkine(q, ee) for ee in ees}
    frames = robot.fkine_all(q) if args.all else None
    data = {"q": q.tolist(), "length_unit": robot.units.length,
            "tool": {k: v.tolist() for k, v in poses.items()}}
    if frames is not None:
        names = ["base", *(i.name for i in robot.instances)]
        data["frames"] = {n: f.tolist() for n, f in zip(names, frames, strict=True)}

    def text() -> str:
        lines = [f"q = {q.tolist()} (rad / {robot.units.length})"]
        for name, T in poses.items():
            lines += [f"tool pose of {name} ({robot.units.length}):", pose_text(T)]
        if frames is not None:
            names = ["base", *(i.name for i in robot.instances)]
            for n, F in zip(names, frames, strict=True):
                lines += [f"frame after {n}:", pose_text(F)]
        return "\n".join(lines)

    out.emit(data, text)
    return EXIT_OK
