"""The genome of the evolutionary search over trees, ``B · (C1 + … + Ck)``.

A tree genome is a :class:`~acdm.design.trees.TreeCandidate`. As for serial chains
(:mod:`acdm.design.genome`), every genome the operators return is valid for the
inventory and in the enumeration's canonical form (:func:`canonical`): surfaces replaced
by their symmetry class's representative, the trunk's last module on its default
surface, arms listed by attach surface, two arms never on one surface. So two genomes
are equal exactly when :func:`acdm.design.trees.enumerate_trees` lists them once.

>>> import numpy as np
>>> from acdm.design.inventory import load_inventory
>>> inv = load_inventory({"modules": {"Type1": 1, "Type3": 2, "Link100": 1}, "dof": 3,
...                       "arms": 2, "surfaces": [1, 2, 4]})
>>> rng = np.random.default_rng(0)
>>> t = random_tree(inv, rng)
>>> all(is_valid_tree(inv, x) for x in (t, mutate_tree(inv, t, rng), cross_trees(inv, t, t, rng)))
True
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from acdm.design.inventory import Inventory
from acdm.design.trees import Part, TreeCandidate

__all__ = ["canonical", "cross_trees", "is_valid_tree", "mutate_tree", "random_tree",
           "tree_neighbours"]

Rng = np.random.Generator
Chain = list[tuple[int, int]]  # (stock index, surface code) per module


def _limits(inv: Inventory) -> tuple[tuple[int, int], tuple[int, int]]:
    """The trunk's and each arm's module count, as :func:`enumerate_trees` reads them."""
    k = inv.arms
    trunk = inv.trunk_modules or (1, max(1, inv.modules[1] - k))
    arm = inv.arm_modules or (1, inv.modules[1])
    return trunk, arm


def _code(inv: Inventory, stock: int, code: int, fixed: int | None) -> int | None:
    """``code`` in canonical form: ``fixed`` where the position fixes it, else the
    representative of its symmetry class (``None`` if the type has no such surface)."""
    if fixed is not None:
        return fixed
    for cls in inv.stock[stock].classes:
        if code in cls:
            return cls[0]
    return None


def canonical(inv: Inventory, trunk: Chain, arms: Sequence[tuple[int, Chain]]
              ) -> TreeCandidate | None:
    """The tree of these modules in canonical form (module docstring), or ``None`` if
    it breaks a rule of the inventory (counts, lengths, joints, the base, surfaces)."""
    if not trunk or len(arms) != inv.arms or any(not a for _, a in arms):
        return None
    (t_lo, t_hi), (a_lo, a_hi) = _limits(inv)
    used = len(trunk) + sum(len(a) for _, a in arms)
    if not (t_lo <= len(trunk) <= t_hi and inv.modules[0] <= used <= inv.modules[1]):
        return None
    if any(not a_lo <= len(a) <= a_hi for _, a in arms):
        return None
    every = [s for s, _ in trunk] + [s for _, a in arms for s, _ in a]
    if any(every.count(i) > st.count for i, st in enumerate(inv.stock)):
        return None
    dof = sum(1 for s in every if inv.stock[s].is_joint)
    if not inv.dof[0] <= dof <= inv.dof[1]:
        return None
    if inv.base is not None and trunk[0][0] != inv.base[0]:
        return None
    top = inv.stock[trunk[-1][0]]
    attach = [c for c, _ in arms]
    if len(set(attach)) != len(attach) or any(c not in top.surfaces for c in attach):
        return None
    parts: list[Part] = []
    for p, (s, c) in enumerate(trunk):
        fixed = None
        if p == len(trunk) - 1:
            fixed = inv.stock[s].default_surface
        elif p == 0 and inv.base is not None and inv.base[1] is not None:
            fixed = inv.base[1]
        code = _code(inv, s, c, fixed)
        if code is None:
            return None
        parts.append((inv.stock[s].type, inv.stock[s].kind, code))
    out = []
    for c, arm in sorted(arms, key=lambda a: a[0]):
        items: list[Part] = []
        for p, (s, code_in) in enumerate(arm):
            last = p == len(arm) - 1 and inv.tool_surface != "any"
            code = _code(inv, s, code_in, inv.stock[s].default_surface if last else None)
            if code is None:
                return None
            items.append((inv.stock[s].type, inv.stock[s].kind, code))
        out.append((c, tuple(items)))
    return TreeCandidate(-1, tuple(parts), tuple(a for _, a in out), tuple(c for c, _ in out))


def _chains(inv: Inventory, t: TreeCandidate) -> tuple[Chain, list[tuple[int, Chain]]]:
    trunk = [(inv.index(ty), c) for ty, _, c in t.trunk]
    arms = [(code, [(inv.index(ty), c) for ty, _, c in arm])
            for code, arm in zip(t.attach, t.arms, strict=True)]
    return trunk, arms


def is_valid_tree(inv: Inventory, t: TreeCandidate) -> bool:
    """Whether the enumeration (with symmetric surfaces merged) lists ``t``."""
    trunk, arms = _chains(inv, t)
    c = canonical(inv, trunk, arms)
    return c is not None and c.key == t.key


def random_tree(inv: Inventory, rng: Rng) -> TreeCandidate:
    """A valid tree drawn at random: the module counts of trunk and arms, how many of
    the modules are joints, which joints and links (without replacement from the
    stock), their order, surfaces and attach surfaces."""
    (t_lo, t_hi), (a_lo, a_hi) = _limits(inv)
    joints = [i for i, st in enumerate(inv.stock) for _ in range(st.count) if st.is_joint]
    links = [i for i, st in enumerate(inv.stock) for _ in range(st.count) if not st.is_joint]
    for _ in range(2000):
        lengths = [int(rng.integers(t_lo, t_hi + 1))] + [
            int(rng.integers(a_lo, a_hi + 1)) for _ in range(inv.arms)]
        n = sum(lengths)
        d = int(rng.integers(inv.dof[0], inv.dof[1] + 1))
        if not inv.modules[0] <= n <= inv.modules[1] or d > len(joints) or n - d > len(links) \
                or n < d:
            continue
        pool = [joints[int(i)] for i in rng.permutation(len(joints))[:d]] + [
            links[int(i)] for i in rng.permutation(len(links))[:n - d]]
        order = [pool[int(i)] for i in rng.permutation(n)]
        if inv.base is not None:
            if inv.base[0] not in order:
                continue
            order.remove(inv.base[0])
            order.insert(0, inv.base[0])
        chains: list[Chain] = []
        at = 0
        for m in lengths:
            chains.append([(s, _any(inv, s, rng)) for s in order[at:at + m]])
            at += m
        top = inv.stock[chains[0][-1][0]].surfaces
        if len(top) < inv.arms:
            continue
        attach = [int(top[int(i)]) for i in rng.permutation(len(top))[:inv.arms]]
        t = canonical(inv, chains[0], list(zip(attach, chains[1:], strict=True)))
        if t is not None:
            return t
    raise ValueError("the inventory allows no tree")  # pragma: no cover


def _any(inv: Inventory, stock: int, rng: Rng) -> int:
    codes = inv.stock[stock].surfaces
    return int(codes[int(rng.integers(len(codes)))])


def tree_neighbours(inv: Inventory, t: TreeCandidate) -> list[TreeCandidate]:
    """Every valid tree one change away from ``t``, in a fixed order: a module given
    another type or surface, two modules swapped or one moved (anywhere in the tree),
    a module inserted or removed, an arm moved to another attach surface."""
    trunk, arms = _chains(inv, t)
    chains = [trunk] + [a for _, a in arms]
    attach = [c for c, _ in arms]
    spots = [(g, p) for g, ch in enumerate(chains) for p in range(len(ch))
             if not (g == 0 and p == 0 and inv.base is not None)]
    options: list[tuple[list[Chain], list[int]]] = []

    def edit(changes: dict[int, Chain], codes: list[int] | None = None) -> None:
        options.append(([changes.get(g, ch) for g, ch in enumerate(chains)], codes or attach))

    for g, p in spots:
        ch = chains[g]
        s, c = ch[p]
        for k in range(len(inv.stock)):
            if k != s:
                edit({g: [*ch[:p], (k, c), *ch[p + 1:]]})
        for code in inv.stock[s].surfaces:
            if code != c:
                edit({g: [*ch[:p], (s, int(code)), *ch[p + 1:]]})
        edit({g: ch[:p] + ch[p + 1:]})
        for h, q in spots:
            if (h, q) <= (g, p):
                continue
            other = chains[h][q]
            if h == g:
                swapped = list(ch)
                swapped[p], swapped[q] = other, ch[p]
                edit({g: swapped})
            else:
                edit({g: [*ch[:p], other, *ch[p + 1:]],
                      h: [*chains[h][:q], ch[p], *chains[h][q + 1:]]})
        rest = ch[:p] + ch[p + 1:]
        for h in range(len(chains)):
            target = rest if h == g else chains[h]
            for q in range(len(target) + 1):
                if h == g and q == p:
                    continue
                moved = [*target[:q], ch[p], *target[q:]]
                edit({g: moved} if h == g else {g: rest, h: moved})
    for g, ch in enumerate(chains):
        start = 1 if g == 0 and inv.base is not None else 0
        for q in range(start, len(ch) + 1):
            for k, st in enumerate(inv.stock):
                for code in st.surfaces:
                    edit({g: [*ch[:q], (k, int(code)), *ch[q:]]})
    for j in range(len(attach)):
        for code in inv.stock[trunk[-1][0]].surfaces:
            if code not in attach:
                edit({}, [*attach[:j], int(code), *attach[j + 1:]])
    out: dict[str, TreeCandidate] = {}
    for new, codes in options:
        cand = canonical(inv, new[0], list(zip(codes, new[1:], strict=True)))
        if cand is not None and cand.key != t.key:
            out.setdefault(cand.key, cand)
    return list(out.values())


def mutate_tree(inv: Inventory, t: TreeCandidate, rng: Rng) -> TreeCandidate:
    """One random change (a random one of :func:`tree_neighbours`), or a random tree
    when no change keeps it valid."""
    near = tree_neighbours(inv, t)
    return near[int(rng.integers(len(near)))] if near else random_tree(inv, rng)


def cross_trees(inv: Inventory, a: TreeCandidate, b: TreeCandidate, rng: Rng
                ) -> TreeCandidate:
    """The trunk of ``a`` with each arm slot taken from ``a`` or ``b`` (by attach order);
    if that breaks a rule, ``a`` mutated."""
    trunk, arms_a = _chains(inv, a)
    _, arms_b = _chains(inv, b)
    pick = rng.integers(2, size=len(arms_a))
    arms = [arms_b[j] if pick[j] else arms_a[j] for j in range(len(arms_a))]
    child = canonical(inv, trunk, arms)
    return child if child is not None else mutate_tree(inv, a, rng)
