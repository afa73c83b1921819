"""Trees: the enumeration against brute force (every trunk, arms in every order and on
every surface), by the tree signature; the signature against the robots' geometry."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from acdm.design.inventory import Inventory, load_inventory
from acdm.design.tree_count import count_trees
from acdm.design.trees import (
    TreeCandidate,
    enumerate_trees,
    tree_from_key,
    tree_signature,
)
from acdm.errors import FileError
from acdm.io.robot_file import load_description
from acdm.robot import Robot

SMALL_TREES = {
    "two-arms-one-joint-each": {"modules": {"Type1": 1, "Type3": 2}, "dof": 3, "arms": 2,
                                "surfaces": [1, 2, 3, 4], "arm_modules": 1},
    "arms-with-links": {"modules": {"Type2": 1, "Type3": 2, "Link100": 1},
                        "dof": 3, "arms": 2, "module_count": {"min": 3, "max": 4},
                        "surfaces": [1, 2, 3], "trunk": 1, "arm_modules": {"min": 1, "max": 2}},
    "three-arms-fixed-base": {"modules": {"Type1": 1, "Type2": 1, "Type3": 2}, "dof": 4,
                              "arms": 3, "surfaces": [1, 2, 3, 4], "arm_modules": 1,
                              "base": {"type": "Type1"}},
    "link-trunk": {"modules": {"Link100": 1, "Type3": 3}, "dof": 3, "arms": 2,
                   "module_count": {"min": 3, "max": 4}, "surfaces": [1, 2, 3],
                   "trunk": {"min": 1, "max": 2}, "arm_modules": 1,
                   "tool_surface": "any"},
}


def _robot(c: TreeCandidate) -> Robot:
    return Robot(load_description(c.robot_mapping()))


def brute_force(inv: Inventory) -> list[TreeCandidate]:
    """Every tree by plain products: trunks of every length and surface, then arms as
    ordered tuples (every order), every attach surface; constraints checked last."""
    stock = inv.stock
    out = []
    trunk_len, arm_len = inv.trunk_modules, inv.arm_modules
    assert trunk_len is not None and arm_len is not None

    def chains(lengths: tuple[int, int], tool: bool):  # type: ignore[no-untyped-def]
        for n in range(lengths[0], lengths[1] + 1):
            for ss in itertools.product(range(len(stock)), repeat=n):
                opts = [stock[s].surfaces if not (p == n - 1 and tool and
                                                  inv.tool_surface == "default")
                        else (stock[s].default_surface,) for p, s in enumerate(ss)]
                if not tool:
                    opts[-1] = (stock[ss[-1]].default_surface,)
                for codes in itertools.product(*opts):
                    yield tuple((stock[s].type, stock[s].kind, c)
                                for s, c in zip(ss, codes, strict=True))

    arms = list(chains(arm_len, True))
    for trunk in chains(trunk_len, False):
        if inv.base is not None and trunk[0][0] != stock[inv.base[0]].type:
            continue
        carrier = next(s for s in stock if s.type == trunk[-1][0])
        for picked in itertools.product(arms, repeat=inv.arms):
            for attach in itertools.permutations(carrier.surfaces, inv.arms):
                parts = [*trunk, *(p for a in picked for p in a)]
                types = [p[0] for p in parts]
                if any(types.count(s.type) > s.count for s in stock):
                    continue
                dof = sum(1 for p in parts if p[1] != "L")
                if not (inv.dof[0] <= dof <= inv.dof[1]
                        and inv.modules[0] <= len(parts) <= inv.modules[1]):
                    continue
                out.append(TreeCandidate(-1, trunk, tuple(picked), tuple(attach)))
    return out


@pytest.mark.parametrize("name", sorted(SMALL_TREES))
def test_trees_are_brute_force_by_signature(name: str) -> None:
    inv = load_inventory(SMALL_TREES[name])
    brute = brute_force(inv)
    classes = {tree_signature(_robot(c)) for c in brute}
    stream = list(enumerate_trees(inv))
    assert len({c.key for c in stream}) == len(stream), "the stream repeats a tree"
    sigs = [tree_signature(_robot(c)) for c in stream]
    assert set(sigs) == classes, "a mechanism is missing or unknown to brute force"
    assert len(stream) < len(brute)  # arm orders and symmetric surfaces merged
    for c in stream:
        assert tree_from_key(c.key, c.index) == c


def test_tree_signature_is_the_mechanism() -> None:
    """Arms swapped, or both turned by the trunk's joint to other side faces: the same
    signature, and the same tool positions (with the joint offset); one arm moved to
    another face alone: another signature."""
    def tree(a: int, b: int, order: bool = True) -> Robot:
        arms = ((("Type3", "R", 1),), (("Type2", "R", 1),))
        attach = (a, b)
        if not order:
            arms, attach = arms[::-1], attach[::-1]
        return _robot(TreeCandidate(0, (("Type1", "R", 1),), arms, attach))

    base = tree_signature(tree(2, 4))
    assert tree_signature(tree(2, 4, order=False)) == base
    assert tree_signature(tree(3, 5)) == base  # both arms turned 90° about R1
    assert tree_signature(tree(2, 3)) != base
    a, b = tree(2, 4), tree(3, 5)
    q = np.array([0.3, -0.2, 0.5])
    qb = q.copy()
    qb[0] -= np.pi / 2
    ends = [sorted(np.round(r.fkine(x, e)[:3, 3], 6).tolist() for e in r.end_effectors)
            for r, x in ((a, q), (b, qb))]
    assert ends[0] == ends[1]


@st.composite
def _tree_inventories(draw: st.DrawFn) -> dict[str, object]:
    types = draw(st.lists(st.sampled_from(["Type1", "Type2", "Type3", "Link100", "Linear150"]),
                          min_size=1, max_size=3, unique=True))
    modules = {t: draw(st.integers(1, 3)) for t in types}
    total = sum(modules.values())
    arms = draw(st.integers(2, 3))
    assume(total > arms)
    lo = draw(st.integers(arms + 1, min(total, 5)))
    spec: dict[str, object] = {
        "modules": modules, "arms": arms,
        "dof": {"min": draw(st.integers(0, 2)), "max": draw(st.integers(2, 5))},
        "module_count": {"min": lo, "max": draw(st.integers(lo, min(total, 5)))},
        "surfaces": draw(st.sampled_from([[1, 2, 3], [1, 2, 4], [1, 2, 3, 4, 5]])),
        "tool_surface": draw(st.sampled_from(["default", "any"])),
    }
    if draw(st.booleans()):
        spec["base"] = {"type": types[0]}
    if draw(st.booleans()):
        spec["trunk"] = {"min": 1, "max": draw(st.integers(1, 2))}
    return spec


@settings(max_examples=40, deadline=None)
@given(_tree_inventories(), st.booleans())
def test_tree_count_is_the_enumeration(spec: dict[str, object], prune: bool) -> None:
    """count_trees (dynamic programming) equals the number of trees enumerated."""
    try:
        inv = load_inventory(spec)
    except FileError:
        assume(False)
    counted = count_trees(inv, prune=prune)
    assume(counted <= 3000)  # enumerating is the slow side
    assert counted == sum(1 for _ in enumerate_trees(inv, prune=prune))
