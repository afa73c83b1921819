"""``acdm torque FILE --q ...``: static joint torques against the module ratings.

Exit codes: 0 every joint with known ratings is within its rated torque (force for D
joints); 1 some joint exceeds its rated torque (the table marks it); 2 bad input.
Joints whose module type is unknown are listed as ``unknown`` and do not fail.
A closed chain (:mod:`acdm.cli.closed_dynamics`) takes its actuated values: the
actuators' static forces hold the module masses and the payload.
"""

from __future__ import annotations

import argparse
import math
from typing import Any

from acdm.cli.common import EXIT_FAILED, EXIT_OK, Output
from acdm.cli.robot_args import add_end_effector_option, add_robot_argument, load_robot, parse_q
from acdm.dynamics.bodies import GRAVITY, Payload
from acdm.dynamics.payload import MaxPayload, parse_mass
from acdm.dynamics.ratings import RatingReport
from acdm.errors import ModelError
from acdm.exact import parse_real
from acdm.report.formatting import numeric, table
from acdm.robots.closed import ParallelRobot
from acdm.robots.serial import Robot

__all__ = ["add_parser", "add_payload_options", "payload_from_args", "run", "vector3"]


def add_payload_options(p: argparse.ArgumentParser) -> None:
    """``--payload``, ``--payload-com`` and ``--gravity``."""
    p.add_argument("--payload", metavar="MASS", default="0",
                   help='payload mass at the tool: "5kg", "5 kg", "500 g" or "5" (kg); default 0')
    p.add_argument("--payload-com", metavar="XYZ", default="0 0 0",
                   help='payload centre in the tool frame, robot length unit (e.g. "0 0 50")')
    p.add_argument("--gravity", metavar="XYZ", default=None,
                   help="gravity in the base frame, m/s² (default: 0 0 -9.80665)")


def vector3(text: str, what: str) -> tuple[float, float, float]:
    """Three numbers from ``"0, 0, 50"`` or ``"0 0 50"`` (safe number reader)."""
    items = [t for t in text.replace(",", " ").split() if t]
    if len(items) != 3:
        raise ModelError(f"{what} needs 3 numbers (x y z), got {len(items)}: {text!r}")
    values = []
    for i, item in enumerate(items):
        try:
            values.append(float(parse_real(item)))
        except Exception as exc:  # ParseError: say which value
            raise ModelError(f"{what} value {i + 1} ({item!r}) is not a number: {exc}") from None
    return values[0], values[1], values[2]


def payload_from_args(args: argparse.Namespace, robot: Robot) -> Payload:
    """The payload of ``--payload``/``--payload-com``/``--ee``."""
    mass = parse_mass(args.payload)
    com = vector3(args.payload_com, "--payload-com")
    if mass > 0 and not robot.model.is_serial and args.ee is None:
        raise ModelError(f"this robot is a tree with end effectors "
                         f"{', '.join(robot.end_effectors)}; say which one carries the "
                         "payload with --ee")
    return Payload(mass, com, args.ee)


def gravity_from_args(args: argparse.Namespace) -> tuple[float, float, float]:
    """``--gravity`` or the default."""
    return GRAVITY if args.gravity is None else vector3(args.gravity, "--gravity")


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


def _fmt(value: float | None, digits: int = 4) -> str:
    return "?" if value is None else numeric(value, digits)


def _capacity_text(cap: MaxPayload, unit: str) -> str:
    def one(mass: float | None, joint: str | None, which: str) -> str:
        if mass is None:
            return f"none within {which} (exceeded without payload)"
        if math.isinf(mass):
            return f"unbounded within {which} (no joint torque depends on it)"
        return f"{numeric(mass, 4)} kg within {which} (limited by {joint})"

    centre = ", ".join(numeric(v, 4) for v in cap.com)
    return (f"max payload at this pose (centre ({centre}) {unit} in the tool frame): "
            f"{one(cap.rated, cap.rated_joint, 'rated')}; {one(cap.peak, cap.peak_joint, 'peak')}")


def _report_text(robot: Robot | ParallelRobot, report: RatingReport, caps: dict[str, MaxPayload],
                 payload: Payload, q: list[float]) -> str:
    unit = robot.units.length
    head = ["joint", "torque", "rated", "peak", "margin", "margin %", "status"]
    rows = []
    for j in report.joints:
        frac = j.margin_fraction
        mark = "" if j.status in ("ok", "unknown") else "  <-- " + j.status.upper()
        rows.append([j.name, f"{numeric(j.torque, 5)} {j.unit}", _fmt(j.rated), _fmt(j.peak),
                     _fmt(j.margin), "?" if frac is None else f"{100 * frac:.1f}%",
                     j.status + mark])
    centre = ", ".join(numeric(v, 4) for v in payload.com)
    lines = [f"{robot.name}: static gravity torques at q = {[round(v, 6) for v in q]}",
             f"payload {numeric(payload.mass, 4)} kg at ({centre}) {unit} in the tool frame",
             "", table(head, rows), ""]
    for ee, cap in caps.items():
        prefix = f"[{ee}] " if len(caps) > 1 else ""
        lines.append(prefix + _capacity_text(cap, unit))
    if report.unknown:
        lines.append(f"ratings unknown (no module type): {', '.join(report.unknown)}")
    if report.ok:
        lines.append("verdict: OK, every joint within its rated torque")
    else:
        lines.append(f"verdict: FAIL, over rated torque: {', '.join(report.failing)}")
    return "\n".join(lines)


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
        "gravity": list(gravity), **report.to_dict(),
        "max_payload": {ee: cap.to_dict() for ee, cap in caps.items()}}
    out.emit(data, lambda: _report_text(robot, report, caps, payload, q.tolist()))
    return EXIT_OK if report.ok else EXIT_FAILED
