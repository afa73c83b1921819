"""``acdm animate FILE --path "q1; q2; q3" -o motion.gif``: an animated GIF of a motion;
``acdm animate TASK.json --solution S.json -o solution.gif [--still solution.png]``: the
pictures of a CoBRA solution (:mod:`acdm.cli.animate_solution`)."""

from __future__ import annotations

import argparse
from itertools import pairwise
from pathlib import Path

import numpy as np

from acdm.cli.common import EXIT_OK, Output, add_progress_option, show_progress
from acdm.cli.robot_args import load_serial, parse_q
from acdm.errors import ModelError, quote


def add_parser(sub: argparse._SubParsersAction[argparse.ArgumentParser],
               common: argparse.ArgumentParser) -> None:
    """Register the ``animate`` command."""
    p = sub.add_parser("animate", parents=[common],
                       help="animated GIF through joint waypoints or of a CoBRA solution",
                       description="Move the robot through joint-space waypoints (each "
                       "segment a quintic joint trajectory, as fast as the joint speed limits "
                       "allow) and write an animated GIF of the module boxes. With "
                       "--solution, FILE is a CoBRA task: the solution's robot follows its "
                       "trajectory among the task's obstacles and goals (-o GIF, --still "
                       "PNG).")
    p.add_argument("file", help="robot file (.yaml, .yml or .json) or a URDF (.urdf); with "
                   "--solution a CoBRA task (.json)")
    p.add_argument("--path", metavar="WAYPOINTS", default=None,
                   help='joint vectors separated by ";", e.g. "0 0 0 0 0 0; 0.5 0.2 0 0 0 0"')
    p.add_argument("--deg", action="store_true", help="rotary joint values are in degrees")
    p.add_argument("-o", "--output", metavar="FILE", default=None, help="GIF to write")
    p.add_argument("--frames", type=int, default=60,
                   help="most frames; with --solution exactly this many, evenly spaced in "
                   "time (default: 60)")
    p.add_argument("--solution", metavar="FILE", default=None,
                   help="a CoBRA solution of the task FILE: animate it (judged as by acdm "
                   "check; its verdict and cost in the title)")
    p.add_argument("--modules", metavar="FILE|acdm:NAME", default=None,
                   help="with --solution: the module database (modules.json, or a "
                   "shipped set: acdm:improv) of the solution's moduleSet (default: acdm's "
                   "own copy for the sets it ships, "
                   "IMPROV and geometric_primitive_modules)")
    p.add_argument("--still", metavar="FILE", default=None,
                   help="with --solution: also (or only) one picture (.png, .svg, .pdf): the "
                   "robot at each goal's time, ghosted, with cycle time, cost and goals met")
    p.add_argument("--size", type=_size, default=None, metavar="WxH",
                   help="with --solution: picture size in pixels (default: 640x640 for the "
                   "GIF, 1000x620 for the still)")
    p.add_argument("--view", choices=("iso", "front", "side", "top"), default="iso",
                   help="view (default: iso)")
    p.add_argument("--duration", type=float, default=None,
                   help="seconds per segment (default: the fastest the speed limits allow)")
    add_progress_option(p)
    p.set_defaults(run=run)


def _size(text: str) -> tuple[int, int]:
    """``"640x480"`` → ``(640, 480)`` pixels."""
    parts = text.lower().replace("×", "x").split("x")
    try:
        width, height = (int(v) for v in parts)
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected WIDTHxHEIGHT in pixels, e.g. 640x480, got {quote(text)}") from None
    if width < 100 or height < 100 or width > 4000 or height > 4000:
        raise argparse.ArgumentTypeError(f"sizes from 100 to 4000 pixels, got {quote(text)}")
    return width, height


def _check_suffix(path: str | None, allowed: tuple[str, ...], option: str) -> None:
    if path is not None and Path(path).suffix.lower() not in allowed:
        raise ModelError(f"{option} {quote(path)} must end in {' or '.join(allowed)}")


def run(args: argparse.Namespace, out: Output) -> int:
    """Interpolate the waypoints and write the GIF; with ``--solution``, the pictures of a
    CoBRA solution."""
    if args.solution is not None:
        from acdm.cli.animate_solution import run_solution

        if args.path is not None:
            raise ModelError("--path and --solution exclude each other: a solution brings "
                             "its own trajectory")
        if args.output is None and args.still is None:
            raise ModelError("acdm animate --solution needs -o FILE.gif and/or --still "
                             "FILE.png")
        if args.frames < 2:
            raise ModelError(f"--frames must be at least 2, got {args.frames}")
        _check_suffix(args.output, (".gif",), "-o")  # before any work is done
        _check_suffix(args.still, (".png", ".svg", ".pdf"), "--still")
        return run_solution(args, out)
    for option, given in (("--modules", args.modules), ("--still", args.still),
                          ("--size", args.size)):
        if given is not None:
            raise ModelError(f"{option} goes with --solution (a CoBRA solution of the "
                             "task FILE)")
    if args.path is None or args.output is None:
        raise ModelError("acdm animate needs --path WAYPOINTS and -o FILE.gif (or "
                         "--solution SOLUTION.json with a CoBRA task)")
    return _run_waypoints(args, out)


def _run_waypoints(args: argparse.Namespace, out: Output) -> int:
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
