"""Every Python block of the README and of docs/ runs as written, each on its own (a
fresh namespace, from the repository's root, so that ``examples/...`` paths work), in a
temporary folder for what it writes."""

from __future__ import annotations

import os
import re
import warnings
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
BLOCK = re.compile(r"^```python\n(.*?)^```", re.MULTILINE | re.DOTALL)


def blocks() -> list[tuple[str, int, str]]:
    found = []
    for page in PAGES:
        text = page.read_text(encoding="utf-8")
        for match in BLOCK.finditer(text):
            line = text.count("\n", 0, match.start()) + 1
            found.append((page.relative_to(ROOT).as_posix(), line, match.group(1)))
    return found


@pytest.mark.parametrize(("page", "line", "code"), blocks(),
                         ids=[f"{p}:{n}" for p, n, _ in blocks()])
def test_python_block_runs(page: str, line: int, code: str, tmp_path: Path,
                           monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(ROOT)
    monkeypatch.setenv("ACDM_DOCS_OUT", str(tmp_path))
    namespace: dict[str, object] = {"__name__": "__docs__"}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        exec(compile(code, f"{page}:{line}", "exec"), namespace)  # the docs' own code
    for name in os.listdir(ROOT):
        assert not name.endswith((".urdf", ".xml", ".gif", ".db")) or (ROOT / name).is_dir(), \
            f"{page}:{line} wrote {name} into the repository; write under a temporary folder"
