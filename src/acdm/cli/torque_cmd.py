"""``acdm torque FILE --q ...``: static joint torques against the module ratings.

Exit codes: 0 every joint with known ratings is within its rated torque (force for D
joints); 1 some joint exceeds its rated torque (the table marks it); 2 bad input.
Joints whose module type is unknown are listed as ``unknown`` and do not fail.
A closed chain (:mod:`acdm.cli.closed_dynamics`) takes its actuated values: the
actuators' static forces hold the module masses and the payload.
"""

from __future__ import annotations

import argparse
from typing import Any

from acdm.cli.common import EXIT_FAILED, EXIT_OK, Output
from acdm.cli.loads import (
    add_payload_options,
    gravity_from_args,
    payload_from_args,
    report_text,
)
from acdm.cli.robot_args import add_end_effector_option, add_robot_argument, load_robot, parse_q
from acdm.robots.closed import ParallelRobot

__all__ = ["add_parser", "run"]


def add_parser(sub: argparse._SubParsersAction[argparse.ArgumentParser],
               common: argparse.ArgumentParser) -> None:
    """Register the ``torque`` command."""
    p = sub.add_parser(
        "torque", parents=[common], help="static joint torques vs the module ratings",
        description="Print the static gravity torque (force for D joints) each joint must "
        "exert to hold the pose q with a payload, against the modules' rated and peak "
        "values, and the largest payload the pose can hold. Exit 0 if every joint is "
        "within its rated torque, 1 if any exceeds it, 2 on bad input.")
    add_robot_argument(p)
    p.add_argument("--q", required=True, metavar="VALUES",
                   help='joint values, e.g. "0, 0.2, pi/2, 0, 0, 0" (a closed chain: its '
                   'actuated joints, as for acdm fk)')
    p.add_argument("--deg", action="store_true", help="rotary joint values are in degrees")
    add_payload_options(p)
    add_end_effector_option(p)
    p.set_defaults(run=run)


def run(args: argparse.Namespace, out: Output) -> int:
    """Compute and print the torques."""
    loaded = load_robot(args)
    if isinstance(loaded, ParallelRobot):
        from acdm.cli.closed_dynamics import run_torque

        return run_torque(loaded, args, out)
    robot = loaded
    kinds = tuple(lim.kind for lim in robot.limits)
    q = parse_q(args.q, robot.dof, degrees=args.deg, kinds=kinds)
    payload = payload_from_args(args, robot)
    gravity = gravity_from_args(args)
    report = robot.torque_report(q, payload=payload, gravity=gravity)
    ees: list[str | None] = ([args.ee] if args.ee is not None or robot.model.is_serial
                             else list(robot.end_effectors))
    caps = {str(ee or robot.end_effectors[0]):
            robot.max_payload(q, payload.com, end_effector=ee, gravity=gravity) for ee in ees}
    data: dict[str, Any] = {
        "robot": robot.name, "q": q.tolist(), "length_unit": robot.units.length,
        "payload": {"mass_kg": payload.mass, "com": list(payload.com),
                    "end_effector": payload.end_effector},
        "gravity_m_s2": list(gravity), **report.to_dict(units_in_keys=True),
        "max_payload": {ee: cap.to_dict() for ee, cap in caps.items()}}
    out.emit(data, lambda: report_text(robot, report, caps, payload, q.tolist()))
    return EXIT_OK if report.ok else EXIT_FAILED
