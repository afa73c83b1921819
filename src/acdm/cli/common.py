"""What every command shares: output format, error reporting, exit codes.

Exit codes: 0 success, 1 a computation that failed, 2 bad input or usage.
"""

from __future__ import annotations

import argparse
import json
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


def report_error(error: BaseException, stderr: TextIO = sys.stderr) -> None:
    """Write an error message (never a traceback) to ``stderr``."""
    name = type(error).__name__
    stderr.write(f"acdm: error: {name}: {error}\n")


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
    return common
