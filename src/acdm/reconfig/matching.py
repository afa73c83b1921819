"""Which modules and connectors of assembly A can stay as they are in assembly B.

The cost of turning A into B (docs/reconfiguration.md) is fixed by three choices:
which module of A plays which module of B (a module of another type costs a *swap*),
which joins of A are *kept* (both modules keep playing their parts and stay joined:
free when the join is the same, a *turn* when it moves to another surface), and
hence which joins are undone (every other join of A: a *detach* each, leftovers
included, so that spare modules go back to the shelf one by one) and made (every
other join of B: an *attach* each)::

    cost = detach · (|joins A| − kept) + attach · (|joins B| − kept) + Σ turns + Σ swaps

The kept joins form sub-assemblies common to A and B, anywhere in either robot (a
wrist may move to another arm as one piece). Finding the cheapest choice is a
maximum common sub-forest problem — NP-hard in general, and not an ordered tree edit
distance: an edit distance deletes a node by promoting its children for free and
keeps ancestors in order, which no connector operation does. It is solved exactly
as a small integer program (HiGHS, through :func:`scipy.optimize.milp`), a few
milliseconds for robots of tens of modules.

Among plans of equal cost the program prefers, in this order, the plan that takes the
fewest modules from the inventory (a technician uses the modules at hand first), the
one with the fewest operations, and the one whose modules keep their names (weights
far below any cost, so the cost stays the minimum). With an ``inventory`` (how many
modules of each type are there besides A's; ``{}``: only A's own) the plan takes no
more than that.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
from scipy.optimize import Bounds, LinearConstraint, milp
from scipy.sparse import lil_matrix

from acdm.catalog.symmetry import same_class
from acdm.errors import ModelError
from acdm.reconfig.assembly import Assembly, Join, Module
from acdm.reconfig.costs import Costs

__all__ = ["Matching", "inventory_needs", "join_cost", "match", "stock_key", "surface_class"]

# tie-breaks among equal plans (module docstring), as fractions of the smallest
# positive cost: fewer inventory modules, then fewer operations, then kept names
_TIE_INVENTORY, _TIE_OPERATIONS, _TIE_NAMES = 1e-4, 1e-6, 1e-8


@dataclass(frozen=True)
class Matching:
    """The cheapest choice (module docstring).

    Attributes:
        modules: ``(name in A, name in B)`` of every module that stays.
        kept: ``(join of A, join of B, turned)`` of every kept join.
        cost: The total cost.
    """

    modules: tuple[tuple[str, str], ...]
    kept: tuple[tuple[Join, Join, bool], ...]
    cost: float


def _same_place(ja: Join, jb: Join, a: Assembly, b: Assembly) -> bool:
    """Whether two joins are the same connector up to the algebra: equal, or on surfaces
    of one symmetry class (turning between them changes nothing; when the parent is
    swapped, a surface of its class before and one of its class after may meet)."""
    if (ja.style, ja.onto) != (jb.style, jb.onto):
        return False
    if a.module(ja.child).dh != b.module(jb.child).dh:
        return False
    if ja.at == jb.at:
        return True
    if not (isinstance(ja.at, int) and isinstance(jb.at, int)) or ja.parent is None:
        return False
    assert jb.parent is not None
    return bool(surface_class(a, a.module(ja.parent), ja.at)
                & surface_class(b, b.module(jb.parent), jb.at))


def surface_class(x: Assembly, parent: Module, code: int) -> set[int]:
    """The surfaces of ``parent`` that give the same mechanism as ``code``."""
    if parent.type is None or parent.dh is not None or x.catalog is None:
        return {code}
    mt = x.catalog[parent.type]
    return {c for c in mt.surface_codes if same_class(mt, code, c)}


def join_cost(ja: Join, jb: Join, a: Assembly, b: Assembly, costs: Costs) -> float | None:
    """Cost of keeping ``ja`` as ``jb`` (0, or a turn), or ``None`` when undoing and
    redoing it is cheaper."""
    if (ja.parent is None) != (jb.parent is None):
        return None
    if _same_place(ja, jb, a, b):
        return 0.0
    return costs.turn if costs.turn <= costs.detach + costs.attach else None


def _swap(ma: Module, mb: Module, costs: Costs) -> float:
    return 0.0 if ma.identity == mb.identity else costs.swap


def stock_key(m: Module) -> str:
    """The name of ``m``'s stock in an inventory: its type, or its kind letter (a module
    without a type)."""
    return m.type or m.kind.value


def inventory_needs(a: Assembly, b: Assembly) -> dict[str, int]:
    """The fewest modules of each stock that B needs besides A's own."""
    need: dict[str, int] = {}
    for m in b.modules:
        need[stock_key(m)] = need.get(stock_key(m), 0) + 1
    for m in a.modules:
        if stock_key(m) in need:
            need[stock_key(m)] -= 1
    return {k: n for k, n in need.items() if n > 0}


def _check_inventory(a: Assembly, b: Assembly, inventory: Mapping[str, int]) -> None:
    for key, n in inventory_needs(a, b).items():
        have = int(inventory.get(key, 0))
        if have < n:
            raise ModelError(
                f"robot B needs {n} more module(s) of {key} than robot A has, and the "
                f"inventory has {have}; add {key}: {n} to the inventory (or drop the "
                "inventory to take modules from an unlimited stock)")


def match(a: Assembly, b: Assembly, costs: Costs, inventory: Mapping[str, int] | None = None
          ) -> Matching:
    """The cheapest way to keep parts of ``a`` in ``b`` (module docstring).

    Raises:
        ModelError: ``inventory`` lacks modules B needs.
    """
    if inventory is not None:
        _check_inventory(a, b, inventory)
    na, nb = len(a.modules), len(b.modules)
    ia = {m.name: k for k, m in enumerate(a.modules)}
    ib = {m.name: k for k, m in enumerate(b.modules)}
    nx = na * nb
    positive = [v for v in (costs.detach, costs.attach, costs.turn, costs.swap) if v > 0]
    scale = min(positive, default=1.0) / (na + nb + 1)
    weights = [_swap(ma, mb, costs) + (scale * _TIE_OPERATIONS if _swap(ma, mb, costs) else 0)
               - (scale * _TIE_NAMES if ma.name == mb.name else 0.0)
               for ma in a.modules for mb in b.modules]
    pairs: list[tuple[int, int, float]] = []  # (join of A, join of B, keep cost)
    for s, ja in enumerate(a.joins):
        for t, jb in enumerate(b.joins):
            c = join_cost(ja, jb, a, b, costs)
            if c is not None:
                pairs.append((s, t, c))
    # one variable per stock: the modules of it taken from the inventory
    stocks = sorted({stock_key(m) for m in b.modules})
    n = nx + len(pairs) + len(stocks)
    objective = np.array(
        weights + [c - costs.detach - costs.attach
                   + scale * _TIE_OPERATIONS * ((1 if c > 0 else 0) - 2) for _, _, c in pairs]
        + [scale * _TIE_INVENTORY] * len(stocks))
    rows: list[tuple[dict[int, float], float, float]] = []
    # taken ≥ |B of the stock| − |A of the stock| + |A of the stock played by another|
    count_a = {k: sum(1 for m in a.modules if stock_key(m) == k) for k in stocks}
    count_b = {k: sum(1 for m in b.modules if stock_key(m) == k) for k in stocks}
    for s_k, key in enumerate(stocks):
        coefs = {nx + len(pairs) + s_k: -1.0}
        for i, ma in enumerate(a.modules):
            if stock_key(ma) == key:
                for j, mb in enumerate(b.modules):
                    if stock_key(mb) != key:
                        coefs[i * nb + j] = 1.0
        rows.append((coefs, -np.inf, float(count_a[key] - count_b[key])))
    for i in range(na):
        rows.append(({i * nb + j: 1.0 for j in range(nb)}, -np.inf, 1.0))
    for j in range(nb):
        rows.append(({i * nb + j: 1.0 for i in range(na)}, -np.inf, 1.0))
    for k, (s, t, _) in enumerate(pairs):
        ja, jb, var = a.joins[s], b.joins[t], nx + k
        rows.append(({var: 1.0, ia[ja.child] * nb + ib[jb.child]: -1.0}, -np.inf, 0.0))
        if ja.parent is not None:
            assert jb.parent is not None
            rows.append(({var: 1.0, ia[ja.parent] * nb + ib[jb.parent]: -1.0}, -np.inf, 0.0))
    A = lil_matrix((len(rows), n))
    for r, (coefs, _, _) in enumerate(rows):
        for col, v in coefs.items():
            A[r, col] = v
    upper = np.ones(n)
    for s_k, key in enumerate(stocks):
        upper[nx + len(pairs) + s_k] = count_b[key] if inventory is None else min(
            count_b[key], int(inventory.get(key, 0)))
    res = milp(objective, integrality=np.ones(n), bounds=Bounds(0, upper),
               constraints=LinearConstraint(A.tocsr(), [lo for _, lo, _ in rows],
                                            [hi for _, _, hi in rows]),
               options={"mip_rel_gap": 0.0, "presolve": True})
    if res.x is None:  # pragma: no cover - the empty choice is always feasible
        raise ModelError(f"the matching could not be solved: {res.message}")
    x = np.rint(res.x).astype(bool)
    modules = tuple((a.modules[i].name, b.modules[j].name)
                    for i in range(na) for j in range(nb) if x[i * nb + j])
    kept = tuple((a.joins[s], b.joins[t], c > 0) for k, (s, t, c) in enumerate(pairs)
                 if x[nx + k])
    cost = (costs.detach * (len(a.joins) - len(kept)) + costs.attach * (len(b.joins) - len(kept))
            + sum(c for k, (_, _, c) in enumerate(pairs) if x[nx + k])
            + sum(_swap(a.modules[ia[p]], b.modules[ib[q]], costs) for p, q in modules))
    return Matching(modules, kept, cost)
