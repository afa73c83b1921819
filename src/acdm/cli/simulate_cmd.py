"""``acdm simulate FILE --from ... --to ... -o OUT``: simulate a point-to-point motion.

Writes ``OUT/trajectory.csv`` (t, q, q̇, q̈, τ per joint, tool pose), ``OUT/joints.png``
(joint values, speeds and torques against their limits) and ``OUT/motion.gif`` (an
animated stick figure), and prints a summary. Exit codes: 0 every sample within the
ranges, speed limits and torque ratings (and, with ``--cartesian``, every sample
solved); 1 some sample fails (the summary names the first); 2 bad input.

With ``--cartesian`` the tool moves on a straight line (orientation by slerp) and each
sample is solved by IK from the previous one. ``--from``/``--to`` are then joint
vectors (converted to tool poses by forward kinematics; the IK starts from the
``--from`` vector and may reach the goal pose in another configuration than the
``--to`` vector) or poses written ``"pose: x y z roll pitch yaw"`` (robot length unit;
rad, or degrees with ``--deg``; fixed-axis roll-pitch-yaw), in which case the IK
starts from ``q = 0``.

A closed chain (:mod:`acdm.cli.closed_dynamics`) moves its actuated joints: ``--from``
and ``--to`` are actuated values; every sample is assembled by FK from the previous one
and the actuator forces come from the closed-chain dynamics.
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from acdm.cli.common import EXIT_FAILED, EXIT_OK, Output, add_progress_option, show_progress
from acdm.cli.loads import add_payload_options, gravity_from_args, payload_from_args
from acdm.cli.robot_args import add_end_effector_option, add_robot_argument, load_robot, parse_q
from acdm.cli.simulate_text import plot_title, summary_text
from acdm.errors import ModelError
from acdm.exact import parse_input
from acdm.kinematics.transforms import pose
from acdm.robots.closed import ParallelRobot
from acdm.robots.serial import Robot
from acdm.viz.animation import MAX_FRAMES

__all__ = ["add_parser", "run"]


def add_parser(sub: argparse._SubParsersAction[argparse.ArgumentParser],
               common: argparse.ArgumentParser) -> None:
    """Register the ``simulate`` command."""
    p = sub.add_parser(
        "simulate", parents=[common], help="simulate a motion: CSV, plots, GIF, verdict",
        description="Simulate a point-to-point motion (joint space, or a straight tool line "
        "with --cartesian), check every sample against the joint ranges, speed limits and "
        "torque ratings (inverse dynamics with the payload), and write trajectory.csv, "
        "joints.png and motion.gif into the output directory. Exit 0 if every sample "
        "passes, 1 if any fails, 2 on bad input.")
    add_robot_argument(p)
    p.add_argument("--from", dest="start", required=True, metavar="VALUES",
                   help='start joint values, e.g. "0, 0.2, pi/2, 0, 0, 0" (with --cartesian '
                   'also "pose: x y z roll pitch yaw")')
    p.add_argument("--to", dest="goal", required=True, metavar="VALUES",
                   help="goal joint values (or a pose with --cartesian)")
    p.add_argument("--deg", action="store_true", help="angles are in degrees")
    p.add_argument("--cartesian", action="store_true",
                   help="move the tool on a straight line (IK sample by sample)")
    p.add_argument("--profile", choices=("quintic", "trapezoidal"), default="quintic",
                   help="time profile (default: quintic)")
    p.add_argument("--rate", type=float, default=100.0, metavar="HZ",
                   help="samples per second (default: 100)")
    p.add_argument("--duration", type=float, default=None, metavar="S",
                   help="duration in s (default: the fastest within the speed limits)")
    p.add_argument("--accel", type=float, default=None, metavar="A",
                   help="acceleration limit of every joint (rad/s²; length unit/s² for D); "
                   "default: each joint reaches its top speed in 0.5 s")
    p.add_argument("--torque-limit", choices=("rated", "peak"), default="rated",
                   help="torque a sample must stay within (default: rated)")
    add_payload_options(p)
    add_end_effector_option(p)
    p.add_argument("-o", "--output", required=True, metavar="DIR", help="output directory")
    p.add_argument("--frames", type=int, default=MAX_FRAMES, metavar="N",
                   help=f"most GIF frames, 1..{MAX_FRAMES} (default: {MAX_FRAMES})")
    add_progress_option(p)
    p.set_defaults(run=run)


def _target(text: str, robot: Robot, args: argparse.Namespace,
            what: str) -> tuple[NDArray[np.float64], NDArray[np.float64] | None]:
    """A tool pose and (when given as joints) the joint vector."""
    kinds = tuple(lim.kind for lim in robot.limits)
    stripped = text.strip()
    if stripped.lower().startswith("pose:"):
        items = [t for t in stripped[5:].replace(",", " ").split() if t]
        if len(items) != 6:
            raise ModelError(f"{what}: a pose needs 6 numbers 'pose: x y z roll pitch yaw', "
                             f"got {len(items)}")
        try:
            values = [float(parse_input(v, angle=i >= 3)) for i, v in enumerate(items)]
        except Exception as exc:  # ParseError: report the option
            raise ModelError(f"{what}: {exc}") from None
        if args.deg:
            values[3:] = [math.radians(v) for v in values[3:]]
        return np.asarray(pose(values[:3], values[3:]), dtype=np.float64), None
    q = parse_q(text, robot.dof, degrees=args.deg, kinds=kinds)
    return robot.fkine(q, args.ee), q


def _joints(text: str, robot: Robot, args: argparse.Namespace, what: str) -> NDArray[np.float64]:
    if text.strip().lower().startswith("pose:"):
        raise ModelError(f"{what}: a pose is only accepted with --cartesian; give joint values")
    kinds = tuple(lim.kind for lim in robot.limits)
    try:
        return parse_q(text, robot.dof, degrees=args.deg, kinds=kinds)
    except ModelError as exc:
        raise ModelError(f"{what}: {exc}") from None


def run(args: argparse.Namespace, out: Output) -> int:
    """Build, simulate, write and summarise the motion."""
    from acdm.motion.csv_out import write_csv
    from acdm.viz.animation import animate
    from acdm.viz.joint_plots import plot_joints

    if not 1 <= args.frames <= MAX_FRAMES:
        raise ModelError(f"--frames must be between 1 and {MAX_FRAMES}, got {args.frames}")
    loaded = load_robot(args)
    if isinstance(loaded, ParallelRobot):
        from acdm.cli.closed_dynamics import run_simulate

        return run_simulate(loaded, args, out)
    robot = loaded
    payload = payload_from_args(args, robot)
    gravity = gravity_from_args(args)
    progress = show_progress(args, out)
    extra: dict[str, Any] = {}
    if args.cartesian:
        T0, q_start = _target(args.start, robot, args, "--from")
        T1, _ = _target(args.goal, robot, args, "--to")
        seed = q_start if q_start is not None else np.zeros(robot.dof)
        path = robot.ctraj(T0, T1, seed, profile=args.profile, rate=args.rate,
                           duration=args.duration, end_effector=args.ee, progress=progress)
        traj = path.trajectory
        extra = {"cartesian": {"solved": path.ok, "failed_at": path.failed_at,
                               "failed_time_s": path.failed_time, "reason": path.reason,
                               "planned_samples": int(path.times.shape[0]),
                               "planned_duration_s": float(path.times[-1])}}
    else:
        q0 = _joints(args.start, robot, args, "--from")
        q1 = _joints(args.goal, robot, args, "--to")
        traj = robot.jtraj(q0, q1, profile=args.profile, rate=args.rate,
                           duration=args.duration, accel=args.accel)
        path = None
    res = robot.simulate(traj if path is None else path, payload=payload, gravity=gravity,
                         torque_limit=args.torque_limit, end_effector=args.ee)
    outdir = Path(args.output)
    files = [write_csv(res, outdir / "trajectory.csv")]
    if len(traj):
        files.append(plot_joints(res, outdir / "joints.png",
                                 title=f"{robot.name}: " + plot_title(res)))
        files.append(animate(robot, traj.t, traj.q, outdir / "motion.gif",
                             max_frames=args.frames, progress=progress))
    data = {"robot": robot.name, **res.summary(), **extra,
            "payload": {"mass_kg": payload.mass, "com": list(payload.com)},
            "files": [str(f) for f in files]}
    out.emit(data, lambda: summary_text(robot, res, files, payload.mass, args.cartesian,
                                         args.rate))
    return EXIT_OK if res.ok else EXIT_FAILED
