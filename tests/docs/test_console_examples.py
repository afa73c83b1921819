"""The console examples of the README and docs/ are what the commands print today
(tools/make_docs_examples.py wrote them; durations masked)."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
_SPEC = importlib.util.spec_from_file_location("make_docs_examples",
                                               ROOT / "tools" / "make_docs_examples.py")
assert _SPEC is not None and _SPEC.loader is not None
examples = importlib.util.module_from_spec(_SPEC)
_SPEC.loader.exec_module(examples)


def blocks() -> list[tuple[str, int, str]]:
    found = []
    for page in examples.PAGES:
        text = page.read_text(encoding="utf-8")
        for match in examples.BLOCK.finditer(text):
            found.append((page.relative_to(ROOT).as_posix(),
                          text.count("\n", 0, match.start()) + 1, match.group(1)))
    return found


@pytest.mark.parametrize(("page", "line", "block"), blocks(),
                         ids=[f"{p}:{n}" for p, n, _ in blocks()])
def test_console_example_is_current(page: str, line: int, block: str) -> None:
    assert examples.commands(block), f"{page}:{line}: a console block without a command"
    with examples.scratch() as folder:
        fresh = examples.render(block, Path(folder))
    assert examples.mask(fresh) == examples.mask(block), (
        f"{page}:{line} is out of date: run python tools/make_docs_examples.py")
