"""``acdm plot FILE --q ... -o robot.png``: a 3D picture of the robot."""

from __future__ import annotations

import argparse

from acdm.cli.common import EXIT_OK, Output
from acdm.cli.robot_args import add_robot_argument, load_serial, parse_q


def add_parser(sub: argparse._SubParsersAction[argparse.ArgumentParser],
               common: argparse.ArgumentParser) -> None:
    """Register the ``plot`` command."""
    p = sub.add_parser("plot", parents=[common], help="a 3D picture of the robot (PNG, SVG)",
                       description="Draw the robot at joint values q: module boxes coloured by "
                       "type (explicit-D-H instances as links and joint cylinders), joint axes, "
                       "frames and ACDM labels, in one or several views.")
    add_robot_argument(p)
    p.add_argument("--q", metavar="VALUES", help="joint values (default: all zero)")
    p.add_argument("--deg", action="store_true", help="rotary joint values are in degrees")
    p.add_argument("-o", "--output", required=True, metavar="FILE",
                   help="picture to write (.png, .svg or .pdf)")
    p.add_argument("--views", default="iso", metavar="LIST",
                   help="comma-separated views: iso, front, side, top (default: iso)")
    p.add_argument("--frames", action=argparse.BooleanOptionalAction, default=True,
                   help="draw the module frames (default: yes)")
    p.add_argument("--labels", action=argparse.BooleanOptionalAction, default=True,
                   help="label modules with their ACDM names (default: yes)")
    p.add_argument("--dpi", type=int, default=150, help="resolution of a PNG (default: 150)")
    p.set_defaults(run=run)


def run(args: argparse.Namespace, out: Output) -> int:
    """Draw and save the picture."""
    from acdm.viz.robot_plot import save_robot_plot

    robot = load_serial(args)
    kinds = tuple(lim.kind for lim in robot.limits)
    q = (parse_q(args.q, robot.dof, degrees=args.deg, kinds=kinds) if args.q is not None
         else None)
    views = [v.strip() for v in args.views.split(",") if v.strip()]
    path = save_robot_plot(robot, args.output, q, views=views, frames=args.frames,
                           labels=args.labels, dpi=args.dpi)
    data = {"robot": robot.name, "file": str(path), "views": views,
            "q": None if q is None else q.tolist()}
    out.emit(data, lambda: f"wrote {path}")
    return EXIT_OK
