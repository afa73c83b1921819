"""Rest-pose collisions avoided by reordering (issue 30): when a state of the fixed order
collides at rest and another order of the same operations does not, the plan takes that
order and says so; otherwise the collisions are reported as before."""

from __future__ import annotations

from collections import Counter
from types import SimpleNamespace
from typing import Any

import pytest

import acdm
from acdm.reconfig import reorder
from acdm.reconfig.assembly import assembly_of
from acdm.reconfig.costs import Costs
from acdm.reconfig.matching import match
from acdm.reconfig.plan import order_operations
from acdm.reconfig.signature import mechanism_signature

TYPES = {"R1": "Type2", "L2": "Link100", "L3": "Link100", "R4": "Type2", "L5": "Link100"}


def chain(codes: tuple[int, ...]) -> dict[str, Any]:
    names = list(TYPES)
    expr = " * ".join(f"{n}_{c}" for n, c in zip(names[:-1], codes, strict=True))
    return {"name": "c" + "".join(map(str, codes)), "expression": f"{expr} * {names[-1]}",
            "modules": {n: {"type": t} for n, t in TYPES.items()}}


# turning L2 onto R1's top first folds R4's head into R1's housing; turning L3 first
# does not (both ends are free at rest)
A, B = chain((2, 4, 2, 1)), chain((1, 1, 2, 1))


def _colliding(steps: Any) -> list[str]:
    return [r.where for s in steps[:-1] for r in s.rest if r.colliding]


def test_the_fixed_order_collides_the_plan_does_not() -> None:
    aa, ab = assembly_of(acdm.load(A).description), assembly_of(acdm.load(B).description)
    fixed, _ = order_operations(aa, ab, match(aa, ab, Costs()), Costs())
    assert _colliding(fixed) == ["robot"]  # the first order's step 1
    plan = acdm.reconfiguration(A, B)
    assert not any(r.colliding for s in plan.steps for r in s.rest)
    assert all(r.checked for s in plan.steps for r in s.rest)
    assert plan.cost == 2.0  # the same operations: two turns
    assert Counter(op.text for op in plan.operations) == Counter(
        op.text for s in fixed for op in s.operations)
    assert [op.module for op in plan.operations] == ["L3", "L2"]
    assert any("reordered" in n and "R1:housing – R4:head" in n for n in plan.notes)
    assert "note: the operations are reordered" in plan.text()
    assert plan.steps[-1].robot is not None
    assert mechanism_signature(plan.steps[-1].robot) == mechanism_signature(
        acdm.load(B).description)


def test_without_collision_checks_the_fixed_order_stays() -> None:
    plan = acdm.reconfiguration(A, B, collisions=False)
    assert [op.module for op in plan.operations] == ["L2", "L3"]
    assert not plan.notes and all(not s.rest for s in plan.steps)


def test_a_plan_free_at_rest_keeps_its_order() -> None:
    plan = acdm.reconfiguration(B, A)  # the other way: the fixed order is free
    assert [op.module for op in plan.operations] == ["L2", "L3"] and not plan.notes


def test_when_no_order_is_found_the_collision_is_reported(monkeypatch: pytest.MonkeyPatch
                                                          ) -> None:
    monkeypatch.setattr(reorder, "BUDGET", 0)
    plan = acdm.reconfiguration(A, B)
    assert [op.module for op in plan.operations] == ["L2", "L3"]
    assert any("no order of the same operations within 0 tries avoids it (the search "
               "stopped there" in n for n in plan.notes)
    assert "R1:housing – R4:head collide" in plan.text()


def test_the_search_stops_at_its_time_budget(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(reorder, "SECONDS", 0.0)
    plan = acdm.reconfiguration(A, B)
    assert [op.module for op in plan.operations] == ["L2", "L3"]
    assert any("within 0 s avoids it (the search stopped there; 0 orders tried)" in n
               for n in plan.notes)


def test_when_every_order_collides_the_note_says_so(monkeypatch: pytest.MonkeyPatch
                                                    ) -> None:
    """Every state the search checks collides (a rest check that always says so): it
    tries every order and the note says none avoids the collision, not a budget."""
    calls = []

    def colliding(d: object, where: str) -> Any:
        calls.append(where)
        return SimpleNamespace(colliding=True)

    monkeypatch.setattr(reorder, "rest_check", colliding)
    plan = acdm.reconfiguration(A, B)
    assert [op.module for op in plan.operations] == ["L2", "L3"]
    assert calls  # the search did check states
    notes = [n for n in plan.notes if "no order" in n]
    assert len(notes) == 1 and "no order of these operations avoids it (all were tried)" \
        in notes[0] and "tries" not in notes[0].split(";")[1]


@pytest.mark.parametrize("start", [(2, 3, 2, 1), (3, 4, 2, 1), (4, 5, 2, 1)])
def test_every_state_between_two_free_robots_is_free_when_an_order_allows(
        start: tuple[int, ...]) -> None:
    # in each, one of the two turn orders folds R4's head into R1's housing
    plan = acdm.reconfiguration(chain(start), B)
    assert plan.cost == 2.0
    assert any("reordered" in n for n in plan.notes)  # the fixed order collided
    assert all(r.checked and not r.colliding for s in plan.steps for r in s.rest)
