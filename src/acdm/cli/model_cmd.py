"""``acdm model FILE``: the main job — configuration, modules, D-H table, A_i, T, home pose.

The text report is written piece by piece: the ``A_i`` at once, ``T`` when it is ready
(with a progress bar on standard error while it is computed, on a terminal).
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TYPE_CHECKING, Any

from acdm.cli.closed_chain import open_mobility, run_model
from acdm.cli.common import EXIT_OK, Output, add_progress_option, show_progress
from acdm.cli.robot_args import add_robot_argument, load_robot
from acdm.report import model_data, model_report
from acdm.report.model_report import model_report_parts
from acdm.robots.closed import ParallelRobot

if TYPE_CHECKING:
    from acdm.ik.closed.structure import ChainStructure
    from acdm.robots.serial import Robot


def add_parser(sub: argparse._SubParsersAction[argparse.ArgumentParser],
               common: argparse.ArgumentParser) -> None:
    """Register the ``model`` command."""
    p = sub.add_parser(
        "model", parents=[common], help="derive and print the kinematic model",
        description="Print the configuration in ACDM notation, the modules with their types "
        "and ratings, the modified D-H table, the matrices A_i and T, and the home pose.")
    add_robot_argument(p)
    p.add_argument("--markdown", metavar="OUT", help="also write a Markdown report to OUT")
    p.add_argument("--latex", metavar="OUT", help="also write a LaTeX report to OUT")
    p.add_argument("--expanded", action="store_true",
                   help="write T multiplied out in one matrix (default: a product of "
                   "simplified factors when that is smaller; the size of T in one matrix "
                   "grows geometrically with the number of joints)")
    p.add_argument("--notation", choices=("paper", "short", "sympy"), default="paper",
                   help="how sines and cosines of the joint angles are written in the "
                   "matrices (text, Markdown and LaTeX): paper sθ1 cθ23 (default), short "
                   "s1 c23, or sympy sin(theta_1)")
    add_progress_option(p)
    p.set_defaults(run=run)


def run(args: argparse.Namespace, out: Output) -> int:
    """Build the robot's model and print it."""
    robot = load_robot(args)
    if isinstance(robot, ParallelRobot):  # closed chains: acdm.cli.closed_chain
        return run_model(robot, args, out)
    mobility, mobility_text = open_mobility(robot)
    structures = _ik_structures(robot)
    progress = show_progress(args, out)
    if out.format == "json":
        for ee in range(len(robot.end_effectors)):  # T first, with the progress bar
            robot.symbolic(end_effector=ee if len(robot.end_effectors) > 1 else None
                           ).factored(progress=progress)
        out.emit({**model_data(robot, expanded=args.expanded), "mobility": mobility,
                  "ik_structure": {name: _structure_data(s) for name, s in structures}},
                 lambda: "")
    else:
        for part in model_report_parts(robot, expanded=args.expanded, progress=progress,
                                       notation=args.notation):
            out.stdout.write(part)
            out.stdout.flush()
        out.stdout.write("\n" + mobility_text.rstrip("\n") + "\n")
        for name, structure in structures:
            lead = f"{name}: " if len(structures) > 1 else ""
            out.stdout.write(f"{lead}{structure}\n")
    for fmt, target in (("markdown", args.markdown), ("latex", args.latex)):
        if target:
            Path(target).write_text(model_report(robot, fmt, expanded=args.expanded,
                                                 notation=args.notation), encoding="utf-8")
    return EXIT_OK


def _ik_structures(robot: Robot) -> list[tuple[str, ChainStructure]]:
    """The IK structure of every end effector's chain."""
    return [(name, robot.ik_structure(name)) for name in robot.end_effectors]


def _structure_data(s: ChainStructure) -> dict[str, Any]:
    """:class:`~acdm.ik.closed.structure.ChainStructure` as JSON data."""
    return {"family": s.family, "reversed": s.reversed, "kinds": s.kinds,
            "parallel": [list(p) for p in s.parallel],
            "intersecting": [list(p) for p in s.intersecting],
            "spherical_wrist": s.spherical_wrist, "spherical_shoulder": s.spherical_shoulder,
            "exact": s.exact}
