"""Printers: canonical Unicode (str), ASCII, LaTeX and the indented tree."""

from __future__ import annotations

import pytest

from acdm.algebra import (
    Kind,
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

PAPER = "R1 · R2 · (R3 × R4) · L5_2"


def test_unicode_is_str_and_canonical() -> None:
    e = parse(PAPER)
    assert to_unicode(e) == "R¹ · R² · (R³ × R⁴) · L⁵₂"
    assert str(e) == to_unicode(e)
    assert str(parse("R1 * R2 * (R3 x R4) * L5_2")) == to_unicode(e)


def test_ascii() -> None:
    e = parse(PAPER)
    assert to_ascii(e) == "R1 * R2 * (R3 x R4) * L5_2"
    assert parse(to_ascii(e)) == e


def test_latex() -> None:
    e = parse(PAPER)
    assert to_latex(e) == r"R^{1} \cdot R^{2} \cdot (R^{3} \times R^{4}) \cdot L^{5}_{2}"


def test_parallel_inside_serial_gets_parentheses() -> None:
    e = parse("R1 · (R2 + R3) · R4")
    assert str(e) == "R¹ · (R² + R³) · R⁴"
    assert to_ascii(e) == "R1 * (R2 + R3) * R4"
    assert to_latex(e) == r"R^{1} \cdot (R^{2} + R^{3}) \cdot R^{4}"


def test_parallel_branches_print_sorted_without_parentheses() -> None:
    e = parse("R3 · R4 + R2 × R1 + D5")
    assert str(e) == "D⁵ + R³ · R⁴ + R² × R¹"
    assert parse(str(e)) == e


def test_top_level_cross_has_no_parentheses() -> None:
    assert str(parse("R1 × D2_1")) == "R¹ × D²₁"


@pytest.mark.parametrize(
    ("term", "uni", "asc", "tex"),
    [
        (Term(Kind.R), "R", "R", "R"),
        (Term(Kind.R, None, 2), "R₂", "R_2", "R_{2}"),
        (Term(Kind.N, 0), "N⁰", "N0", "N^{0}"),
        (Term(Kind.D, 12, 30), "D¹²₃₀", "D12_30", "D^{12}_{30}"),
    ],
)
def test_terms(term: Term, uni: str, asc: str, tex: str) -> None:
    assert (to_unicode(term), to_ascii(term), to_latex(term)) == (uni, asc, tex)
    assert parse(uni) == term
    assert parse(asc) == term


def test_format_tree() -> None:
    e = parse("R1 · (R2 × R3) · (L4 + D5 · R6)")
    assert format_tree(e).splitlines() == [
        "serial (·)",
        "├─ R¹",
        "├─ cross (×)",
        "│  ├─ R²",
        "│  └─ R³",
        "└─ parallel (+)",
        "   ├─ L⁴",
        "   └─ serial (·)",
        "      ├─ D⁵",
        "      └─ R⁶",
    ]
    assert format_tree(Term(Kind.R, 7)) == "R⁷"


def test_format_tree_lists_every_node_once() -> None:
    e = serial(Term(Kind.R, 1), parallel(cross(Term(Kind.R, 2), Term(Kind.R, 3)),
                                         Term(Kind.L, 4)))
    lines = format_tree(e).splitlines()
    assert len(lines) == 7
    assert sum("R" in line or "L" in line for line in lines) == 4


def test_deep_expression_prints() -> None:
    levels = 45  # two tree levels each: 91 of MAX_DEPTH = 100
    text = "R0"
    for i in range(1, levels + 1):
        text = f"D{i} · ({text} + R{1000 + i})"
    e = parse(text)
    assert e.depth == 2 * levels
    assert parse(str(e)) == e
    assert parse(to_ascii(e)) == e
    assert len(format_tree(e).splitlines()) == len(e.terms()) + 2 * levels
