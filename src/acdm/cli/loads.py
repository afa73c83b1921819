"""What ``acdm torque`` and ``acdm simulate`` share: the payload and gravity options and
the torque report's text, for serial robots, trees and closed chains alike."""

from __future__ import annotations

import argparse
import math

from acdm.dynamics.bodies import GRAVITY, Payload
from acdm.dynamics.payload import MaxPayload, parse_mass
from acdm.dynamics.ratings import RatingReport
from acdm.errors import ModelError, quote, shorten
from acdm.exact import parse_input
from acdm.report.formatting import numeric, table
from acdm.robots.closed import ParallelRobot
from acdm.robots.serial import Robot

__all__ = ["add_payload_options", "gravity_from_args", "payload_from_args", "report_text",
           "vector3"]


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
        raise ModelError(f"{what} needs 3 numbers (x y z), got {len(items)}: {quote(text)}")
    values = []
    for i, item in enumerate(items):
        try:
            values.append(float(parse_input(item)))
        except Exception as exc:  # ParseError: say which value
            raise ModelError(f"{what} value {i + 1} ({quote(item)}) is not a number: "
                             f"{shorten(str(exc), 200)}") from None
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


def report_text(robot: Robot | ParallelRobot, report: RatingReport, caps: dict[str, MaxPayload],
                 payload: Payload, q: list[float]) -> str:
    """The torque table, the payload capacities and the verdict, as text."""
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
