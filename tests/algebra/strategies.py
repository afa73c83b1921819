"""Hypothesis strategies for canonical expression trees with unique position numbers."""

from __future__ import annotations

from typing import Any

from hypothesis import strategies as st

from acdm.algebra import Expr, Kind, Term, cross, parallel, serial

Shape = tuple[Any, ...]

_KINDS = list(Kind)
_JOINT_KINDS = [Kind.R, Kind.D, Kind.N]
# Cheap leaves (few draws each): a negative surface draw means "no surface".
_TERM = st.builds(lambda k, s: ("term", _KINDS[k], s if s >= 0 else None),
                  st.integers(0, 3), st.integers(-4, 12))
_JOINT = st.builds(lambda k, s: ("term", _JOINT_KINDS[k], s if s >= 0 else None),
                   st.integers(0, 2), st.integers(-4, 12))
_CROSS = st.lists(_JOINT, min_size=2, max_size=3).map(lambda items: ("cross", items))


def _extend(children: st.SearchStrategy[Shape]) -> st.SearchStrategy[Shape]:
    return st.builds(lambda parallel, items: ("parallel" if parallel else "serial", items),
                     st.booleans(), st.lists(children, min_size=2, max_size=3))


#: Expression shapes: ("term", kind, surface), ("cross", [joint terms]),
#: ("serial" | "parallel", [shapes]). Cross operands are R, D or N terms only.
shapes: st.SearchStrategy[Shape] = st.recursive(_TERM | _CROSS, _extend, max_leaves=8)


def count_terms(shape: Shape) -> int:
    if shape[0] == "term":
        return 1
    return sum(count_terms(child) for child in shape[1])


def build(shape: Shape, positions: list[int]) -> Expr:
    """Build ``shape`` with the smart constructors, consuming ``positions`` in order."""
    if shape[0] == "term":
        return Term(Kind(shape[1]), positions.pop(0), shape[2])
    items = [build(child, positions) for child in shape[1]]
    constructor = {"serial": serial, "cross": cross, "parallel": parallel}[shape[0]]
    return constructor(*items)


@st.composite
def expression_tuples(draw: st.DrawFn, size: int) -> tuple[Expr, ...]:
    """``size`` canonical expressions whose position numbers are all distinct."""
    drawn = [draw(shapes) for _ in range(size)]
    total = sum(count_terms(shape) for shape in drawn)
    positions = draw(st.lists(st.integers(min_value=0, max_value=10_000), min_size=total,
                              max_size=total, unique=True))
    return tuple(build(shape, positions) for shape in drawn)


#: One canonical expression with unique position numbers.
expressions: st.SearchStrategy[Expr] = expression_tuples(1).map(lambda pair: pair[0])
