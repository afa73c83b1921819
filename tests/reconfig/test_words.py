"""Plans in a technician's words (issue 30, point 2): joint type changes said as such,
D-H changes with old and new values, one action a numbered line, surface subscripts
only where they mean something."""

from __future__ import annotations

import re
from pathlib import Path

import yaml

import acdm

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
PAPER, WRIST = EXAMPLES / "paper-6dof.yaml", EXAMPLES / "spherical-wrist-6dof.yaml"


def test_a_change_to_intersecting_axes_is_said_as_such() -> None:
    plan = acdm.reconfiguration(PAPER, WRIST)
    texts = [op.text for op in plan.operations]
    assert any("make the joint between R4 and R5 intersecting (×)" in t for t in texts)
    assert any("make the joint between R5 and R6 intersecting (×)" in t for t in texts)
    # the D-H mount the paper's modules had is given with its values
    assert any("was per D-H alpha pi/2 rad, a 0 mm, d 111 mm, theta 0 rad" in t for t in texts)


def test_dh_changes_give_old_and_new_values() -> None:
    data = yaml.safe_load((EXAMPLES / "five-bar.yaml").read_text("utf-8"))
    longer = {**data, "modules": {**data["modules"], "L4": {"dh": {"a": 250}}}}
    plan = acdm.reconfiguration(data, longer)
    assert plan.cost == 1.0
    (op,) = plan.operations
    assert op.kind == "turn"
    assert op.text == ("re-mount L4 on R3 per its new D-H parameters (a 200 → 250 mm)")


def test_one_action_a_numbered_line_and_meaningful_subscripts() -> None:
    a = {"name": "a", "expression": "R1 * R2",
         "modules": {"R1": {"type": "Type2"}, "R2": {"type": "Type2"}}}
    b = {"name": "b", "expression": "R3 * R1 * R2",
         "modules": {"R1": {"type": "Type2"}, "R2": {"type": "Type2"}, "R3": {"type": "Type3"}}}
    plan = acdm.reconfiguration(a, b)
    numbered = [line for line in plan.text().splitlines() if re.match(r"\s*\d+\. ", line)]
    assert len(numbered) == len(plan.operations) == 3
    # the default surfaces are left out of the robots after each step
    assert str(plan.steps[-1].robot.expression) == "R³ · R¹ · R²"
    five = acdm.reconfiguration(EXAMPLES / "paper-6dof.yaml", WRIST)
    numbered = [line for line in five.text().splitlines() if re.match(r"\s*\d+\. ", line)]
    assert len(numbered) == len(five.operations)
    assert "; then " not in five.text()
