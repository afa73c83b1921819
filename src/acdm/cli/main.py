"""Entry point of the ``acdm`` command.

Every command takes ``--format text|json``, ``--strict`` (joint values outside the
modules' ranges and physically inconsistent module data are an error, not a warning said
once) and ``--allow-path DIR``; errors
and warnings go to standard error, without a traceback unless ``--debug`` is given, as
JSON objects with ``--format json`` (see :mod:`acdm.cli.common`). A bad option prints
the usage of the command it was given to. Exit codes: 0 success, 1 a computation that
failed, 2 bad input or usage.
"""

from __future__ import annotations

import argparse
import contextlib
import importlib
import json
import os
import re
import sys
import warnings
from collections.abc import Sequence
from typing import NoReturn, TextIO

from acdm.cli.common import (
    EXIT_FAILED,
    EXIT_OK,
    EXIT_USAGE,
    Output,
    add_global_options,
    command_options,
    exit_code_for,
    report_error,
    report_warning,
)
from acdm.cli.number_words import join_number_words
from acdm.errors import (
    AcdmError,
    AcdmWarning,
    JointLimitError,
    JointLimitWarning,
    ModuleDataWarning,
)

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
    "animate": "animated GIF through joint waypoints or of a CoBRA solution",
    "design": "search the best configurations of a module inventory for a task",
    "diff": "the build plan from robot A to robot B (reconfiguration)",
    "serve": "web configurator on a local port",
    "warm-up": "build the compiled kernels now (once per installation)",
}
COMMANDS = tuple(f"{name.replace('-', '_')}_cmd" for name in COMMAND_SUMMARIES)


def _chosen_command(argv: Sequence[str]) -> str | None:
    """The command named in ``argv`` (skipping global options), if any."""
    skip = False
    for token in argv:
        if skip:
            skip = False
        elif token in ("--format", "--allow-path"):
            skip = True
        elif not token.startswith("-"):
            return token if token in COMMAND_SUMMARIES else None
    return None


def _wants_json(argv: Sequence[str]) -> bool:
    """Whether ``--format json`` is among ``argv`` (known before the arguments parse, so
    that usage errors can be JSON too)."""
    for i, token in enumerate(argv):
        if token == "--format=json" or (token == "--format" and argv[i + 1:i + 2] == ["json"]):
            return True
        if token == "--":
            break
    return False


class UsageError(Exception):
    """A usage error of the command line, with the usage of the (sub)command."""

    def __init__(self, usage: str, message: str) -> None:
        super().__init__(message)
        self.usage = usage
        self.message = message


class _Parser(argparse.ArgumentParser):
    """argparse, with usage errors raised (so that they can be reported as JSON)."""

    def error(self, message: str) -> NoReturn:  # argparse's hook for usage errors
        raise UsageError(self.format_usage(), f"{self.prog}: error: {message}")


def build_parser(argv: Sequence[str] | None = None) -> argparse.ArgumentParser:
    """The argument parser; the command named in ``argv`` is registered in full, the
    others by name and summary (every command in full when ``argv`` is ``None``)."""
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument("--format", choices=("text", "json"), default="text",
                        help="output format (default: text); errors and warnings go to "
                        "standard error, as JSON objects with --format json")
    common.add_argument("--debug", action="store_true", help="show tracebacks on errors")
    add_global_options(common)
    parser = _Parser(
        prog="acdm", parents=[common],
        description="Algebraic Configuration Description Method for modular robots: write "
        "a robot as an expression over modules, get its kinematic model.")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    chosen = None if argv is None else _chosen_command(argv)
    for name, summary in COMMAND_SUMMARIES.items():
        if argv is None or name == chosen:
            module = importlib.import_module(f"acdm.cli.{name.replace('-', '_')}_cmd")
            module.add_parser(sub, command_options())
        else:
            sub.add_parser(name, help=summary)
    return parser


def _command_parser(parser: argparse.ArgumentParser, name: str | None
                    ) -> argparse.ArgumentParser:
    """The parser of the command ``name`` (the top-level parser if there is none)."""
    for action in parser._actions:  # argparse keeps its subcommands there
        if isinstance(action, argparse._SubParsersAction) and name in action.choices:
            return action.choices[name]  # type: ignore[no-any-return]
    return parser


#: A long option as typed (``--joints`` or ``--q=...``), never a value such as ``-0.5 0``.
_LONG_OPTION = re.compile(r"^--[A-Za-z][\w-]*(=.*)?$")


#: Names people type for the joint values, which the commands call ``--q``.
_JOINT_WORDS = frozenset({"--joints", "--joint", "--angles", "--qs", "--config"})


def _parse(parser: argparse.ArgumentParser, arguments: list[str]) -> argparse.Namespace:
    """Parse; an option the command does not have is reported with that command's usage
    (before a missing required option: a mistyped ``--joints`` is the user's real error,
    not the ``--q`` it left out), with the closest option names."""
    try:
        args, extras = parser.parse_known_args(arguments)
    except UsageError:
        command = _command_parser(parser, _chosen_command(arguments))
        _refuse_unknown(command, [a for a in arguments if _LONG_OPTION.match(a)])
        raise
    if extras:
        _refuse_unknown(_command_parser(parser, getattr(args, "command", None)), extras)
    return args


def _refuse_unknown(command: argparse.ArgumentParser, given: list[str]) -> None:
    """A usage error naming the options of ``given`` that ``command`` lacks (and the
    closest ones it has); nothing if it has them all."""
    import difflib

    known = [o for action in command._actions for o in action.option_strings]
    unknown = [g for g in given if g.split("=", 1)[0] not in known]
    if not unknown:
        return
    hints = []
    for option in unknown:
        name = option.split("=", 1)[0]
        close = difflib.get_close_matches(name, known, n=2, cutoff=0.75)
        if not close and name in _JOINT_WORDS and "--q" in known:
            close = ["--q"]  # the joint values
        if close:
            hints.append(f"{option}: did you mean {' or '.join(close)}?")
    message = f"unrecognized arguments: {' '.join(unknown)}"
    command.error(message + (f" ({'; '.join(hints)})" if hints else ""))


class _Warnings:
    """The warnings of one command run: each kind said once (a module's inconsistent
    data once per module), with how often it recurred."""

    def __init__(self, stderr: TextIO, fmt: str) -> None:
        self.stderr = stderr
        self.fmt = fmt
        self.counts: dict[str, int] = {}

    def show(self, message: Warning | str, category: type[Warning], *_: object,
             **__: object) -> None:
        if not issubclass(category, AcdmWarning):
            return  # other libraries' notes are not the user's business (see --debug)
        key = category.__name__
        if isinstance(message, ModuleDataWarning):
            key += f" of {message.module}"
        self.counts[key] = self.counts.get(key, 0) + 1
        if self.counts[key] > 1:
            return
        if isinstance(message, JointLimitWarning):
            text = message.detail + "; shown anyway (--strict refuses)"
        else:
            text = str(message)
        report_warning(text, self.stderr, fmt=self.fmt, kind=category.__name__)

    def finish(self) -> None:
        for key, count in self.counts.items():
            if count > 1:
                report_warning(f"({count - 1} more {key} in this run)", self.stderr,
                               fmt=self.fmt, kind=key.split(" ", 1)[0])


def _run(args: argparse.Namespace, out: Output, stderr: TextIO) -> int:
    """Run the command with warnings said once; ``--strict`` makes joint values outside
    their ranges and physically inconsistent module data errors."""
    said = _Warnings(stderr, args.format)
    with warnings.catch_warnings():
        warnings.simplefilter("always", AcdmWarning)
        if getattr(args, "strict", False):
            warnings.simplefilter("error", JointLimitWarning)
            warnings.simplefilter("error", ModuleDataWarning)
        if not getattr(args, "debug", False):
            warnings.showwarning = said.show
        try:
            code: int = args.run(args, out)
        except JointLimitWarning as strict:
            raise JointLimitError(strict.detail + " (--strict)") from None
        finally:
            said.finish()
    return code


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
    fmt = "json" if _wants_json(arguments) else "text"
    parser = build_parser(arguments)
    try:
        # argparse writes help to sys.stdout itself.
        with contextlib.redirect_stdout(stdout), contextlib.redirect_stderr(stderr):
            args = _parse(parser, arguments)
    except UsageError as error:
        if fmt == "json":
            stderr.write(json.dumps({"error": {
                "type": "UsageError", "message": error.message, "usage": error.usage.strip(),
                "exit_code": EXIT_USAGE}}, ensure_ascii=False) + "\n")
        else:
            stderr.write(error.usage + error.message + "\n")
        return EXIT_USAGE
    except SystemExit as exit_:  # --help and --version exit through argparse
        return exit_.code if isinstance(exit_.code, int) else EXIT_USAGE
    args.stdin = stdin or sys.stdin
    out = Output(format=args.format, stdout=stdout, stderr=stderr)
    if first_use:
        from acdm.cli.kernel_notice import prepare

        prepare(args.command, stderr, args)
    try:
        return _run(args, out, stderr)
    except BrokenPipeError:  # the reader went away (``acdm model ... | head``): say nothing
        with contextlib.suppress(OSError, ValueError):  # Python's advice: stdout to devnull
            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return EXIT_OK
    except AcdmError as error:
        if args.debug:
            raise
        code = exit_code_for(error)
        report_error(error, stderr, fmt=args.format, code=code)
        return code
    except (OSError, UnicodeDecodeError) as error:
        if args.debug:
            raise
        # a file that cannot be read is bad input (2); a Dask cluster's lost connection
        # (distributed's CommClosedError is an OSError) is a computation that failed (1)
        code = EXIT_FAILED if _from_cluster(error) else EXIT_USAGE
        report_error(error, stderr, fmt=args.format, code=code)
        return code
    except Exception as error:  # last resort: a bug in acdm, still no bare traceback
        if args.debug:
            raise
        if args.format == "json":
            report_error(error, stderr, fmt="json", code=EXIT_FAILED)
        else:
            stderr.write(f"acdm: internal error: {type(error).__name__}: {error}\n"
                         "run again with --debug for a traceback, and please report it\n")
        return EXIT_FAILED


def _from_cluster(error: BaseException) -> bool:
    """Whether ``error`` comes from Dask's distributed (or the tornado under it)."""
    return type(error).__module__.split(".")[0] in ("distributed", "tornado")


def entry() -> None:
    """Console-script entry point."""
    sys.exit(main(first_use=True))


if __name__ == "__main__":  # python -m acdm.cli.main
    entry()
