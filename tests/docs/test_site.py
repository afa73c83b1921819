"""The documentation site builds without a warning (``mkdocs build --strict``): every
page in the nav, every link and anchor found, every API reference resolved."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def test_mkdocs_build_strict(tmp_path: Path) -> None:
    pytest.importorskip("mkdocs", reason="mkdocs is in the test extra")
    done = subprocess.run(
        [sys.executable, "-m", "mkdocs", "build", "--strict", "--site-dir", str(tmp_path)],
        cwd=ROOT, capture_output=True, text=True, timeout=600,
        env={**os.environ, "NO_MKDOCS_2_WARNING": "1"})
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
    api = (tmp_path / "api" / "index.html").read_text(encoding="utf-8")
    assert "fkine" in api and "JointLimitError" in api  # the docstrings are in
    # the docstrings' Sphinx roles are links or code (docs/hooks/sphinx_roles.py), never
    # raw markup, and their doctests code blocks, not nested block quotes
    import re

    raw = re.findall(r":(?:class|func|meth|attr|mod|data|exc):`", api)
    assert not raw, f"{len(raw)} raw Sphinx roles in the API reference"
    assert api.count('class="autorefs autorefs-internal"') >= 50
    assert "<blockquote>" not in api and '<span class="gp">&gt;&gt;&gt; </span>' in api
    shutil.rmtree(tmp_path)


def test_every_page_is_in_the_nav() -> None:
    nav = (ROOT / "mkdocs.yml").read_text(encoding="utf-8")
    missing = [p.name for p in (ROOT / "docs").glob("*.md") if p.name not in nav]
    assert not missing, f"pages missing from mkdocs.yml's nav: {missing}"


def test_readme_is_short_and_its_quick_start_is_what_ci_runs() -> None:
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    assert len(readme.splitlines()) <= 350
    quick = readme.split("## Quick start", 1)[1].split("\n## ", 1)[0]
    commands = [block.split("\n", 1)[1].strip() for block in quick.split("```bash")[1:]]
    commands = [c.split("```")[0].strip() for c in commands]
    assert len(commands) == 2 and "acdm model examples/paper-6dof.yaml" in commands[0]
    ci = (ROOT / ".ci" / "run").read_text(encoding="utf-8")
    assert commands[1] in ci.splitlines()
