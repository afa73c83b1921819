"""``acdm workspace FILE -o ws.png``: the sampled reachable workspace and its volume."""

from __future__ import annotations

import argparse

from acdm.cli.common import EXIT_OK, Output, add_progress_option, show_progress
from acdm.cli.robot_args import add_end_effector_option, add_robot_argument, load_serial
from acdm.errors import ModelError


def add_parser(sub: argparse._SubParsersAction[argparse.ArgumentParser],
               common: argparse.ArgumentParser) -> None:
    """Register the ``workspace`` command."""
    p = sub.add_parser("workspace", parents=[common],
                       help="sampled reachable workspace, volume estimate and picture",
                       description="Sample joint vectors uniformly in the joint ranges, map "
                       "them with batched forward kinematics, estimate the workspace volume "
                       "(voxel occupancy, midpoint of interior and occupied voxels, ± half the "
                       "boundary) and draw three orthogonal views (top, front, side) with "
                       "sections coloured by manipulability, with the numbers beside them.")
    add_robot_argument(p)
    p.add_argument("-o", "--output", metavar="FILE",
                   help="picture to write (.png, .svg or .pdf); omit for numbers only")
    p.add_argument("--samples", type=int, default=1_000_000,
                   help="number of samples (default: 1000000)")
    p.add_argument("--seed", type=int, default=0, help="random seed (default: 0)")
    add_progress_option(p)
    add_end_effector_option(p)
    p.set_defaults(run=run)


def run(args: argparse.Namespace, out: Output) -> int:
    """Sample, estimate, draw."""
    from acdm.viz.workspace import sample_workspace, save_workspace_plot, summary_text

    if args.samples < 100:
        raise ModelError(f"--samples must be at least 100, got {args.samples}")
    robot = load_serial(args)
    ws = sample_workspace(robot, args.samples, end_effector=args.ee, seed=args.seed,
                          progress=show_progress(args, out))
    data = ws.summary()
    if args.output:
        data["file"] = str(save_workspace_plot(robot, ws, args.output))

    def text() -> str:
        tail = [f"wrote {data['file']}"] if args.output else []
        return "\n".join([summary_text(ws), *tail])

    out.emit(data, text)
    return EXIT_OK
