"""Where an expression closes kinematic loops, and how it splits around them.

The semantics of ``+`` (ACDM-SPEC §3): a sum followed by more modules,
``B · (C1 + … + Ck) · P · S``, is a *closed sum*: its branches (the *legs*) start on
``B`` (the *carrier*: the module before the sum) and end on the *platform* ``P`` (the
first module after it); ``S`` is mounted on ``P``. A sum with nothing after it is a
tree. Closed sums may appear anywhere the grammar allows:

- in series: ``(…+…) · P1 · (…+…) · P2`` (the second stage stands on ``P1``);
- inside a leg: ``R1 · L2 · (R3 · L4 · R5 + R6 · L7 · R8) · L9 · R10`` as one leg of
  another sum (a parallelogram in a forearm); a leg may also end in a sum, whose
  branches then all end on the platform (``R1 · L2 · (C + D)`` as a leg: two rods);
- inside a branch of a tree: ``R1 · ((C1 + C2) · P · R5 + R6 · L7)``.

The only refusal: a closed sum followed directly by another sum (the legs need a
platform module to end on).

**The cut.** The expression is cut into *pieces*, the trees of a spanning forest:
the *base piece* is the expression with every closed sum's platform and what follows
cut off (the sum then ends its chain, like a tree's sum); each closed sum's platform
and what follows (``P · S``, cut the same way) is a piece whose root is the platform.
Every piece is a tree expression (no closed sums). Each of its open ends (*ends*)
either closes a loop on a platform (the end of a leg) or is an end effector. Legs are
named by their first module outside any nested sum (their first instance, unless the
leg starts with a sum: then its platform); that name keys ``branches`` in a robot file.

>>> from acdm.algebra.parser import parse
>>> s = loop_structure(parse("R1 · (R2 · D3 + R4 · D5) · L6 · R7"))
>>> [str(p.expression) for p in s.pieces], s.main
(['R¹ · (R² · D³ + R⁴ · D⁵)', 'L⁶ · R⁷'], 'L6')
>>> [(e.term, e.platform, e.branch) for e in s.pieces[0].ends]
[('D3', 'L6', 'R2'), ('D5', 'L6', 'R4')]
>>> loop_structure(parse("R1 · (R2 + R3)")) is None
True
"""

from __future__ import annotations

from dataclasses import dataclass, field

from acdm.algebra.ast import Cross, Expr, Parallel, Serial, Term, iter_nodes, parallel, serial
from acdm.errors import NotSupportedError

__all__ = ["ClosedSum", "End", "LoopStructure", "Piece", "branch_name", "closes_loops",
           "leg_groups", "loop_structure"]


@dataclass(frozen=True)
class End:
    """An open end of a piece: the last module of a path.

    Attributes:
        term: Its last instance.
        platform: The platform it closes a loop on; ``None``: an end effector.
        branch: The leg (branch name) it ends, ``None`` outside every sum.
    """

    term: str
    platform: str | None
    branch: str | None


@dataclass(frozen=True)
class Piece:
    """One tree of the spanning forest.

    Attributes:
        root: The platform it grows from; ``None``: the robot's base.
        expression: A tree expression (no closed sums).
        ends: Its open ends, in the order of the expression.
    """

    root: str | None
    expression: Expr
    ends: tuple[End, ...]


@dataclass(frozen=True)
class ClosedSum:
    """One closed sum ``B · (C1 + … + Ck) · P``.

    Attributes:
        platform: The platform instance ``P`` (its name also names the sum).
        legs: The branches, canonical order.
        leg_names: Their names.
        carrier: The instance the legs start on (``B``'s last module); ``None``: the
            robot's base.
        piece: The root of the piece the legs grow in (``None``: the base piece).
        depth: How many legs of other closed sums enclose this one (0: top level).
        terms: Every instance inside the legs.
    """

    platform: str
    legs: tuple[Expr, ...]
    leg_names: tuple[str, ...]
    carrier: str | None
    piece: str | None
    depth: int
    terms: frozenset[str]


@dataclass(frozen=True)
class LoopStructure:
    """The cut of an expression that closes loops (see the module docstring).

    Attributes:
        pieces: The base piece first, then one per platform, each after the piece
            holding the end it hangs on (its pose follows from that end).
        sums: The closed sums, in expression order (pre-order).
        mounts: For each leg that mounts on a carrier (every branch of a closed sum,
            or of a sum inside a leg, not starting with a sum): its carrier instance
            (``None``: the robot's base).
        main: The main platform: the last closed sum's at the top level (not inside a
            leg), the platform that FK and IK report.
        hangs: For each platform, the end it hangs on in the spanning tree (its first
            end in the piece its legs grow in); its other ends close loops.
    """

    pieces: tuple[Piece, ...]
    sums: tuple[ClosedSum, ...]
    mounts: tuple[tuple[str, str | None], ...]
    main: str
    hangs: tuple[tuple[str, End], ...] = ()

    @property
    def platforms(self) -> tuple[str, ...]:
        """Every platform, in piece order."""
        return tuple(p.root for p in self.pieces if p.root is not None)

    @property
    def ends(self) -> tuple[End, ...]:
        """Every open end, piece by piece."""
        return tuple(e for p in self.pieces for e in p.ends)

    @property
    def closing(self) -> tuple[End, ...]:
        """The ends that close loops (legs' ends), piece by piece."""
        return tuple(e for e in self.ends if e.platform is not None)

    @property
    def loop_terms(self) -> frozenset[str]:
        """Every instance inside some closed sum's legs."""
        return frozenset(t for s in self.sums for t in s.terms)

    def hang(self, platform: str) -> End:
        """The end ``platform`` hangs on in the spanning tree."""
        return dict(self.hangs)[platform]

    def sum_of(self, platform: str) -> ClosedSum:
        """The closed sum ending on ``platform``."""
        return next(s for s in self.sums if s.platform == platform)


def branch_name(branch: Expr) -> str:
    """The name of a branch of a sum: its first module outside any nested sum.

    >>> from acdm.algebra.parser import parse
    >>> branch_name(parse("R1 · D2")), branch_name(parse("(R1 + R2) · L3 · R4"))
    ('R1', 'L3')
    """
    items = branch.items if isinstance(branch, Serial) else (branch,)
    for item in items:
        if not isinstance(item, Parallel):
            return item.terms()[0].name
    return branch.terms()[0].name  # pragma: no cover - a serial chain is not all sums


def _closing_sums(expr: Expr) -> list[tuple[Serial, int]]:
    """Every (serial node, index) where a sum is followed by more modules."""
    found: list[tuple[Serial, int]] = []
    for node in iter_nodes(expr):
        if isinstance(node, Serial):
            found.extend((node, i) for i, item in enumerate(node.items[:-1])
                         if isinstance(item, Parallel))
    return found


def closes_loops(expr: Expr) -> bool:
    """True when some sum in ``expr`` is followed by more modules (closed chains).

    >>> from acdm.algebra.parser import parse
    >>> closes_loops(parse("(R1 + R2) · L3")), closes_loops(parse("L3 · (R1 + R2)"))
    (True, False)
    """
    return bool(_closing_sums(expr))


@dataclass
class _Cut:
    pieces: list[Piece] = field(default_factory=list)
    sums: list[ClosedSum] = field(default_factory=list)
    mounts: dict[str, str | None] = field(default_factory=dict)


def _last(items: tuple[Expr, ...]) -> str | None:
    return items[-1].terms()[-1].name if items else None


def _cut(expr: Expr, target: str | None, owner: str | None, carrier: str | None, root: str | None,
         depth: int, out: _Cut) -> tuple[Expr, list[End]]:
    """``expr`` with every closed sum's platform part cut off, and its open ends.
    ``target``: the platform the open ends close on; ``owner``: the leg they end;
    ``carrier``: what ``expr`` is mounted on; ``root``: the piece it grows in."""
    # Recursion depth is bounded by MAX_DEPTH (the AST refuses deeper expressions).
    if isinstance(expr, Term | Cross):
        return expr, [End(expr.terms()[-1].name, target, owner)]
    if isinstance(expr, Parallel):  # a tree's sum: nothing after it in its chain
        cut_items: list[Expr] = []
        ends: list[End] = []
        for branch in expr.items:
            name = branch_name(branch)
            if target is not None and not (isinstance(branch, Serial)
                                           and isinstance(branch.items[0], Parallel)):
                out.mounts[name] = carrier
            sub, sub_ends = _cut(branch, target, name, carrier, root, depth, out)
            cut_items.append(sub)
            ends.extend(sub_ends)
        return parallel(*cut_items), ends
    assert isinstance(expr, Serial)
    items = expr.items
    k = next((i for i, item in enumerate(items[:-1]) if isinstance(item, Parallel)), None)
    if k is None:
        head_items = items[:-1]
        last, last_ends = _cut(items[-1], target, owner, _last(head_items) or carrier, root,
                               depth, out)
        return serial(*head_items, last), last_ends
    total = items[k]
    assert isinstance(total, Parallel)
    if isinstance(items[k + 1], Parallel):
        raise NotSupportedError(
            f"the sum '{total}' is followed directly by the sum '{items[k + 1]}'; the legs "
            "need a platform module to end on, e.g. '(…) · L9 · (…)'")
    head = items[:k]
    base = _last(head) or carrier
    platform = items[k + 1].terms()[0].name
    legs: list[Expr] = []
    leg_ends: list[End] = []
    names = []
    for branch in total.items:
        name = branch_name(branch)
        names.append(name)
        if not (isinstance(branch, Serial) and isinstance(branch.items[0], Parallel)):
            out.mounts[name] = base
        sub, sub_ends = _cut(branch, platform, name, base, root, depth + 1, out)
        legs.append(sub)
        leg_ends.extend(sub_ends)
    out.sums.append(ClosedSum(platform=platform, legs=total.items, leg_names=tuple(names),
                              carrier=base, piece=root, depth=depth,
                              terms=frozenset(t.name for t in total.terms())))
    rest, rest_ends = _cut(serial(*items[k + 1:]), target, owner, None, platform, depth, out)
    out.pieces.append(Piece(root=platform, expression=rest, ends=tuple(rest_ends)))
    return serial(*head, parallel(*legs)), leg_ends


def _hangs(pieces: list[Piece], sums: list[ClosedSum]) -> dict[str, tuple[str | None, End]]:
    """For each platform, the end it hangs on in the spanning tree: its first end in
    the piece its legs grow in, else its first end anywhere."""
    out: dict[str, tuple[str | None, End]] = {}
    for s in sums:
        found = [(p.root, e) for p in pieces for e in p.ends if e.platform == s.platform]
        own = [f for f in found if f[0] == s.piece]
        out[s.platform] = (own or found)[0]
    return out


def _ordered(pieces: list[Piece], hangs: dict[str, tuple[str | None, End]]) -> tuple[Piece, ...]:
    """The base piece, then every platform's piece after the piece it hangs on."""
    children: dict[str | None, list[Piece]] = {}
    for piece in pieces:
        if piece.root is not None:
            children.setdefault(hangs[piece.root][0], []).append(piece)
    ordered: list[Piece] = []
    stack = [next(p for p in pieces if p.root is None)]
    while stack:
        piece = stack.pop()
        ordered.append(piece)
        stack.extend(reversed(children.get(piece.root, [])))
    return tuple(ordered)


def loop_structure(expr: Expr) -> LoopStructure | None:
    """The cut of ``expr`` (see the module docstring); ``None`` when it closes no loops.

    Raises:
        NotSupportedError: a closed sum followed directly by another sum.
    """
    if not closes_loops(expr):
        return None
    out = _Cut()
    base, ends = _cut(expr, None, None, None, None, 0, out)
    out.pieces.append(Piece(root=None, expression=base, ends=tuple(ends)))
    sums = sorted(out.sums, key=lambda s: _position(expr, s.platform))
    top = [s for s in sums if s.depth == 0]
    hangs = _hangs(out.pieces, sums)
    return LoopStructure(pieces=_ordered(out.pieces, hangs), sums=tuple(sums),
                         mounts=tuple(out.mounts.items()), main=top[-1].platform,
                         hangs=tuple((p, e) for p, (_, e) in hangs.items()))


def _position(expr: Expr, name: str) -> int:
    return next(i for i, t in enumerate(expr.terms()) if t.name == name)


def leg_groups(leg: Expr) -> tuple[tuple[str, ...], ...]:
    """The joints of a leg as groups of instance names: one group per ``×`` joint,
    one per single term (links included; the caller drops them by kind), and one per
    nested sum (all its instances).

    >>> from acdm.algebra.parser import parse
    >>> leg_groups(parse("(R1 × R2) · D3 · (R4 × R5 × R6)"))
    (('R1', 'R2'), ('D3',), ('R4', 'R5', 'R6'))
    """
    items = leg.items if isinstance(leg, Serial) else (leg,)
    return tuple(tuple(t.name for t in item.terms()) for item in items)
