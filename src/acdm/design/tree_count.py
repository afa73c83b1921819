"""How many trees an inventory allows, counted without listing them.

:func:`acdm.design.trees.enumerate_trees` lists trees one at a time (about 20,000 a
second); the evolutionary search needs the size of tree spaces far too large for that,
so it is counted here by dynamic programming over the modules used, following the
enumeration's rules (tests/design/test_trees.py checks the two agree on random
inventories).
"""

from __future__ import annotations

from math import comb

from acdm.design.inventory import Inventory
from acdm.design.trees import _range

__all__ = ["count_trees"]


def count_trees(inv: Inventory, *, prune: bool = True) -> int:
    """How many trees :func:`enumerate_trees` yields, counted without enumerating them:
    chains are counted by the modules they use (dynamic programming over positions),
    then ``k`` arms on ``k`` of the trunk's top surfaces by convolving the arms' counts
    within what the trunk leaves.

    >>> from acdm.design.inventory import load_inventory
    >>> from acdm.design.trees import enumerate_trees
    >>> inv = load_inventory({"modules": {"Type1": 1, "Type3": 2}, "dof": 3, "arms": 2,
    ...                       "surfaces": [1, 2, 3]})
    >>> count_trees(inv) == sum(1 for _ in enumerate_trees(inv))
    True
    """
    k = inv.arms
    lo, hi = inv.dof
    trunk_len = _range(inv.trunk_modules, (1, max(1, inv.modules[1] - k)))
    arm_len = _range(inv.arm_modules, (1, inv.modules[1]))
    base = inv.base[0] if inv.base is not None else None
    counts = tuple(st.count for st in inv.stock)
    free = [len(st.representatives if prune else st.surfaces) for st in inv.stock]
    tool = free if inv.tool_surface == "any" else [1] * len(free)
    joint = [st.is_joint for st in inv.stock]

    def chains(n: int, arm: bool) -> dict[tuple[tuple[int, ...], int], int]:
        """``{(modules used, last stock): chains}`` of length ``n`` (as _chains)."""
        states = {(tuple(0 for _ in counts), -1): 1}
        for p in range(n):
            nxt: dict[tuple[tuple[int, ...], int], int] = {}
            for (used, _), ways in states.items():
                for s in range(len(counts)):
                    if used[s] >= counts[s] or (p == 0 and not arm and base is not None
                                                and s != base):
                        continue
                    if p == n - 1:
                        w = tool[s] if arm else 1
                    elif p == 0 and not arm and inv.base is not None \
                            and inv.base[1] is not None:
                        w = 1
                    else:
                        w = free[s]
                    key = ((*used[:s], used[s] + 1, *used[s + 1:]), s)
                    nxt[key] = nxt.get(key, 0) + ways * w
            states = nxt
        return states

    arms_by_len: dict[int, dict[tuple[int, ...], int]] = {}
    for n in range(arm_len[0], arm_len[1] + 1):
        merged: dict[tuple[int, ...], int] = {}
        for (used, _), ways in chains(n, True).items():
            merged[used] = merged.get(used, 0) + ways
        arms_by_len[n] = merged
    total = 0
    for n in range(trunk_len[0], trunk_len[1] + 1):
        for (used_t, top_stock), ways_t in chains(n, False).items():
            budget = inv.modules[1] - n
            top = min(arm_len[1], budget - (k - 1) * arm_len[0])
            slots = comb(len(inv.stock[top_stock].surfaces), k)
            if top < arm_len[0] or slots == 0:
                continue
            options = [(u, w) for m in range(arm_len[0], top + 1)
                       for u, w in arms_by_len.get(m, {}).items()]
            dist = {tuple(0 for _ in counts): 1}
            for _ in range(k):
                nxt: dict[tuple[int, ...], int] = {}
                for U, ways in dist.items():
                    for u, w in options:
                        V = tuple(a + b for a, b in zip(U, u, strict=True))
                        if sum(V) > budget or any(
                                v + t > c for v, t, c in zip(V, used_t, counts, strict=True)):
                            continue
                        nxt[V] = nxt.get(V, 0) + ways * w
                dist = nxt
            for U, ways in dist.items():
                every = [a + b for a, b in zip(U, used_t, strict=True)]
                dof = sum(v for v, j in zip(every, joint, strict=True) if j)
                if lo <= dof <= hi and sum(every) >= inv.modules[0]:
                    total += ways_t * slots * ways
    return total
