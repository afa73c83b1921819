"""The plan's cost equals a brute-force search over physically valid operation sequences
(tests/reconfig/brute.py: a mount holds one module at a time), on random small robots
(serial chains and trees, up to 5 modules each); every intermediate robot and bench
piece holds one module per mount and its collision check at rest is what acdm.load(...)
.in_collision(q = 0) of the piece, written as a robot file and read again, says."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

import acdm
from acdm.catalog import builtin_catalog
from acdm.catalog.symmetry import surface_classes
from acdm.io.robot_writer import robot_mapping as file_mapping
from acdm.reconfig.assembly import Assembly, assembly_of
from acdm.reconfig.check import check_description
from tests.reconfig import brute
from tests.reconfig.brute import Node, node

COSTS = [
    {"detach": 1, "attach": 1, "turn": 1, "swap": 2},
    {"detach": 1, "attach": 1, "turn": 3, "swap": 1},   # a turn dearer than redoing
    {"detach": 2, "attach": 1, "turn": 1, "swap": 5},   # not symmetric
]


def test_the_brute_force_knows_the_catalog_symmetry() -> None:
    cat = builtin_catalog()
    for t, classes in brute.CLASSES.items():
        assert [set(c) for c in surface_classes(cat[t], brute.CODES)] == list(classes)


@st.composite
def trees(draw: st.DrawFn, most: int = 4) -> Node:
    n = draw(st.integers(1, most))
    types = [draw(st.sampled_from(sorted(brute.KIND))) for _ in range(n)]
    parents = [draw(st.integers(0, k - 1)) for k in range(1, n)]
    codes = [draw(st.sampled_from(brute.CODES)) for _ in range(1, n)]

    def build(i: int) -> list[Node]:
        return [node(types[k], codes[k - 1], build(k)) for k in range(1, n)
                if parents[k - 1] == i]

    return node(types[0], 0, build(0))


def node_of(a: Assembly) -> Node:
    """The brute-force tree of a (single-rooted) assembly."""
    def build(name: str, at: int) -> Node:
        kids = [build(j.child, j.at if isinstance(j.at, int) else 0)
                for j in a.children(name)]
        return node(a.module(name).type or "", at, kids)

    roots = a.children(None)
    assert len(roots) == 1
    return build(roots[0].child, 0)


def one_per_mount(n: Node) -> bool:
    """Whether no module of the tree ``n`` carries two modules on one surface."""
    codes = [k[1] for k in n[2]]
    return len(codes) == len(set(codes)) and all(one_per_mount(k) for k in n[2])


def rest_collides(description: Any) -> bool:
    """Self-collision at q = 0 of a robot written as a robot file and read again."""
    robot = acdm.load(file_mapping(description))
    return bool(robot.in_collision(np.zeros(robot.dof)))


def check_plan(plan: Any, b: Node) -> None:
    """Every step's robot and bench piece loads back from a robot file, builds, holds one
    module per mount and collides at rest as reported; the last robot is B."""
    for step in plan.steps:
        rest = {r.where: r for r in step.rest}
        states = [("robot", step.robot)] if step.robot is not None else []
        states += [("bench: " + " · ".join(names), d) for names, d in step.bench]
        assert len(rest) == len(states)
        for where, d in states:
            assert d is not None  # trees of these types are always writable
            again = acdm.load(file_mapping(d))
            check_description(again.description)
            assert one_per_mount(node_of(assembly_of(again.description)))
            assert rest[where].checked
            assert rest[where].colliding == rest_collides(d), where
        # the robot stands on one mount: at most one module on the base
        if step.robot is not None:
            assert len(assembly_of(step.robot).children(None)) == 1
    # the states between two robots free at rest are free at rest too
    if not rest_collides(plan.source) and not rest_collides(plan.target):
        assert not any(r.colliding for step in plan.steps for r in step.rest)
    final = assembly_of(plan.steps[-1].robot) if plan.steps else assembly_of(plan.source)
    assert brute.canonical(node_of(final)) == brute.canonical(b)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(a=trees(), b=trees(), which=st.integers(0, len(COSTS) - 1))
def test_cost_equals_the_brute_force_search(a: Node, b: Node, which: int) -> None:
    _check(a, b, which)


def _check(a: Node, b: Node, which: int, max_states: int | None = None) -> None:
    assume(one_per_mount(a) and one_per_mount(b))
    costs = COSTS[which]
    plan = acdm.reconfiguration(brute.robot_mapping(a, "a"), brute.robot_mapping(b, "b"),
                                costs=costs)
    assert plan.cost == sum(op.cost for op in plan.operations)
    limit = max(brute.size(a), brute.size(b)) + 1
    assert brute.distance(a, b, costs, cap=plan.cost, limit=limit,
                          max_states=max_states) == plan.cost
    check_plan(plan, b)


@settings(max_examples=6, deadline=None)
@given(a=trees(most=5), b=trees(most=5), which=st.integers(0, len(COSTS) - 1))
def test_cost_equals_the_brute_force_search_five_modules(a: Node, b: Node, which: int) -> None:
    """As above on robots of up to five modules, where the brute force's search can grow
    past minutes (its states grow exponentially with the plan's cost): pairs whose
    search would visit more than 100,000 states are discarded (a count, not a time, so
    the examples kept do not depend on the machine)."""
    try:
        _check(a, b, which, max_states=100_000)
    except brute.TooLarge:
        assume(False)


@settings(max_examples=40, deadline=None)
@given(a=trees(), b=trees())
def test_symmetric_where_the_costs_are(a: Node, b: Node) -> None:
    assume(one_per_mount(a) and one_per_mount(b))
    ma, mb = brute.robot_mapping(a, "a"), brute.robot_mapping(b, "b")
    forth, back = acdm.reconfiguration(ma, mb), acdm.reconfiguration(mb, ma)
    assert forth.costs.symmetric
    assert forth.cost == back.cost
    check_plan(back, a)


@pytest.mark.parametrize(("a", "b", "expected"), [
    # a wrist of two modules moves intact from the end of the arm to its base module:
    # an ordered tree edit distance cannot keep both pieces (it keeps ancestors in order)
    (node("Type2", 0, [node("Link100", 1, [node("Link100", 2, [
        node("Type2", 1, [node("Type2", 1)])])])]),
     node("Type2", 0, [node("Type2", 1, [node("Type2", 1, [
        node("Link100", 1, [node("Link100", 2)])])])]), 4.0),
    # a link in the middle: detach the distal piece, attach the link, attach the piece
    (node("Type2", 0, [node("Type2", 2, [node("Type2", 1)])]),
     node("Type2", 0, [node("Link100", 2, [node("Type2", 1, [node("Type2", 1)])])]), 3.0),
])
def test_known_plans(a: Node, b: Node, expected: float) -> None:
    plan = acdm.reconfiguration(brute.robot_mapping(a, "a"), brute.robot_mapping(b, "b"))
    assert plan.cost == expected
    costs = COSTS[0]
    assert brute.distance(a, b, costs, cap=expected, limit=6) == expected
    check_plan(plan, b)
