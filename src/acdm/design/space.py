"""The design space of an inventory: serial chains, trees or parallel mechanisms,
whichever it asks for.

One place decides (``Inventory.parallel``, ``Inventory.arms``), so the exhaustive and
the evolutionary searches, the store and the report treat them alike: :func:`stream`
enumerates, :func:`from_key` rebuilds a stored candidate, :func:`count` sizes the space.

>>> from acdm.design.inventory import load_inventory
>>> inv = load_inventory({"modules": {"Type1": 1, "Type3": 3}, "dof": 4, "arms": 2,
...                       "surfaces": [1, 2, 3]})
>>> count(inv, prune=False), count(inv)
(108, 72)
>>> c = next(iter(stream(inv)))
>>> from_key(c.key, c.index) == c
True
"""

from __future__ import annotations

from collections.abc import Iterator

from acdm.design.enumerate import Candidate, candidate_from_key, count_space, enumerate_candidates
from acdm.design.inventory import Inventory
from acdm.design.keys import split_key
from acdm.design.parallel_families import (
    ParallelCandidate,
    count_parallel,
    enumerate_parallel,
    parallel_from_key,
)
from acdm.design.tree_count import count_trees
from acdm.design.trees import TreeCandidate, enumerate_trees, tree_from_key

__all__ = ["AnyCandidate", "count", "from_key", "stream"]

AnyCandidate = Candidate | TreeCandidate | ParallelCandidate


def stream(inv: Inventory) -> Iterator[AnyCandidate]:
    """Every candidate of the inventory, one at a time, in a fixed order."""
    if inv.parallel is not None:
        yield from enumerate_parallel(inv)
    elif inv.arms > 1:
        yield from enumerate_trees(inv)
    else:
        yield from enumerate_candidates(inv)


def from_key(key: str, index: int = -1) -> AnyCandidate:
    """The candidate of a stored key (a tree's key names its attach surfaces)."""
    tail = split_key(key)[2]
    if tail.startswith("parallel "):
        return parallel_from_key(key, index)
    return tree_from_key(key, index) if tail.startswith("attach ") else candidate_from_key(
        key, index)


def count(inv: Inventory, *, prune: bool = True) -> int:
    """How many candidates :func:`stream` yields (``prune=False``: every surface)."""
    if inv.parallel is not None:
        return count_parallel(inv, prune=prune)
    return count_trees(inv, prune=prune) if inv.arms > 1 else count_space(inv, prune=prune)
