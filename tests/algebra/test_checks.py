"""Semantic checks on trees built in code (not only parsed ones)."""

from __future__ import annotations

import pytest

from acdm.algebra import Kind, Span, Term, check_expression, cross, parse, positions, serial
from acdm.errors import ExpressionError


def test_duplicate_position_names_both_places() -> None:
    first = Term(Kind.R, 3, span=Span(1, 1, 1, 3))
    second = Term(Kind.D, 3, span=Span(2, 4, 2, 6))
    with pytest.raises(ExpressionError) as info:
        check_expression(serial(first, Term(Kind.L, 1), second), source="R3 · L1\n · D3 ")
    err = info.value
    assert (err.line, err.column) == (2, 4)
    assert "R³ at 1:1" in err.message and "D³ at 2:4" in err.message
    assert "^" in str(err)


def test_duplicate_without_spans() -> None:
    with pytest.raises(ExpressionError) as info:
        check_expression(cross(Term(Kind.R, 2), Term(Kind.N, 2)))
    assert info.value.line is None
    assert "R² and N²" in info.value.message


def test_position_less_term_among_others() -> None:
    with pytest.raises(ExpressionError, match="position number required"):
        check_expression(serial(Term(Kind.R, 1), Term(Kind.L)))
    assert check_expression(Term(Kind.L)) == Term(Kind.L)


def test_valid_expression_is_returned_unchanged() -> None:
    e = parse("R1 · (R2 × R3) · L4")
    assert check_expression(e) is e
    assert positions(e) == (1, 2, 3, 4)


def test_link_in_cross_is_refused_by_the_constructor() -> None:
    with pytest.raises(ExpressionError, match="link"):
        cross(Term(Kind.R, 1), Term(Kind.L, 2))
