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
from acdm.errors import AcdmError

#: Command modules, imported lazily so that ``acdm --help`` stays fast.
COMMANDS = ("parse_cmd", "check_cmd", "catalog_cmd", "model_cmd", "fk_cmd", "dh_cmd",
            "torque_cmd", "simulate_cmd", "ik_cmd", "export_cmd", "import_cmd", "plot_cmd",
            "workspace_cmd", "animate_cmd", "design_cmd", "serve_cmd")


def build_parser() -> argparse.ArgumentParser:
    """The argument parser with every command registered."""
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument("--format", choices=("text", "json"), default="text",
                        help="output format (default: text)")
    common.add_argument("--debug", action="store_true", help="show tracebacks on errors")
    parser = argparse.ArgumentParser(
        prog="acdm", parents=[common],
        description="Algebraic Configuration Description Method for modular robots: write "
        "a robot as an expression over modules, get its kinematic model.")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for name in COMMANDS:
        importlib.import_module(f"acdm.cli.{name}").add_parser(sub, command_options())
    return parser


def main(argv: Sequence[str] | None = None, *, stdin: TextIO | None = None,
         stdout: TextIO | None = None, stderr: TextIO | None = None) -> int:
    """Run the command line with ``argv``; return the exit code (never raises)."""
    stdout = stdout or sys.stdout
    stderr = stderr or sys.stderr
    parser = build_parser()
    try:
        # argparse writes help and usage errors to sys.stdout/sys.stderr itself.
        with contextlib.redirect_stdout(stdout), contextlib.redirect_stderr(stderr):
            args = parser.parse_args(list(sys.argv[1:] if argv is None else argv))
    except SystemExit as exit_:  # argparse reports usage errors by exiting
        return exit_.code if isinstance(exit_.code, int) else EXIT_USAGE
    args.stdin = stdin or sys.stdin
    out = Output(format=args.format, stdout=stdout, stderr=stderr)
    try:
        code: int = args.run(args, out)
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
    sys.exit(main())
