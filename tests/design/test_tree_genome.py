"""The tree genome against the enumeration: every enumerated tree is valid, and random,
mutated, crossed and neighbouring trees are enumerated trees (canonical form)."""

from __future__ import annotations

import numpy as np
import pytest

from acdm.design.inventory import load_inventory
from acdm.design.tree_genome import (
    cross_trees,
    is_valid_tree,
    mutate_tree,
    random_tree,
    tree_neighbours,
)
from acdm.design.trees import enumerate_trees
from tests.design.test_trees import SMALL_TREES


@pytest.mark.parametrize("name", sorted(SMALL_TREES))
def test_tree_genomes_are_enumerated_trees(name: str) -> None:
    inv = load_inventory(SMALL_TREES[name])
    trees = list(enumerate_trees(inv))
    keys = {t.key for t in trees}
    assert all(is_valid_tree(inv, t) for t in trees)
    rng = np.random.default_rng(2)
    seen = set()
    for _ in range(300):
        a, b = random_tree(inv, rng), random_tree(inv, rng)
        for t in (a, mutate_tree(inv, a, rng), cross_trees(inv, a, b, rng)):
            assert is_valid_tree(inv, t) and t.key in keys, t.key
            seen.add(t.key)
    assert len(seen) >= 0.5 * len(keys), (len(seen), len(keys))


@pytest.mark.parametrize("name", sorted(SMALL_TREES))
def test_tree_neighbours_connect_the_space(name: str) -> None:
    """Neighbours are distinct enumerated trees, never the tree itself, and the
    neighbour relation joins every tree of the space to the first one."""
    inv = load_inventory(SMALL_TREES[name])
    trees = {t.key: t for t in enumerate_trees(inv)}
    near = {}
    for key, t in trees.items():
        ns = tree_neighbours(inv, t)
        assert len({n.key for n in ns}) == len(ns) and key not in {n.key for n in ns}
        assert all(n.key in trees for n in ns)
        near[key] = [n.key for n in ns]
    start = next(iter(trees))
    reached, todo = {start}, [start]
    while todo:
        for n in near[todo.pop()]:
            if n not in reached:
                reached.add(n)
                todo.append(n)
    assert reached == set(trees)
