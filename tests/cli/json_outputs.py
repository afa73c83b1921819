"""Every command's real ``--format json`` output, for the schema test (one process).

Each entry names the schema (``docs/schemas/<name>.schema.json``) and the command line;
``{tmp}`` is a scratch folder, ``{ex}`` the examples folder.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import yaml

from tests.cli.conftest import EXAMPLES, run_cli
from tests.sets import IMPROV

PAPER = str(EXAMPLES / "paper-6dof.yaml")
STEWART = str(EXAMPLES / "stewart-6ups.yaml")
ZERO = "0 0 0 0 0 0"
COMMANDS: tuple[tuple[str, tuple[str, ...]], ...] = (
    ("parse", ("parse", "R1 * (R2 + L3) * R4")),
    ("check", ("check", PAPER)),
    ("check", ("check", str(EXAMPLES / "design-inventory.yaml"))),
    ("catalog", ("catalog",)),
    ("catalog", ("catalog", "--show", "Type1")),
    ("catalog", ("catalog", "--catalog", str(IMPROV))),
    ("catalog", ("catalog", "--catalog", str(EXAMPLES / "catalog-user.yaml"))),
    ("model", ("model", PAPER, "--no-progress")),
    ("model", ("model", str(EXAMPLES / "five-bar.yaml"), "--no-progress")),
    ("dh", ("dh", PAPER)),
    ("fk", ("fk", PAPER, "--q", "0 0.1 0 0 0 0")),
    ("fk", ("fk", PAPER, "--q", ZERO, "--all")),
    ("fk", ("fk", STEWART, "--q", "650 650 650 650 650 650")),
    ("ik", ("ik", PAPER, "--xyz", "0 -111 1394")),
    ("ik", ("ik", PAPER, "--xyz", "0 -111 1394", "--rpy", "0 0 0")),
    ("torque", ("torque", PAPER, "--q", ZERO, "--payload", "5kg")),
    ("torque", ("torque", STEWART, "--q", "650 650 650 650 650 650", "--payload", "5kg")),
    ("workspace", ("workspace", PAPER, "--samples", "2000", "--no-progress")),
    ("plot", ("plot", PAPER, "--q", ZERO, "-o", "{tmp}/robot.png")),
    ("animate", ("animate", PAPER, "--path", "0 0 0 0 0 0; 0.3 0.3 0 0 0 0", "-o",
                 "{tmp}/motion.gif", "--frames", "3", "--no-progress")),
    ("simulate", ("simulate", PAPER, "--from", ZERO, "--to", "0.3 0.3 0 0 0 0", "-o",
                  "{tmp}/sim", "--frames", "3", "--no-progress")),
    ("export", ("export", PAPER, "--urdf", "{tmp}/paper.urdf")),
    ("import", ("import", str(EXAMPLES / "ur5-standard-dh.csv"), "--convention", "standard",
                "-o", "{tmp}/ur5.yaml")),
    ("diff", ("diff", PAPER, str(EXAMPLES / "spherical-wrist-6dof.yaml"))),
)
#: A small design search (the one of tests/cli/test_design_cmd.py).
INVENTORY = {"name": "tiny", "modules": {"Type2": 1, "Type3": 2}, "dof": 3,
             "surfaces": [1, 2], "tool": {"xyz": [0, 0, 20]}}
TASK = {"name": "one-point", "targets": [{"xyz": [417.5, 129.1, 166]}],
        "payload": {"mass": 1}, "ik": {"restarts": 4}}


def design_commands(tmp: Path) -> tuple[tuple[str, tuple[str, ...]], ...]:
    """The design run and its ``design show`` on the small search."""
    inv, task = tmp / "inv.yaml", tmp / "task.yaml"
    inv.write_text(yaml.safe_dump(INVENTORY, sort_keys=False))
    task.write_text(yaml.safe_dump(TASK, sort_keys=False))
    db = str(tmp / "r.db")
    return (("design", ("design", str(inv), str(task), "-o", db, "--single-process",
                        "--no-progress")),
            ("design", ("design", "show", db, "--top", "3")))


def run_json(argv: tuple[str, ...], tmp: Path) -> Any:
    """Run one command with ``--format json`` and parse what it printed."""
    args = [a.replace("{tmp}", str(tmp)) for a in argv]
    r = run_cli(*args, "--format", "json")
    assert r.code in (0, 1), f"{args}: exit {r.code}: {r.err}"
    return json.loads(r.out)
