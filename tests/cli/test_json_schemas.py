"""Each command's real ``--format json`` output validates against its published schema
(docs/schemas/<command>.schema.json), and holds numbers as numbers."""

from __future__ import annotations

import json
import re
from pathlib import Path
from typing import Any

import pytest

jsonschema = pytest.importorskip("jsonschema")

from tests.cli.conftest import run_cli  # noqa: E402
from tests.cli.json_outputs import COMMANDS, PAPER, design_commands, run_json  # noqa: E402

SCHEMAS = Path(__file__).resolve().parents[2] / "docs" / "schemas"
#: Keys whose strings are meant as text even when they look like numbers: the catalog's
#: exact values, symbolic matrices and offsets, expressions, names and IDs (a CoBRA
#: module's body "1").
_TEXT_KEYS = {"exact", "matrix", "T", "A", "offsets", "symbols", "expression", "key",
              "name", "body", "id", "instance", "joint", "module", "parent"}
_NUMBER = re.compile(r"^\s*[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?\s*(kg|N·m|N|mm|m|rad|s)?\s*$")


def _validator(name: str) -> Any:
    schema = json.loads((SCHEMAS / f"{name}.schema.json").read_text(encoding="utf-8"))
    jsonschema.Draft202012Validator.check_schema(schema)
    return jsonschema.Draft202012Validator(schema)


def _numeric_strings(data: Any, path: str = "") -> list[str]:
    """Paths of strings that are numbers (or a number and a unit) in display form."""
    if isinstance(data, dict):
        return [p for k, v in data.items() if k not in _TEXT_KEYS
                for p in _numeric_strings(v, f"{path}.{k}")]
    if isinstance(data, list):
        return [p for i, v in enumerate(data) for p in _numeric_strings(v, f"{path}[{i}]")]
    return [path] if isinstance(data, str) and _NUMBER.match(data) else []


def _check(name: str, data: Any) -> None:
    errors = sorted(_validator(name).iter_errors(data), key=lambda e: list(e.path))
    assert not errors, "\n".join(f"{list(e.path)}: {e.message[:300]}" for e in errors[:5])
    assert not _numeric_strings(data), _numeric_strings(data)[:5]


#: Commands without a schema: the server (no JSON on standard output) and the kernel
#: build (``{"compiled", "groups", "seconds"}``, docs/cli.md; its run compiles numba).
_NO_SCHEMA = {"serve", "warm-up"}


def test_every_command_has_a_valid_schema_that_is_tested() -> None:
    from acdm.cli.main import COMMAND_SUMMARIES

    names = {p.name.removesuffix(".schema.json") for p in SCHEMAS.glob("*.schema.json")}
    assert names == {name for name, _ in COMMANDS} | {"design", "error"}
    assert set(COMMAND_SUMMARIES) - _NO_SCHEMA == names - {"error"}
    for name in names:
        _validator(name)


@pytest.mark.parametrize(("name", "argv"), COMMANDS,
                         ids=[f"{i}-{name}" for i, (name, _) in enumerate(COMMANDS)])
def test_output_matches_schema(name: str, argv: tuple[str, ...], tmp_path: Path) -> None:
    _check(name, run_json(argv, tmp_path))


def test_design_run_and_show_match_schema(tmp_path: Path) -> None:
    for name, argv in design_commands(tmp_path):
        _check(name, run_json(argv, tmp_path))


def test_errors_and_warnings_match_schema(tmp_path: Path) -> None:
    validator = _validator("error")
    bad = run_cli("fk", PAPER, "--q", "0 0 0", "--format", "json")
    warned = run_cli("fk", PAPER, "--q", "9 0 0 0 0 0", "--format", "json")
    usage = run_cli("fk", PAPER, "--bogus", "--format", "json")
    lines = [json.loads(line) for r in (bad, warned, usage) for line in r.err.splitlines()
             if line.startswith("{")]
    assert bad.code == 2 and usage.code == 2 and warned.code == 0
    assert {next(iter(obj)) for obj in lines} == {"error", "warning"}
    for obj in lines:
        validator.validate(obj)


def test_a_display_string_is_caught() -> None:
    """The check itself: a number written as text ("13", "580 N·m") is found."""
    assert _numeric_strings({"mass kg": "13", "rated": "580 N·m", "name": "R1",
                             "exact": {"xyz": ["0"]}}) == [".mass kg", ".rated"]
