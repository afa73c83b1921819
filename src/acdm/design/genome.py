"""The genome of the evolutionary search: a serial candidate, and its variation.

A genome is a :class:`~acdm.design.enumerate.Candidate` (modules from the base to the
tool, each with its output surface). Every genome the operators make is *repaired*
into the space the inventory allows (counts, number of joints and of modules, the
fixed base, the tool surface) and into canonical form (each surface replaced by the
representative of its symmetry class, as the enumeration writes it), so two genomes
are equal exactly when the exhaustive search would list them once; the kinematic
signature then merges what remains alike (:mod:`acdm.design.evolve`).

>>> import numpy as np
>>> from acdm.design.inventory import load_inventory
>>> inv = load_inventory({"modules": {"Type1": 2, "Type3": 2, "Link100": 1}, "dof": 3})
>>> rng = np.random.default_rng(0)
>>> c = random_candidate(inv, rng)
>>> is_valid(inv, c), is_valid(inv, mutate(inv, c, rng)), is_valid(inv, cross(inv, c, c, rng))
(True, True, True)
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from acdm.design.enumerate import Candidate, candidate_dof, surface_choices
from acdm.design.fit import dof_feasible, fits_after
from acdm.design.inventory import Inventory

__all__ = ["cross", "is_valid", "make", "mutate", "neighbours", "random_candidate", "repair"]

Rng = np.random.Generator


def make(inv: Inventory, stocks: Sequence[int], surfaces: Sequence[int]) -> Candidate:
    """The candidate of stock indices and surface codes (not checked)."""
    items = [inv.stock[s] for s in stocks]
    return Candidate(-1, tuple(s.type for s in items), tuple(s.kind for s in items),
                     tuple(int(c) for c in surfaces))


def _stocks(inv: Inventory, c: Candidate) -> list[int]:
    return [inv.index(t) for t in c.types]


def is_valid(inv: Inventory, c: Candidate) -> bool:
    """Whether the enumeration (with symmetric surfaces merged) lists ``c``."""
    stocks = _stocks(inv, c)
    n = len(stocks)
    if not inv.modules[0] <= n <= inv.modules[1]:
        return False
    if not inv.dof[0] <= candidate_dof(inv, c) <= inv.dof[1]:
        return False
    if any(stocks.count(i) > s.count for i, s in enumerate(inv.stock)):
        return False
    if inv.base is not None and (not stocks or stocks[0] != inv.base[0]):
        return False
    if any(not fits_after(inv, inv.stock[a].output(code), b)
           for a, code, b in zip(stocks, c.surfaces, stocks[1:], strict=False)):
        return False
    return all(code in surface_choices(inv, s, p, n)
               for p, (s, code) in enumerate(zip(stocks, c.surfaces, strict=True)))


def _fitting(inv: Inventory, stocks: Sequence[int], codes: list[int]) -> list[int]:
    """``codes`` with each misfit join's surface replaced by the first allowed one whose
    connector fits the next module (unchanged where none does, or all fit)."""
    n = len(stocks)
    for p in range(n - 1):
        st, nxt = inv.stock[stocks[p]], stocks[p + 1]
        if fits_after(inv, st.output(codes[p]), nxt):
            continue
        good = [c for c in surface_choices(inv, stocks[p], p, n)
                if fits_after(inv, st.output(c), nxt)]
        if good:
            codes[p] = int(good[0])
    return codes


def _first_surface(inv: Inventory, stock: int, position: int, length: int, code: int
                   ) -> int | None:
    """``code`` in canonical form (its class's representative) where the position
    allows it, else ``None``."""
    allowed = surface_choices(inv, stock, position, length)
    if code in allowed:
        return code
    for cls in inv.stock[stock].classes:
        if code in cls and cls[0] in allowed:
            return int(cls[0])
    return None


def _canonical_surface(inv: Inventory, stock: int, position: int, length: int, code: int,
                       rng: Rng) -> int:
    """:func:`_first_surface`, or an allowed code drawn at random where it gives none."""
    fixed = _first_surface(inv, stock, position, length, code)
    if fixed is not None:
        return fixed
    allowed = surface_choices(inv, stock, position, length)
    return int(allowed[int(rng.integers(len(allowed)))])


def _left(inv: Inventory, stocks: list[int]) -> list[int]:
    return [s.count - stocks.count(i) for i, s in enumerate(inv.stock)]


def _pick(rng: Rng, options: list[int]) -> int | None:
    return None if not options else int(options[int(rng.integers(len(options)))])


def repair(inv: Inventory, stocks: Sequence[int], surfaces: Sequence[int], rng: Rng
           ) -> Candidate:
    """The nearest valid candidate (module docstring): over-used types replaced, the base
    put first, joints added or removed to bring the DOF and the module count into range,
    surfaces made canonical. Falls back to a random candidate if that fails."""
    s, codes = [int(v) for v in stocks], [int(v) for v in surfaces]
    joint = [st.is_joint for st in inv.stock]
    for _ in range(4 * (inv.modules[1] + 2)):
        if inv.base is not None and (not s or s[0] != inv.base[0]):
            s.insert(0, inv.base[0])
            codes.insert(0, inv.base[1] if inv.base[1] is not None else 1)
        left = _left(inv, s)
        over = [i for i, v in enumerate(left) if v < 0]
        if over:  # replace one use of an over-used type by a free one of the same kind
            pos = [p for p, v in enumerate(s) if v == over[0] and not (p == 0 and inv.base)]
            p = pos[-1] if pos else len(s) - 1
            alike = [i for i, v in enumerate(left) if v > 0 and joint[i] == joint[s[p]]]
            repl = _pick(rng, alike)
            if repl is None:
                del s[p], codes[p]
            else:
                s[p] = repl
            continue
        dof = sum(inv.stock[v].dof for v in s)
        first = 1 if inv.base is not None else 0
        if dof > inv.dof[1] or len(s) > inv.modules[1]:
            pos = [p for p in range(first, len(s)) if joint[s[p]] or dof <= inv.dof[1]]
            links = [i for i, v in enumerate(left) if v > 0 and not joint[i]]
            at = _pick(rng, pos)
            if at is None:
                break
            p = at
            if len(s) <= inv.modules[1] and links and joint[s[p]]:
                s[p] = links[int(rng.integers(len(links)))]
            else:
                del s[p], codes[p]
            continue
        if dof < inv.dof[0] or len(s) < inv.modules[0]:
            joints = [i for i, v in enumerate(left) if v > 0 and (joint[i] or dof >= inv.dof[0])]
            j = _pick(rng, joints)
            if j is None:
                break
            link_pos = [p for p in range(first, len(s)) if not joint[s[p]]]
            if dof < inv.dof[0] and len(s) >= inv.modules[1] and link_pos and joint[j]:
                s[_pick(rng, link_pos) or link_pos[0]] = j
            else:
                p = int(rng.integers(first, len(s) + 1))
                s.insert(p, j)
                codes.insert(p, 1)
            continue
        n = len(s)
        codes = [_canonical_surface(inv, v, p, n, codes[p], rng) for p, v in enumerate(s)]
        c = make(inv, s, _fitting(inv, s, codes))
        if is_valid(inv, c):
            return c
        break
    return random_candidate(inv, rng)


def random_candidate(inv: Inventory, rng: Rng) -> Candidate:
    """A valid candidate drawn at random: a module count, then modules one at a time
    among those that can still complete a valid chain, then a surface per module."""
    for _ in range(1000):
        n = int(rng.integers(inv.modules[0], inv.modules[1] + 1))
        left = [st.count for st in inv.stock]
        s: list[int] = []
        dof = 0
        ok = True
        for p in range(n):
            if p == 0 and inv.base is not None:
                options = [inv.base[0]]
            else:
                options = []
                before = surface_choices(inv, s[-1], p - 1, n) if s else ()
                for i, v in enumerate(left):
                    if v <= 0:
                        continue
                    rest = tuple(c - (k == i) for k, c in enumerate(left))
                    if not dof_feasible(inv, rest, dof + inv.stock[i].dof, n - p - 1):
                        continue
                    if s and not any(fits_after(inv, inv.stock[s[-1]].output(c), i)
                                     for c in before):
                        continue
                    options.append(i)
            pick = _pick(rng, options)
            if pick is None:
                ok = False
                break
            s.append(pick)
            left[pick] -= 1
            dof += inv.stock[pick].dof
        if not ok:
            continue
        codes = []
        for p, v in enumerate(s):
            allowed = [c for c in surface_choices(inv, v, p, n)
                       if p == n - 1 or fits_after(inv, inv.stock[v].output(c), s[p + 1])]
            codes.append(int(allowed[int(rng.integers(len(allowed)))]))
        c = make(inv, s, codes)
        if is_valid(inv, c):
            return c
    raise ValueError("the inventory allows no candidate")  # pragma: no cover


def mutate(inv: Inventory, c: Candidate, rng: Rng) -> Candidate:
    """One random change, repaired: another type or surface for one module, two modules
    swapped, a module inserted or removed."""
    s, codes = _stocks(inv, c), list(c.surfaces)
    first = 1 if inv.base is not None else 0
    move = int(rng.integers(6))
    p = int(rng.integers(first, len(s))) if len(s) > first else 0
    if move == 0 and len(s) > first:
        s[p] = int(rng.integers(len(inv.stock)))
    elif move == 1:
        options = inv.stock[s[p]].surfaces
        codes[p] = int(options[int(rng.integers(len(options)))])
    elif move == 2 and len(s) - first >= 2:
        a, b = rng.choice(np.arange(first, len(s)), 2, replace=False)
        s[a], s[b], codes[a], codes[b] = s[b], s[a], codes[b], codes[a]
    elif move == 3:
        at = int(rng.integers(first, len(s) + 1))
        k = int(rng.integers(len(inv.stock)))
        s.insert(at, k)
        codes.insert(at, int(inv.stock[k].surfaces[int(rng.integers(len(inv.stock[k].surfaces)))]))
    elif move == 4 and len(s) > first + 1:
        del s[p], codes[p]
    elif move == 5 and len(s) - first >= 2:  # one module moved elsewhere in the chain
        v, code = s.pop(p), codes.pop(p)
        at = int(rng.integers(first, len(s) + 1))
        s.insert(at, v)
        codes.insert(at, code)
    return repair(inv, s, codes, rng)


def cross(inv: Inventory, a: Candidate, b: Candidate, rng: Rng) -> Candidate:
    """One-point crossover: the base side of ``a`` and the tool side of ``b``, repaired."""
    sa, sb = _stocks(inv, a), _stocks(inv, b)
    i = int(rng.integers(0, len(sa) + 1))
    j = int(rng.integers(0, len(sb) + 1))
    return repair(inv, sa[:i] + sb[j:], list(a.surfaces[:i]) + list(b.surfaces[j:]), rng)


def neighbours(inv: Inventory, c: Candidate) -> list[Candidate]:
    """Every valid candidate one change away from ``c``, in a fixed order, without
    repair: a module given another type or another surface, two modules swapped, one
    module moved elsewhere, a module inserted or removed. The local search of
    :mod:`acdm.design.evolve` walks these from the designs on the front.

    >>> from acdm.design.inventory import load_inventory
    >>> inv = load_inventory({"modules": {"Type1": 2, "Type3": 1}, "dof": 2})
    >>> [(n.types, n.surfaces) for n in neighbours(inv, make(inv, [0, 1], [1, 1]))]
    [(('Type1', 'Type3'), (2, 1)), (('Type3', 'Type1'), (1, 1)), (('Type1', 'Type1'), (1, 1))]
    """
    s, codes = _stocks(inv, c), list(c.surfaces)
    first = 1 if inv.base is not None else 0
    n = len(s)
    options: list[tuple[list[int], list[int]]] = []
    for p in range(first, n):
        for k in range(len(inv.stock)):
            if k != s[p]:
                options.append(([*s[:p], k, *s[p + 1:]], codes))
        for code in inv.stock[s[p]].surfaces:
            if code != codes[p]:
                options.append((s, [*codes[:p], int(code), *codes[p + 1:]]))
        for q in range(p + 1, n):
            t, u = list(s), list(codes)
            t[p], t[q], u[p], u[q] = t[q], t[p], u[q], u[p]
            options += [(t, u), (t, codes)]  # surfaces with the modules, or in place
        rest, rest_codes = s[:p] + s[p + 1:], codes[:p] + codes[p + 1:]
        options.append((rest, rest_codes))
        for q in range(first, n):
            if q != p:
                moved = [*rest[:q], s[p], *rest[q:]]
                options += [(moved, [*rest_codes[:q], codes[p], *rest_codes[q:]]),
                            (moved, codes)]
    for p in range(first, n + 1):
        for k, st in enumerate(inv.stock):
            for code in st.surfaces:
                options.append(([*s[:p], k, *s[p:]], [*codes[:p], int(code), *codes[p:]]))
    out: dict[str, Candidate] = {}
    for stocks, surfaces in options:
        m = len(stocks)
        if not stocks or not inv.modules[0] <= m <= inv.modules[1]:
            continue
        fixed = [_first_surface(inv, v, p, m, surfaces[p]) for p, v in enumerate(stocks)]
        if None in fixed:
            continue
        cand = make(inv, stocks, [int(f) for f in fixed if f is not None])
        if cand.key != c.key and is_valid(inv, cand):
            out.setdefault(cand.key, cand)
    return list(out.values())
