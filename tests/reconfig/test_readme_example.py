"""The README's reconfiguration example states what the command prints."""

from __future__ import annotations

import re
from pathlib import Path

from tests.cli.conftest import run_cli

ROOT = Path(__file__).resolve().parents[2]
COMMAND = "acdm diff examples/paper-6dof.yaml examples/spherical-wrist-6dof.yaml"


def test_readme_states_the_plan_the_command_prints() -> None:
    text = (ROOT / "README.md").read_text("utf-8")
    stated = re.search(re.escape(COMMAND) + r" +# (\d+) operations, cost (\d+)\n", text)
    assert stated is not None, "the README shows the command with its plan's size"
    r = run_cli(*COMMAND.split()[1:])
    assert r.code == 0, r.err
    printed = re.search(r"^(\d+) operations \(.*\), cost (\d+)$", r.out, re.MULTILINE)
    assert printed is not None
    assert printed.groups() == stated.groups()
