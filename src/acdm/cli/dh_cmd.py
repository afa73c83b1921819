"""``acdm dh FILE``: the modified D-H table (text, Markdown, CSV, LaTeX or JSON)."""

from __future__ import annotations

import argparse

from acdm.cli.common import EXIT_OK, Output
from acdm.cli.robot_args import add_end_effector_option, add_robot_argument, load_serial


def add_parser(sub: argparse._SubParsersAction[argparse.ArgumentParser],
               common: argparse.ArgumentParser) -> None:
    """Register the ``dh`` command."""
    p = sub.add_parser("dh", parents=[common], help="the modified D-H table",
                       description="Print the modified (Craig) D-H table of the robot, "
                       "derived from its module geometry, with base and tool transforms.")
    add_robot_argument(p)
    p.add_argument("--style", choices=("text", "markdown", "csv", "latex"), default="text",
                   help="table style for text output (default: text)")
    add_end_effector_option(p)
    p.set_defaults(run=run)


def run(args: argparse.Namespace, out: Output) -> int:
    """Derive and print the table."""
    robot = load_serial(args)
    table = robot.dh_table(args.ee)
    render = {"text": table.to_text, "markdown": table.to_markdown, "csv": table.to_csv,
              "latex": table.to_latex}[args.style]
    out.emit(table.to_dict(), render)
    return EXIT_OK
