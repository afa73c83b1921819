"""What every command shares: output format, error reporting, exit codes, options.

Exit codes: 0 success, 1 a computation that failed, 2 bad input or usage.

Errors and warnings go to standard error: as ``acdm: error: TYPE: message`` lines, or,
with ``--format json``, as one JSON object per line, ``{"error": {...}}`` or
``{"warning": {...}}`` (standard output then holds nothing, or the result). The error
object has ``type``, ``message``, ``exit_code`` and, where known, ``path``,
``key_path``, ``line`` and ``column``; a usage error has ``type`` ``"UsageError"`` and
the command's ``usage``.
"""

from __future__ import annotations

import argparse
import json
import re
import sys
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, TextIO

from acdm.errors import AcdmError, FileError, ModelError, ParseError

EXIT_OK = 0
EXIT_FAILED = 1
EXIT_USAGE = 2


@dataclass(frozen=True)
class Output:
    """Where and how a command writes its result."""

    format: str
    stdout: TextIO
    stderr: TextIO

    def emit(self, data: Any, text: Callable[[], str]) -> None:
        """Write ``data`` as JSON or ``text()`` as plain text, by ``--format``."""
        if self.format == "json":
            json.dump(data, self.stdout, indent=2, ensure_ascii=False, allow_nan=False)
            self.stdout.write("\n")
        else:
            self.stdout.write(text().rstrip("\n") + "\n")


def exit_code_for(error: AcdmError) -> int:
    """Bad input (text, files, usage) is 2; a computation that failed is 1."""
    if isinstance(error, ParseError | FileError):
        return EXIT_USAGE
    if isinstance(error, ModelError):
        return EXIT_USAGE if getattr(error, "bad_input", True) else EXIT_FAILED
    return EXIT_FAILED


#: Python spellings in library messages and what the command line calls them.
_CLI_WORDS = (
    (re.compile(r"end effectors (\w+)(.*?)name one \(end_effector=\.\.\.\)"),
     r"end effectors \1\2name one with --ee \1"),
    (re.compile(r"\(end_effector=\.\.\.\)"), "(--ee NAME)"),
    (re.compile(r'; pass check_limits="ignore" to compute anyway'),
     " (--strict; without it this is a warning)"),
    (re.compile(r"\(acdm\.load\(\.\.\., allow_paths=\[DIR\]\); command line: "
                r"--allow-path DIR\)"), "(--allow-path DIR)"),
    (re.compile(r"\(import with mimic='free', CLI --mimic free, "), "(import with --mimic free, "),
    # the IK's advice when no solution was found
    (re.compile(r"try more restarts \(restarts=(\d+) now\)"), r"try more --restarts (\1 now)"),
    (re.compile(r"a start q0 near"), "a start --q0 near"),
    (re.compile(r"a looser tol\b"), "a looser --tol"),
)


def cli_message(text: str) -> str:
    """``text`` with the library's Python argument names replaced by the options of the
    command line (``end_effector=...`` → ``--ee R4``).

    >>> cli_message("this robot is a tree with end effectors R4, R7; name one "
    ...             "(end_effector=...)")
    'this robot is a tree with end effectors R4, R7; name one with --ee R4'
    """
    for pattern, replacement in _CLI_WORDS:
        text = pattern.sub(replacement, text)
    return text


def error_record(error: BaseException, code: int) -> dict[str, Any]:
    """The JSON object of an error (``--format json``)."""
    record: dict[str, Any] = {"type": type(error).__name__, "message": cli_message(
        getattr(error, "message", None) or str(error)), "exit_code": code}
    if isinstance(error, FileError):
        record.update(path=error.path, key_path=list(error.key_path))
    for key in ("line", "column"):
        value = getattr(error, key, None)
        if value is not None:
            record[key] = value
    if isinstance(error, ParseError) and error.expected:
        record["expected"] = list(error.expected)
    return record


def report_error(error: BaseException, stderr: TextIO = sys.stderr, *, fmt: str = "text",
                 code: int = EXIT_USAGE) -> None:
    """Write an error (never a traceback) to ``stderr``: a text line, or a JSON object
    with ``fmt="json"``."""
    if fmt == "json":
        stderr.write(json.dumps({"error": error_record(error, code)}, ensure_ascii=False)
                     + "\n")
        return
    name = type(error).__name__
    stderr.write(f"acdm: error: {name}: {cli_message(str(error))}\n")


def report_warning(message: str, stderr: TextIO, *, fmt: str = "text", kind: str = "warning"
                   ) -> None:
    """Write a warning to ``stderr`` (text line, or a JSON object with ``fmt="json"``)."""
    text = cli_message(message)
    if fmt == "json":
        stderr.write(json.dumps({"warning": {"type": kind, "message": text}},
                                ensure_ascii=False) + "\n")
    else:
        stderr.write(f"acdm: warning: {text}\n")


def add_progress_option(p: argparse.ArgumentParser) -> None:
    """``--progress/--no-progress``: the one progress option of every long command."""
    p.add_argument("--progress", action=argparse.BooleanOptionalAction, default=None,
                   help="progress bars on standard error (default: only when it is a "
                   "terminal)")


def show_progress(args: argparse.Namespace, out: Output) -> bool:
    """Whether to draw progress bars: ``--progress``/``--no-progress`` if given, else
    whether standard error is a terminal (bars never go into a file or a pipe)."""
    chosen = getattr(args, "progress", None)
    if chosen is not None:
        return bool(chosen)
    stream = out.stderr
    return stream is sys.stderr and bool(getattr(stream, "isatty", lambda: False)())


def command_options() -> argparse.ArgumentParser:
    """Options every command accepts after its name (``acdm parse X --format json``).

    Their defaults are suppressed so that the same options given before the command
    name (``acdm --format json parse X``) are not overwritten.
    """
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument("--format", choices=("text", "json"), default=argparse.SUPPRESS,
                        help="output format (default: text)")
    common.add_argument("--debug", action="store_true", default=argparse.SUPPRESS,
                        help="show tracebacks on errors")
    add_global_options(common, suppress=True)
    return common


def add_global_options(p: argparse.ArgumentParser, *, suppress: bool = False) -> None:
    """``--strict`` and ``--allow-path``, taken before or after the command name."""
    default: Any = argparse.SUPPRESS if suppress else None
    p.add_argument("--strict", action="store_true",
                   default=argparse.SUPPRESS if suppress else False,
                   help="refuse joint values outside the modules' ranges and physically "
                   "inconsistent module data, e.g. an inertia breaking the triangle "
                   "inequality (default: warn once and compute)")
    p.add_argument("--allow-path", metavar="DIR", action="append", default=default,
                   help="a folder (besides the robot file's own) where files it names "
                   "(catalogs) may be; repeat for several")
