"""Physically valid build plans (issue 30, point 1): a mount holds one module at a time,
every state is checked at rest, ties go to the plan that uses the modules at hand."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

import acdm
from acdm.errors import ModelError
from acdm.reconfig.assembly import assembly_of
from acdm.reconfig.safety import overfull, rest_check


def robot(expression: str, **types: str) -> dict[str, Any]:
    return {"name": "r", "expression": expression,
            "modules": {n: {"type": t} for n, t in types.items()}}


A = robot("R1 * R2", R1="Type2", R2="Type2")
B = robot("R3 * R1 * R2", R1="Type2", R2="Type2", R3="Type3")


def test_a_module_leaves_the_base_before_another_goes_there() -> None:
    plan = acdm.reconfiguration(A, B)
    assert plan.cost == 3.0
    assert [op.kind for op in plan.operations] == ["detach", "attach", "attach"]
    assert plan.steps[0].robot is None  # R1 · R2 set aside, nothing on the base
    assert [names for names, _ in plan.steps[0].bench] == [("R1", "R2")]
    for step in plan.steps:
        if step.robot is not None:
            a = assembly_of(step.robot)
            assert len(a.children(None)) == 1 and not overfull(a)
        assert all(r.checked and not r.colliding for r in step.rest)
    assert "nothing on the base" in plan.text()
    assert plan.to_data()["steps"][0]["robot"] is None


def test_two_modules_on_the_base_collide_at_rest() -> None:
    # the robot the old plan left after its first step: the checker sees the overlap
    both = acdm.load(robot("R3 + R1_1 * R2_1", R1="Type2", R2="Type2", R3="Type3"))
    assert overfull(assembly_of(both.description)) == ((None, None),)
    found = rest_check(both.description)
    assert found.checked and found.colliding
    assert bool(both.in_collision(np.zeros(both.dof)))


def test_siblings_that_trade_surfaces_turn_in_one_step() -> None:
    a = robot("L1_2 * (R2 + L3)", L1="Link100", R2="Type2", L3="Link100")
    a["attach"] = {"L3": 3}
    b = robot("L1_3 * (R2 + L3)", L1="Link100", R2="Type2", L3="Link100")
    b["attach"] = {"L3": 2}
    plan = acdm.reconfiguration(a, b)
    assert plan.counts() == {"detach": 0, "turn": 2, "swap": 0, "attach": 0}
    assert len(plan.steps) == 1 and len(plan.steps[0].operations) == 2
    assert "actions 1–2 in one go, holding the loose part" in plan.text()
    assert not overfull(assembly_of(plan.steps[0].robot))


def test_ties_use_the_modules_at_hand() -> None:
    c = robot("R1 * L2 * R3", R1="Type2", L2="Link100", R3="Type2")
    d = robot("R1 * R2 * L3", R1="Type2", R2="Type2", L3="Link100")
    plan = acdm.reconfiguration(c, d)
    assert plan.cost == 4.0
    assert plan.counts()["swap"] == 0  # two swaps cost 4 too but take two new modules
    assert all(op.source != "inventory" for op in plan.operations)


def test_an_inventory_bounds_the_new_modules() -> None:
    with pytest.raises(ModelError, match=r"needs 1 more module.*Type3.*inventory has 0"):
        acdm.reconfiguration(A, B, inventory={})
    assert acdm.reconfiguration(A, B, inventory={"Type3": 1}).cost == 3.0
    # a swap that needs a Type3 from the inventory: without one, detach and attach
    e = robot("R1 * R2", R1="Type2", R2="Type3")
    f = robot("R1 * R2", R1="Type2", R2="Type2")
    assert acdm.reconfiguration(e, f, costs={"swap": 1}).counts()["swap"] == 1
    with pytest.raises(ModelError, match="Type2"):
        acdm.reconfiguration(e, f, inventory={})
    plan = acdm.reconfiguration(e, f, inventory={"Type2": 1}, costs={"swap": 1})
    assert plan.counts()["swap"] == 1 and plan.cost == 1.0
