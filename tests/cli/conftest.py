"""Run the command line in-process and capture what it prints."""

from __future__ import annotations

import io
from dataclasses import dataclass
from pathlib import Path

import pytest

from acdm.cli.main import main

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


@dataclass(frozen=True)
class Run:
    code: int
    out: str
    err: str


def run_cli(*argv: str, stdin: str = "") -> Run:
    out, err = io.StringIO(), io.StringIO()
    code = main(list(argv), stdin=io.StringIO(stdin), stdout=out, stderr=err)
    return Run(code, out.getvalue(), err.getvalue())


@pytest.fixture()
def cli():  # type: ignore[no-untyped-def]
    return run_cli
