"""``acdm model FILE``: the main job — configuration, modules, D-H table, A_i, T, home pose."""

from __future__ import annotations

import argparse
from pathlib import Path

from acdm.cli.closed_chain import open_mobility, run_model
from acdm.cli.common import EXIT_OK, Output
from acdm.cli.robot_args import add_robot_argument, load_robot
from acdm.report import model_data, model_report
from acdm.robots.closed import ParallelRobot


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
    p.set_defaults(run=run)


def run(args: argparse.Namespace, out: Output) -> int:
    """Build the robot's model and print it."""
    robot = load_robot(args)
    if isinstance(robot, ParallelRobot):  # closed chains: acdm.cli.closed_chain
        return run_model(robot, args, out)
    mobility, mobility_text = open_mobility(robot)
    for fmt, target in (("markdown", args.markdown), ("latex", args.latex)):
        if target:
            Path(target).write_text(model_report(robot, fmt), encoding="utf-8")
    out.emit({**model_data(robot), "mobility": mobility} if out.format == "json" else {},
             lambda: model_report(robot) + "\n" + mobility_text)
    return EXIT_OK
