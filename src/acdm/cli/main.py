"""Entry point of the ``acdm`` command.

Every command takes ``--format text|json``; errors go to standard error without a
traceback unless ``--debug`` is given. Exit codes: 0 success, 1 a computation that
failed, 2 bad input or usage.
"""

from __future__ import annotations

import argparse
import contextlib
import importlib
import sys
from collections.abc import Sequence
from typing import TextIO

from acdm.cli.common import (
    EXIT_FAILED,
    EXIT_USAGE,
    Output,
    command_options,
    exit_code_for,
    report_error,
)
from acdm.cli.number_words import join_number_words
from acdm.errors import AcdmError

#: Every command: name → one-line summary for ``acdm --help``. The command's module is
#: ``acdm.cli.<name>_cmd``; only the module of the command being run is imported, so
#: ``acdm --help`` and small commands start fast.
COMMAND_SUMMARIES = {
    "parse": "parse a configuration expression and show its structure",
    "check": "validate a robot or catalog file",
    "catalog": "list the module types",
    "model": "derive and print the kinematic model (the main job)",
    "fk": "forward kinematics: tool pose for q",
    "dh": "the modified D-H table",
    "ik": "inverse kinematics: joint values for a tool pose",
    "torque": "gravity torques against the module ratings, maximum payload",
    "simulate": "simulate a motion and check it against the ratings",
    "export": "write URDF and/or MJCF (MuJoCo) files",
    "import": "URDF or D-H table → acdm robot file",
    "plot": "a 3D picture of the robot (PNG, SVG)",
    "workspace": "sampled reachable workspace, volume and manipulability",
    "animate": "animated GIF through joint waypoints",
    "design": "search the best configurations of a module inventory for a task",
    "diff": "the build plan from robot A to robot B (reconfiguration)",
    "serve": "web configurator on a local port",
}
COMMANDS = tuple(f"{name}_cmd" for name in COMMAND_SUMMARIES)


def _chosen_command(argv: Sequence[str]) -> str | None:
    """The command named in ``argv`` (skipping global options), if any."""
    skip = False
    for token in argv:
        if skip:
            skip = False
        elif token == "--format":
            skip = True
        elif not token.startswith("-"):
            return token if token in COMMAND_SUMMARIES else None
    return None


def build_parser(argv: Sequence[str] | None = None) -> argparse.ArgumentParser:
    """The argument parser; the command named in ``argv`` is registered in full, the
    others by name and summary (every command in full when ``argv`` is ``None``)."""
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument("--format", choices=("text", "json"), default="text",
                        help="output format (default: text)")
    common.add_argument("--debug", action="store_true", help="show tracebacks on errors")
    parser = argparse.ArgumentParser(
        prog="acdm", parents=[common],
        description="Algebraic Configuration Description Method for modular robots: write "
        "a robot as an expression over modules, get its kinematic model.")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    chosen = None if argv is None else _chosen_command(argv)
    for name, summary in COMMAND_SUMMARIES.items():
        if argv is None or name == chosen:
            importlib.import_module(f"acdm.cli.{name}_cmd").add_parser(sub, command_options())
        else:
            sub.add_parser(name, help=summary)
    return parser


def main(argv: Sequence[str] | None = None, *, stdin: TextIO | None = None,
         stdout: TextIO | None = None, stderr: TextIO | None = None,
         first_use: bool = False) -> int:
    """Run the command line with ``argv``; return the exit code (never raises).

    ``first_use``: before the command, see whether the compiled kernels are ready and,
    when not, compile them in the background and answer with the numpy kernels
    (:mod:`acdm.cli.kernel_notice`); what the ``acdm`` command does, not a caller that
    runs commands in its own process (tests, scripts), which keeps its kernels.
    """
    stdout = stdout or sys.stdout
    stderr = stderr or sys.stderr
    arguments = join_number_words(sys.argv[1:] if argv is None else argv)
    parser = build_parser(arguments)
    try:
        # argparse writes help and usage errors to sys.stdout/sys.stderr itself.
        with contextlib.redirect_stdout(stdout), contextlib.redirect_stderr(stderr):
            args = parser.parse_args(arguments)
    except SystemExit as exit_:  # argparse reports usage errors by exiting
        return exit_.code if isinstance(exit_.code, int) else EXIT_USAGE
    args.stdin = stdin or sys.stdin
    out = Output(format=args.format, stdout=stdout, stderr=stderr)
    finish = None
    if first_use:
        from acdm.cli.kernel_notice import prepare

        finish = prepare(args.command, stderr)
    try:
        code: int = args.run(args, out)
        if finish is not None:
            finish()
        return code
    except AcdmError as error:
        if args.debug:
            raise
        report_error(error, stderr)
        return exit_code_for(error)
    except (OSError, UnicodeDecodeError) as error:
        if args.debug:
            raise
        report_error(error, stderr)
        return EXIT_USAGE
    except Exception as error:  # last resort: a bug in acdm, still no bare traceback
        if args.debug:
            raise
        stderr.write(f"acdm: internal error: {type(error).__name__}: {error}\n"
                     "run again with --debug for a traceback, and please report it\n")
        return EXIT_FAILED


def entry() -> None:
    """Console-script entry point."""
    sys.exit(main(first_use=True))
