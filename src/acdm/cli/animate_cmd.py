"""``acdm animate FILE --path "q1; q2; q3" -o motion.gif``: an animated GIF of a motion."""

from __future__ import annotations

import argparse
from itertools import pairwise

import numpy as np

from acdm.cli.common import EXIT_OK, Output, add_progress_option, show_progress
from acdm.cli.robot_args import add_robot_argument, load_serial, parse_q
from acdm.errors import ModelError


def add_parser(sub: argparse._SubParsersAction[argparse.ArgumentParser],
               common: argparse.ArgumentParser) -> None:
    """Register the ``animate`` command."""
    p = sub.add_parser("animate", parents=[common], help="animated GIF through joint waypoints",
                       description="Move the robot through joint-space waypoints (each "
                       "segment a quintic joint trajectory, as fast as the joint speed limits "
                       "allow) and write an animated GIF of the module boxes.")
    add_robot_argument(p)
    p.add_argument("--path", required=True, metavar="WAYPOINTS",
                   help='joint vectors separated by ";", e.g. "0 0 0 0 0 0; 0.5 0.2 0 0 0 0"')
    p.add_argument("--deg", action="store_true", help="rotary joint values are in degrees")
    p.add_argument("-o", "--output", required=True, metavar="FILE", help="GIF to write")
    p.add_argument("--frames", type=int, default=60, help="most frames (default: 60)")
    p.add_argument("--view", choices=("iso", "front", "side", "top"), default="iso",
                   help="view (default: iso)")
    p.add_argument("--duration", type=float, default=None,
                   help="seconds per segment (default: the fastest the speed limits allow)")
    add_progress_option(p)
    p.set_defaults(run=run)


def run(args: argparse.Namespace, out: Output) -> int:
    """Interpolate the waypoints and write the GIF."""
    from acdm.viz.robot_plot import save_robot_gif

    robot = load_serial(args)
    kinds = tuple(lim.kind for lim in robot.limits)
    parts = [p for p in args.path.split(";") if p.strip()]
    if len(parts) < 2:
        raise ModelError(f"--path needs at least two joint vectors separated by ';', got "
                         f"{len(parts)}")
    if args.frames < 2:
        raise ModelError(f"--frames must be at least 2, got {args.frames}")
    waypoints = [parse_q(p, robot.dof, degrees=args.deg, kinds=kinds) for p in parts]
    times, qs = [np.zeros(1)], [waypoints[0][None, :]]
    for q0, q1 in pairwise(waypoints):
        tr = robot.jtraj(q0, q1, rate=50.0, duration=args.duration)
        times.append(times[-1][-1] + tr.t[1:])
        qs.append(tr.q[1:])
    t, q = np.concatenate(times), np.concatenate(qs)
    path = save_robot_gif(robot, t, q, args.output, max_frames=args.frames, view=args.view,
                          progress=show_progress(args, out))
    data = {"robot": robot.name, "file": str(path), "waypoints": len(waypoints),
            "duration_s": float(t[-1]), "samples": len(t)}
    out.emit(data, lambda: f"wrote {path} ({len(waypoints)} waypoints, {t[-1]:.2f} s)")
    return EXIT_OK
