"""No test, tool or benchmark reaches the shipped module sets through
``examples/modules``: in a source checkout that is a symbolic link to
``src/acdm/catalog/sets``, and a checkout without links (Windows by default) has a
one-line text file there instead. They name the sets ``acdm:improv`` or take the package
folder (``tests/sets.py``, :func:`acdm.catalog.portable.sets_folder`)."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
#: ``examples/modules/...`` as text, or ``"examples" / "modules"``, ``EXAMPLES / "modules"``
#: as a path join.
THROUGH_LINK = re.compile(r"""examples/modules/|["']examples["']\s*/\s*["']modules\b"""
                          r"""|\bEXAMPLES\s*/\s*["']modules\b""")
#: The one file that looks at the link itself (that it is one, and where it points).
ALLOWED = {"tests/catalog/test_portable.py"}


def offenders(text: str) -> list[int]:
    """The lines of ``text`` that reach a set through the link."""
    return [text.count("\n", 0, m.start()) + 1 for m in THROUGH_LINK.finditer(text)]


def test_the_pattern_finds_each_form() -> None:
    for bad in ('ROOT / "examples" / "modules" / "improv"', "EXAMPLES / 'modules'",
                'read("examples/modules/improv/modules.json")', "EXAMPLES/\"modules/improv\""):
        assert offenders(f"x = 1\n{bad}\n") == [2], bad
    for fine in ('EXAMPLES / "improv-6dof.yaml"', 'tmp / "modules" / "improv"',
                 'IMPROV_DIR / "STLfiles"', "catalogs: [modules/improv/modules.json]"):
        assert offenders(fine) == [], fine


def test_no_test_or_tool_reaches_the_sets_through_examples_modules() -> None:
    files = [p for folder in ("tests", "tools", "benchmarks")
             for p in sorted((ROOT / folder).rglob("*.py"))]
    assert len(files) > 100
    found = [f"{p.relative_to(ROOT).as_posix()}:{n}" for p in files
             if p.relative_to(ROOT).as_posix() not in ALLOWED | {"tests/test_set_paths.py"}
             for n in offenders(p.read_text(encoding="utf-8"))]
    assert not found, f"use tests/sets.py or acdm:NAME instead of examples/modules: {found}"
