"""The README's reconfiguration example is what the command prints."""

from __future__ import annotations

from pathlib import Path

from tests.cli.conftest import run_cli

ROOT = Path(__file__).resolve().parents[2]
COMMAND = "acdm diff examples/paper-6dof.yaml examples/spherical-wrist-6dof.yaml"


def test_readme_shows_the_output_of_the_command() -> None:
    text = (ROOT / "README.md").read_text("utf-8")
    start = text.index(f"$ {COMMAND}\n") + len(f"$ {COMMAND}\n")
    shown = text[start:text.index("```", start)].rstrip("\n")
    r = run_cli(*COMMAND.split()[1:])
    assert r.code == 0, r.err
    assert shown == r.out.rstrip("\n")
