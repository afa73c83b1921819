"""acdm.reconfiguration on the example robots: equality up to the algebra, trees, closed
chains, costs, and every intermediate robot loaded back and checked."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest
import yaml

import acdm
from acdm.errors import ModelError, RobotFileError
from acdm.io.robot_writer import robot_mapping
from acdm.reconfig.assembly import assembly_of
from acdm.reconfig.check import check_description
from acdm.reconfig.signature import mechanism_signature

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
PAPER, WRIST = EXAMPLES / "paper-6dof.yaml", EXAMPLES / "spherical-wrist-6dof.yaml"


def robot(expression: str, **types: str) -> dict[str, Any]:
    return {"name": "r", "expression": expression,
            "modules": {n: {"type": t} for n, t in types.items()}}


def loaded_back(plan: Any) -> None:
    """Every step's robot, written as a robot file and read again, builds."""
    for step in plan.steps:
        check_description(acdm.load(robot_mapping(step.robot)).description)


def test_paper_robot_to_the_spherical_wrist() -> None:
    plan = acdm.reconfiguration(PAPER, WRIST)
    assert plan.cost == 8.0 and not plan.same_mechanism
    assert plan.counts() == {"detach": 1, "turn": 5, "swap": 0, "attach": 2}
    assert str(plan.steps[-1].robot.expression) == "R¹₂ · R²₄ · L⁷₂ · R³₄ · (R⁴₂ × R⁵₃ × R⁶)"
    assert mechanism_signature(plan.steps[-1].robot) == mechanism_signature(plan.target)
    loaded_back(plan)
    back = acdm.reconfiguration(WRIST, PAPER)
    assert back.cost == plan.cost
    loaded_back(back)


@pytest.mark.parametrize(("a", "b"), [
    (PAPER, EXAMPLES / "paper-6dof-formula1.yaml"),   # N terms, 90 deg: the same robot
    (robot("R1_2 * R2", R1="Type2", R2="Type3"), robot("R1_3 * R2_1", R1="Type2", R2="Type3")),
    (robot("R5_1 * L7", R5="Type1", L7="Link100"), robot("R1 * L2", R1="Type1", L2="Link100")),
])
def test_same_assembly_up_to_the_algebra_is_an_empty_plan(a: Any, b: Any) -> None:
    plan = acdm.reconfiguration(a, b)
    assert plan.steps == () and plan.cost == 0 and plan.same_mechanism


def test_same_kinematic_signature_is_an_empty_plan() -> None:
    # the link turns with R2 (a full turn, centre on the axis): its sides 2 and 3 are one
    # mechanism, which the surface classes of the link alone do not see
    types = {"R1": "Type2", "R2": "Type3", "L3": "Link100", "R4": "Type3"}
    a, b = robot("R1_1 * R2_1 * L3_2 * R4_1", **types), robot("R1_1 * R2_1 * L3_3 * R4_1", **types)
    assert mechanism_signature(acdm.load(a)) == mechanism_signature(acdm.load(b))
    plan = acdm.reconfiguration(a, b)
    assert plan.steps == () and plan.same_mechanism and "signature" in plan.reason
    other = robot("R1_1 * R2_2 * L3_2 * R4_1", **types)
    assert acdm.reconfiguration(a, other).cost == 1.0


def test_a_tree_is_built_from_an_arm() -> None:
    plan = acdm.reconfiguration(EXAMPLES / "arm-6dof.yaml", EXAMPLES / "torso-two-arms.yaml")
    assert plan.cost == 8.0
    assert any(op.source == "leftovers" for op in plan.operations)
    loaded_back(plan)
    final = assembly_of(plan.steps[-1].robot)
    target = assembly_of(plan.target)
    assert sorted(m.type or "" for m in final.modules) == sorted(m.type or ""
                                                               for m in target.modules)
    assert len(final.children("L7")) == 2  # the neck link carries both arms


def test_closed_chain_leg_changes() -> None:
    data = yaml.safe_load((EXAMPLES / "five-bar.yaml").read_text("utf-8"))
    longer = {**data, "expression": data["expression"].replace("R8 · L9", "R8 · L11 · L9"),
              "modules": {**data["modules"], "L11": {"dh": {"a": 50}}}}
    plan = acdm.reconfiguration(data, longer)
    # open the loop at L9 (held), attach the link, close the loop: one step
    assert plan.cost == 3.0 and len(plan.steps) == 1
    assert [op.kind for op in plan.operations] == ["detach", "attach", "attach"]
    for step in plan.steps:
        check_description(step.robot)
    assert str(plan.steps[-1].robot.expression) == str(acdm.load(longer).expression)
    assert acdm.reconfiguration(longer, data).cost == 3.0


def test_costs_can_be_overridden() -> None:
    dear_turns = acdm.reconfiguration(PAPER, WRIST, costs={"turn": 3})
    assert dear_turns.counts()["turn"] == 0
    assert dear_turns.cost == acdm.reconfiguration(
        PAPER, WRIST, costs={"turn": 2}).cost  # undo + redo costs 2 too
    a, b = robot("R1 * R2", R1="Type2", R2="Type2"), robot("R1 * R2", R1="Type2", R2="Type3")
    assert acdm.reconfiguration(a, b).counts()["swap"] == 1
    assert acdm.reconfiguration(a, b, costs={"swap": 5}).counts() == {
        "detach": 1, "turn": 0, "swap": 0, "attach": 1}
    with pytest.raises(ModelError, match="unknown operation 'glue'"):
        acdm.reconfiguration(a, b, costs={"glue": 1})
    with pytest.raises(ModelError, match="finite and ≥ 0"):
        acdm.reconfiguration(a, b, costs={"swap": -1})


def test_bad_input_is_a_located_error(tmp_path: Path) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: x\nexpression: R1 *\nmodules: {R1: {type: Type1}}\n")
    with pytest.raises(RobotFileError, match="expression"):
        acdm.reconfiguration(bad, PAPER)
