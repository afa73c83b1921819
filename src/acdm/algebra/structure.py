"""Where an expression closes kinematic loops, and how it splits around them.

The semantics of ``+`` (ACDM-SPEC §3): ``B · (C1 + … + Ck) · P · S`` is a
closed-chain (parallel) mechanism. Its parts, in this module's words:

- the *prefix* ``B`` (possibly empty: the sum starts the expression and the
  branches start on the robot's base);
- the *legs* ``C1 … Ck``: the branches of the sum, each a serial chain of terms and
  ``×`` groups (no sums inside a leg);
- the *platform* ``P``: the first module after the sum. Every leg ends on the
  platform's mount frame (moved by the leg's platform anchor);
- the *tail* ``P · S``: the platform module itself and whatever is mounted on it, a
  serial chain or a tree (a sum that ends the expression).

A sum with nothing after it is a tree (no loops); it is not handled here.
This version supports one closed sum per robot, at the top level of the
expression: a serial arm before it (a parallel wrist on a serial arm), anything
serial or a tree after it (an arm on a parallel platform, a parallel torso with two
arms). Anything else raises :class:`~acdm.errors.NotSupportedError` with the reason.

>>> from acdm.algebra.parser import parse
>>> s = closed_structure(parse("R1 · (R2 · D3 + R4 · D5) · L6 · R7"))
>>> [str(leg) for leg in s.legs], s.platform.name, [str(t) for t in s.tail]
(['R² · D³', 'R⁴ · D⁵'], 'L6', ['L⁶', 'R⁷'])
>>> closed_structure(parse("R1 · (R2 + R3)")) is None
True
"""

from __future__ import annotations

from dataclasses import dataclass

from acdm.algebra.ast import Cross, Expr, Parallel, Serial, Term, iter_nodes
from acdm.errors import NotSupportedError

__all__ = ["ClosedStructure", "closed_structure", "closes_loops", "leg_groups"]


@dataclass(frozen=True)
class ClosedStructure:
    """The parts of ``B · (C1 + … + Ck) · P · S``.

    Attributes:
        prefix: Items of the top-level serial chain before the sum (may be empty).
        legs: The branches of the sum, in canonical order.
        tail: Items from the platform on (``tail[0]`` holds the platform term).
        platform: The platform term (first term after the sum).
    """

    prefix: tuple[Expr, ...]
    legs: tuple[Expr, ...]
    tail: tuple[Expr, ...]
    platform: Term

    @property
    def leg_names(self) -> tuple[str, ...]:
        """Each leg's name: the name of its first instance (``robot file: branches``)."""
        return tuple(leg.terms()[0].name for leg in self.legs)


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


def closed_structure(expr: Expr) -> ClosedStructure | None:
    """Split ``expr`` around its closed sum; ``None`` when it closes no loops.

    Raises:
        NotSupportedError: more than one closed sum, a closed sum inside a branch of
            another sum, a sum inside a leg, or a sum directly followed by a sum.
    """
    sums = _closing_sums(expr)
    if not sums:
        return None
    if len(sums) > 1:
        raise NotSupportedError(
            f"'{expr}' closes loops at {len(sums)} sums; this version of acdm supports one "
            "closed sum per robot (B · (C1 + … + Ck) · P, with serial parts or a tree "
            "before and after it)")
    node, index = sums[0]
    if node is not expr:
        raise NotSupportedError(
            f"the closed sum '{node.items[index]}' lies inside a branch of another sum; "
            "this version of acdm supports a closed sum only at the top level of the "
            "expression (B · (C1 + … + Ck) · P · …)")
    total = node.items[index]
    assert isinstance(total, Parallel)
    for leg in total.items:
        if any(isinstance(n, Parallel) for n in iter_nodes(leg)):
            raise NotSupportedError(
                f"the leg '{leg}' of '{total}' contains a sum; each leg of a closed sum must "
                "be a serial chain of modules and × groups")
    tail = node.items[index + 1:]
    head = tail[0]
    if isinstance(head, Parallel):
        raise NotSupportedError(
            f"the sum '{total}' is followed directly by the sum '{head}'; the legs need a "
            "platform module to end on, e.g. '(…) · L9 · (…)'")
    first = head.terms()[0]
    return ClosedStructure(prefix=tuple(node.items[:index]), legs=tuple(total.items),
                           tail=tuple(tail), platform=first)


def leg_groups(leg: Expr) -> tuple[tuple[str, ...], ...]:
    """The joints of a leg as groups of instance names: one group per ``×`` joint,
    one per single term (links included; the caller drops them by kind).

    >>> from acdm.algebra.parser import parse
    >>> leg_groups(parse("(R1 × R2) · D3 · (R4 × R5 × R6)"))
    (('R1', 'R2'), ('D3',), ('R4', 'R5', 'R6'))
    """
    items = leg.items if isinstance(leg, Serial) else (leg,)
    groups = []
    for item in items:
        if isinstance(item, Cross | Term):
            groups.append(tuple(t.name for t in item.terms()))
        else:  # pragma: no cover - closed_structure rejects sums inside legs
            raise NotSupportedError(f"unexpected '{item}' in a leg")
    return tuple(groups)
