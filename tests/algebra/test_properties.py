"""Properties over random canonical trees: round trips and the laws of the algebra."""

from __future__ import annotations

from hypothesis import given
from hypothesis import strategies as st

from acdm.algebra import (
    Cross,
    Expr,
    Kind,
    Parallel,
    Term,
    cross,
    format_tree,
    parallel,
    parse,
    serial,
    to_ascii,
    to_latex,
    to_unicode,
)

from .strategies import expression_tuples, expressions


def add(a: int | None, b: int | None) -> int | None:
    return None if a is None or b is None else a + b


def group(e: Expr) -> str:
    return f"({to_ascii(e)})"


@given(expressions)
def test_round_trip_unicode_ascii_and_latex(e: Expr) -> None:
    for text in (to_unicode(e), to_ascii(e), to_latex(e)):
        again = parse(text)
        assert again == e
        assert hash(again) == hash(e)
        assert to_unicode(again) == to_unicode(e)
    assert str(e) == to_unicode(e)
    assert to_latex(e).count("{") == to_latex(e).count("}")
    assert len(format_tree(e).splitlines()) >= len(e.terms())


@given(expression_tuples(3))
def test_serial_is_associative(abc: tuple[Expr, Expr, Expr]) -> None:
    a, b, c = abc
    assert serial(a, serial(b, c)) == serial(serial(a, b), c)
    left = parse(f"{group(a)} * ({group(b)} * {group(c)})")
    right = parse(f"({group(a)} * {group(b)}) * {group(c)}")
    assert left == right == serial(a, b, c)


@given(expression_tuples(2))
def test_serial_is_not_commutative(ab: tuple[Expr, Expr]) -> None:
    a, b = ab
    assert serial(a, b) != serial(b, a)
    assert parse(f"{group(a)} * {group(b)}") != parse(f"{group(b)} * {group(a)}")


@given(expression_tuples(3))
def test_parallel_is_commutative_and_associative(abc: tuple[Expr, Expr, Expr]) -> None:
    a, b, c = abc
    assert parallel(a, b) == parallel(b, a)
    assert parallel(a, parallel(b, c)) == parallel(parallel(a, b), c) == parallel(c, a, b)
    assert parse(f"{group(a)} + {group(b)}") == parse(f"{group(b)} + {group(a)}")
    assert parse(f"{group(a)} + ({group(b)} + {group(c)})") == parse(
        f"{group(c)} + {group(b)} + {group(a)}")


@given(expressions, st.randoms(use_true_random=False))
def test_hash_is_consistent_with_equality(e: Expr, rng: object) -> None:
    rebuilt = parse(to_unicode(e))
    assert rebuilt == e and hash(rebuilt) == hash(e)
    assert len({e, rebuilt, parse(to_ascii(e))}) == 1
    if isinstance(e, Parallel):
        branches = list(e.branches)
        rng.shuffle(branches)  # type: ignore[attr-defined]
        shuffled = parallel(*branches)
        assert shuffled == e and hash(shuffled) == hash(e)


@given(expression_tuples(2))
def test_distinct_expressions_compare_unequal(ab: tuple[Expr, Expr]) -> None:
    a, b = ab  # disjoint position numbers, so never the same expression
    assert a != b
    assert to_unicode(a) != to_unicode(b)


@given(expression_tuples(2))
def test_dof_adds_up_under_serial(ab: tuple[Expr, Expr]) -> None:
    a, b = ab
    assert serial(a, b).dof == add(a.dof, b.dof)


@given(st.lists(st.sampled_from([Kind.R, Kind.D, Kind.N]), min_size=4, max_size=8),
       st.integers(min_value=2, max_value=6))
def test_dof_adds_up_under_cross(kinds: list[Kind], split: int) -> None:
    terms = [Term(kind, i) for i, kind in enumerate(kinds, start=1)]
    split = min(split, len(terms) - 2)
    a, b = cross(*terms[:split]), cross(*terms[split:])
    joint = cross(a, b)
    assert isinstance(joint, Cross)
    assert joint.dof == add(a.dof, b.dof)
    assert joint == cross(*terms)
