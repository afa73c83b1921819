"""The configuration language: notations, operators, definitions, canonical form."""

from __future__ import annotations

import pytest

import acdm
from acdm.algebra import (
    Cross,
    Kind,
    Parallel,
    Serial,
    Term,
    cross,
    parallel,
    parse,
    positions,
    serial,
    to_ascii,
)
from acdm.errors import ExpressionError, ParseError

R1, R2, R3, R4 = (Term(Kind.R, i) for i in range(1, 5))


@pytest.mark.parametrize(
    ("text", "kind", "position", "surface"),
    [
        ("R^1_2", Kind.R, 1, 2),
        ("R_2^1", Kind.R, 1, 2),
        ("R^{12}_{3}", Kind.R, 12, 3),
        ("R_{3}^{12}", Kind.R, 12, 3),
        ("R^{7}_3", Kind.R, 7, 3),
        ("R1", Kind.R, 1, None),
        ("R1_2", Kind.R, 1, 2),
        ("R1_{2}", Kind.R, 1, 2),
        ("R¹₂", Kind.R, 1, 2),
        ("R¹²₃", Kind.R, 12, 3),
        ("R₂¹", Kind.R, 1, 2),
        ("R^1", Kind.R, 1, None),
        ("R¹", Kind.R, 1, None),
        ("R", Kind.R, None, None),
        ("R_2", Kind.R, None, 2),
        ("R₂", Kind.R, None, 2),
        ("D3", Kind.D, 3, None),
        ("L5_2", Kind.L, 5, 2),
        ("N⁰", Kind.N, 0, None),
        ("R007", Kind.R, 7, None),
        ("D", Kind.D, None, None),
    ],
)
def test_term_notations(text: str, kind: Kind, position: int | None,
                        surface: int | None) -> None:
    assert parse(text) == Term(kind, position, surface)
    assert parse(f"  {text}  # a comment") == Term(kind, position, surface)


def test_all_notations_of_one_term_agree() -> None:
    spellings = ["R^3_1", "R_1^3", "R^{3}_{1}", "R3_1", "R³₁", "R₁³", "R3_{1}"]
    assert {parse(s) for s in spellings} == {Term(Kind.R, 3, 1)}


@pytest.mark.parametrize("op", ["·", "⋅", "*", "."])
def test_serial_spellings(op: str) -> None:
    assert parse(f"R1 {op} R2") == Serial((R1, R2))
    assert parse(f"R1{op}R2") == Serial((R1, R2))


@pytest.mark.parametrize("text", ["R1 × R2", "R1×R2", "R1 x R2", "(R1)x(R2)", "R1 x(R2)",
                                  "R1\tx\tR2", "R1\u00a0x\u00a0R2"])
def test_cross_spellings(text: str) -> None:
    assert parse(text) == Cross((R1, R2))


def test_precedence_cross_serial_parallel() -> None:
    e = parse("R1 · R2 × R3 + R4")
    assert e == parallel(serial(R1, cross(R2, R3)), R4)
    assert parse("R1 · (R2 + R3)") == serial(R1, parallel(R2, R3))
    assert parse("R1 · R2 × R3 · R4") == serial(R1, cross(R2, R3), R4)
    assert parse("R1 + R2 · R3") == parallel(R1, serial(R2, R3))


def test_canonical_form() -> None:
    assert parse("R1·(R2·R3)") == parse("(R1·R2)·R3")
    assert parse("R1+R2") == parse("R2+R1")
    assert parse("R1·R2") != parse("R2·R1")
    assert parse("R1 × (R2 × R3)") == parse("(R1 × R2) × R3")
    assert parse("R1 + (R2 + R3)") == parse("R3 + R2 + R1")
    assert parse("((R1))") == R1
    assert hash(parse("R1+R2")) == hash(parse("R2+R1"))


@pytest.mark.parametrize(
    ("text", "dof", "count"),
    [
        ("N1 · N2 · N3 · N4 · N5 · N6", None, 6),
        ("R1 · R2 · (R3 × R4) · L5 · R6", 5, 6),
        ("R1·(R2×R3)·L4 + D5", 4, 5),
    ],
)
def test_paper_expressions(text: str, dof: int | None, count: int) -> None:
    e = parse(text)
    assert e.dof == dof
    assert len(e.terms()) == count
    assert parse(str(e)) == e
    assert parse(to_ascii(e)) == e


def test_readme_example_structure() -> None:
    e = parse("R1·(R2×R3)·L4 + D5")
    assert isinstance(e, Parallel)
    assert Term(Kind.D, 5) in e.branches
    chain = next(b for b in e.branches if isinstance(b, Serial))
    assert chain.items[1] == Cross((R2, R3))


@pytest.mark.parametrize("name", ["Rwrist", "Nfoo", "N0x", "R1a", "Dx", "Lx1", "R_a", "x1",
                                  "xy", "X", "A", "wrist_2", "_tmp", "r1"])
def test_names_are_not_swallowed_as_terms(name: str) -> None:
    e = parse(f"{name} = R1 × R2\n{name} · L3")
    assert e == serial(cross(R1, R2), Term(Kind.L, 3))


def test_definitions_in_any_order_and_unused() -> None:
    text = """
    # the paper's arm with a spherical wrist
    robot_arm · wrist        # the robot expression
    wrist = R5 × R6
    robot_arm = base · R2 · R3
    base = R1
    spare = D9 · L10         # unused: fine
    """
    expected = serial(R1, R2, Term(Kind.R, 3), cross(Term(Kind.R, 5), Term(Kind.R, 6)))
    assert parse(text) == expected


def test_semicolons_blank_lines_and_comments() -> None:
    assert parse("a = R1; b = R2;; a · b;") == serial(R1, R2)
    assert parse("\n\n# head\n\nR1 · R2 # tail\n\n") == serial(R1, R2)
    assert parse("a = R1\r\nb = R2\r\na + b") == parallel(R1, R2)


def test_line_continuation() -> None:
    wrapped = "R1 ·\n  R2\n  · R3 · (R4 +\n R5)\n  · R6   # comment\n"
    assert parse(wrapped) == parse("R1 · R2 · R3 · (R4 + R5) · R6")
    assert parse("(R1\n+\nR2)") == parallel(R1, R2)
    assert parse("w =\n R1 × R2\nw") == cross(R1, R2)


@pytest.mark.parametrize("space", ["\u00a0", "\u2002", "\u2009", "\u202f", "\u3000", "\t",
                                   "\u1680", "\u205f"])
def test_unicode_spaces_are_whitespace(space: str) -> None:
    assert parse(f"R1{space}·{space}R2{space}x{space}R3") == serial(R1, cross(R2, R3))


def test_byte_order_mark_is_ignored() -> None:
    assert parse("\ufeffR1 · R2") == serial(R1, R2)


def test_definition_is_substituted_as_a_unit() -> None:
    # `arm` is a serial chain; used inside '+', it stays one branch.
    assert parse("arm = R1 · R2\narm + R3") == parallel(serial(R1, R2), Term(Kind.R, 3))
    # a parallel group used inside a chain
    assert parse("legs = R2 + R3\nR1 · legs · R4") == serial(R1, parallel(R2, R3), R4)


def test_names_used_by_several_definitions() -> None:
    text = "a = R1; b = a · R2; c = a · R3; b"
    assert parse(text) == serial(R1, R2)


def test_term_spans() -> None:
    e = parse("a = R5 × R6\n  R1 · a")
    terms = e.terms()
    assert [t.name for t in terms] == ["R1", "R5", "R6"]
    spans = [t.span for t in terms]
    assert spans[0] is not None and (spans[0].line, spans[0].column) == (2, 3)
    assert (spans[0].end_line, spans[0].end_column) == (2, 5)
    assert spans[1] is not None and (spans[1].line, spans[1].column) == (1, 5)
    assert spans[2] is not None and (spans[2].line, spans[2].column) == (1, 10)


def test_positions_helper() -> None:
    assert positions(parse("R3 · (R1 × D2) · L7")) == (3, 1, 2, 7)
    assert positions(parse("R_2")) == (None,)


def test_position_less_single_term_only() -> None:
    assert parse("R").position is None  # type: ignore[union-attr]
    with pytest.raises(ExpressionError, match="position number required"):
        parse("R · R1")
    with pytest.raises(ExpressionError, match="position number required"):
        parse("R_2 + L3")


def test_top_level_package_exports_parse() -> None:
    assert acdm.parse("R1") == R1
    assert "parse" in acdm.__all__


def test_unknown_kind_lists_valid_kinds() -> None:
    with pytest.raises(ParseError) as info:
        parse("R1 · Q9")
    err = info.value
    assert (err.line, err.column, err.text) == (1, 6, "Q9")
    for kind in ("R (rotary joint)", "D (displacement joint)", "L (link)", "N (generic"):
        assert kind in err.message
    assert not isinstance(err, ExpressionError)
