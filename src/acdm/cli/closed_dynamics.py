"""The closed-chain side of ``acdm torque`` and ``acdm simulate``.

Both take the *actuated* joint values (``ParallelRobot.actuated`` order, as ``acdm fk``):
the mechanism is assembled by forward kinematics (the mode nearest the reference
assembly, then by continuity along a motion), and the actuator forces come from the
closed-chain statics and dynamics (:mod:`acdm.parallel.dynamics`: every module's mass,
the payload at the tool). Passive joints carry no force; their ranges and speeds are
checked along a motion like the actuated joints'.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from acdm.cli.common import EXIT_FAILED, EXIT_OK, Output, show_progress
from acdm.cli.robot_args import parse_q
from acdm.dynamics.bodies import Payload
from acdm.dynamics.payload import parse_mass
from acdm.errors import ModelError
from acdm.robots.closed import ParallelRobot

__all__ = ["run_simulate", "run_torque"]


def _actuated(robot: ParallelRobot, text: str, args: argparse.Namespace, what: str) -> Any:
    kinds = dict(zip(robot.joint_names, robot.model.joint_kinds, strict=True))
    try:
        return parse_q(text, robot.dof, degrees=args.deg,
                       kinds=tuple(kinds[n] for n in robot.actuated))
    except ModelError as exc:
        raise ModelError(f"{what}: {exc} (the actuated joints {', '.join(robot.actuated)})") \
            from None


def _payload(robot: ParallelRobot, args: argparse.Namespace) -> Payload:
    from acdm.cli.loads import vector3

    mass = parse_mass(args.payload)
    com = vector3(args.payload_com, "--payload-com")
    if mass > 0 and len(robot.end_effectors) > 1 and args.ee is None:
        raise ModelError(f"this robot has end effectors {', '.join(robot.end_effectors)}; say "
                         "which one carries the payload with --ee")
    return robot.dynamics.payload(mass, com, args.ee)


def run_torque(robot: ParallelRobot, args: argparse.Namespace, out: Output) -> int:
    """``acdm torque`` on a closed chain."""
    from acdm.cli.loads import gravity_from_args, report_text

    q_act = _actuated(robot, args.q, args, "--q")
    fk = robot.fkine(q_act)
    if not fk.success:
        raise ModelError(f"{robot.name} cannot be assembled at these actuated values: "
                         f"{fk.reason}")
    payload = _payload(robot, args)
    gravity = gravity_from_args(args)
    report = robot.torque_report(fk.q, payload=payload, gravity=gravity)
    ee = str(payload.end_effector)
    cap = robot.dynamics.max_payload(fk.q, robot.limits, payload.com, ee, gravity)
    data: dict[str, Any] = {
        "robot": robot.name, "q_actuated": q_act.tolist(), "actuated": list(robot.actuated),
        "q": fk.q.tolist(), "length_unit": robot.units.length,
        "payload": {"mass_kg": payload.mass, "com": list(payload.com), "end_effector": ee},
        "gravity_m_s2": list(gravity), **report.to_dict(units_in_keys=True),
        "max_payload": {ee: cap.to_dict()}}

    def text() -> str:
        head = (f"assembled at q_actuated = {q_act.tolist()} ({', '.join(robot.actuated)}); "
                f"passive joints carry no torque\n")
        return head + report_text(robot, report, {ee: cap}, payload, fk.q.tolist())

    out.emit(data, text)
    return EXIT_OK if report.ok else EXIT_FAILED


def run_simulate(robot: ParallelRobot, args: argparse.Namespace, out: Output) -> int:
    """``acdm simulate`` on a closed chain (a joint-space motion of the actuated joints)."""
    from acdm.cli.loads import gravity_from_args
    from acdm.cli.simulate_text import plot_title, summary_text
    from acdm.motion.closed import actuated_trajectory, simulate_closed
    from acdm.motion.csv_out import write_csv
    from acdm.viz.animation import animate
    from acdm.viz.joint_plots import plot_joints

    if args.cartesian:
        raise ModelError("--cartesian moves a serial robot's tool; a closed chain moves its "
                         "actuated joints: give --from and --to as actuated values "
                         f"({', '.join(robot.actuated)})")
    payload = _payload(robot, args)
    gravity = gravity_from_args(args)
    progress = show_progress(args, out)
    q0 = _actuated(robot, args.start, args, "--from")
    q1 = _actuated(robot, args.goal, args, "--to")
    traj = actuated_trajectory(robot.mechanism, q0, q1, profile=args.profile, rate=args.rate,
                               duration=args.duration, accel=args.accel)
    res = simulate_closed(robot.mechanism, traj, payload=payload, gravity=gravity,
                          torque_limit=args.torque_limit, end_effector=args.ee,
                          progress=progress)
    outdir = Path(args.output)
    files = [write_csv(res, outdir / "trajectory.csv")]
    if len(res.trajectory):
        shown = res.select(robot.model.actuated_joints)  # the passive ones are in the CSV
        files.append(plot_joints(shown, outdir / "joints.png",
                                 title=f"{robot.name} (actuated joints): " + plot_title(res)))
        files.append(animate(robot, res.trajectory.t, res.trajectory.q, outdir / "motion.gif",
                             max_frames=args.frames, progress=progress))
    data = {"robot": robot.name, **res.summary(), "actuated": list(robot.actuated),
            "payload": {"mass_kg": payload.mass, "com": list(payload.com)},
            "files": [str(f) for f in files]}
    out.emit(data, lambda: summary_text(robot, res, files, payload.mass, False, args.rate))
    return EXIT_OK if res.ok else EXIT_FAILED
