"""Bad input: every error is an AcdmError with a position, a message in words, and a caret."""

from __future__ import annotations

import pickle
import time

import pytest

from acdm.algebra import MAX_DEPTH, parse
from acdm.errors import AcdmError, ExpressionError, NestingDepthError, ParseError


def error_of(text: str) -> ParseError:
    with pytest.raises(AcdmError) as info:
        parse(text)
    assert isinstance(info.value, ParseError)
    return info.value


def caret_column(err: ParseError) -> int:
    """Column (1-based) the rendered caret points at, read back from str(err)."""
    lines = str(err).splitlines()
    caret = next(line for line in lines if line.strip() == "^")
    return len(caret) - len("  ") - len("^") + 1


@pytest.mark.parametrize(
    ("text", "line", "column", "words"),
    [
        ("R1 · · R2", 1, 6, "two operators in a row"),
        ("R1 + + R2", 1, 6, "empty branch before '+'"),
        ("R1 · × R2", 1, 6, "two operators in a row"),
        ("R1 · R2)", 1, 8, "unmatched ')'"),
        ("()", 1, 2, "empty parentheses"),
        ("R1 · ()", 1, 7, "empty parentheses"),
        ("R1 · (+ R2)", 1, 7, "parallel group"),
        ("(R1 +)", 1, 6, "parallel group"),
        ("R1 +", 1, 5, "parallel group"),
        ("+ R1", 1, 1, "parallel group"),
        ("R1 ·", 1, 5, "needs an operand"),
        ("· R1", 1, 1, "needs an operand"),
        ("R1 R2", 1, 4, "missing operator"),
        ("R1 (R2)", 1, 4, "missing operator"),
        ("R1 = R2", 1, 4, "module term"),
        ("R1 · a = R2", 1, 8, "'=' defines a name"),
        ("x = R1", 1, 1, "cannot be a name"),
        ("(R1 ; R2)", 1, 5, "inside the parentheses opened at 1:1"),
        ("R1 · ; R2", 1, 6, "needs an operand"),
        ("R1 · R2 -", 1, 9, "U+002D"),
        ("1 · R2", 1, 1, "module letter"),
        ("R1·x·R2", 1, 4, "cross operator only with white space"),
        ("R1 · ^2", 1, 6, "must follow a module letter"),
        ("R¹xR²", 1, 1, "R¹ x R²"),
        ("R" + "1" * 12, 1, 1, "at most 9 digits"),
        ("R1 X R2", 1, 4, "lower-case 'x'"),
        ("R1x R2", 1, 5, "R1 x R2"),
        ("a =\n\nR1 ·", 3, 5, "needs an operand"),
    ],
)
def test_syntax_errors(text: str, line: int, column: int, words: str) -> None:
    err = error_of(text)
    assert (err.line, err.column) == (line, column), str(err)
    assert words in err.message
    assert caret_column(err) == column
    assert err.source == text


def test_expected_tokens_are_human_names() -> None:
    err = error_of("R1 · · R2")
    assert err.expected == ("a module term like R1", "a name", "'('")
    assert err.text == "·"
    err = error_of("R1 R2")
    assert set(err.expected) == {"')'", "'×'", "'·'", "'+'", "a new line or ';'",
                                 "end of input"}
    for err in (error_of(t) for t in ("R1 ·", "R1 )", "(", "R1 · Q", "R1 • R2")):
        assert not any(e.isupper() or e.startswith(("_", "$")) for e in err.expected), err


def test_missing_close_paren_reported_where_it_opened() -> None:
    err = error_of("R1 · (R2 + R3")
    assert (err.line, err.column, err.text) == (1, 6, "(")
    assert "never closed" in err.message
    err = error_of("R1 · (R2\n + (R3 · R4)\n")
    assert (err.line, err.column) == (1, 6)
    err = error_of("(R1 · (R2 + R3)\nR4")
    assert (err.line, err.column) == (1, 1)
    err = error_of("((R1 · (R2")
    assert (err.line, err.column) == (1, 8)  # the innermost
    assert "3 '(' are never closed" in err.message


def test_an_earlier_syntax_error_wins_over_the_unclosed_paren() -> None:
    err = error_of("(R1 · · R2")
    assert (err.line, err.column) == (1, 7)
    assert "two operators" in err.message


def test_extra_close_paren() -> None:
    err = error_of("(R1 · R2)) · R3")
    assert (err.line, err.column, err.text) == (1, 10, ")")
    assert "no '(' is open" in err.message


@pytest.mark.parametrize("text", ["", "   ", "\n\n\t", "# nothing here\n  # nor here", ";;",
                                  "\u00a0\u3000"])
def test_empty_input(text: str) -> None:
    err = error_of(text)
    assert "empty input" in err.message
    assert err.expected == ()


@pytest.mark.parametrize(
    ("char", "meant"),
    [
        ("\u2022", "'·' (serial)"),
        ("\u2219", "'·' (serial)"),
        ("\u2715", "'×' or ' x ' (cross)"),
        ("\u0445", "'×' or ' x ' (cross)"),
        ("\u0425", "'×' or ' x ' (cross)"),
        ("\u2a2f", "'×' or ' x ' (cross)"),
        ("\uff0b", "'+' (parallel)"),
        ("\u2217", "'*' (serial)"),
    ],
)
def test_look_alike_operators(char: str, meant: str) -> None:
    err = error_of(f"R1 {char} R2")
    assert (err.line, err.column, err.text) == (1, 4, char)
    assert f"U+{ord(char):04X}" in err.message
    assert "is not an operator" in err.message
    assert f"did you mean {meant}?" in err.message


def test_look_alike_message_names_the_character() -> None:
    err = error_of("R1 • R2")
    assert err.message == "'•' (U+2022 BULLET) is not an operator; did you mean '·' (serial)?"
    # glued to a term or inside a name, the look-alike itself is pointed at
    assert error_of("R1хR2").column == 3
    assert error_of("wristх = R1\nwristх").column == 6


def test_full_width_parenthesis() -> None:
    err = error_of("R1 · （R2 + R3)")
    assert (err.column, err.text) == (6, "（")
    assert "did you mean '('" in err.message


def test_nul_byte() -> None:
    err = error_of("R1 ·\x00R2")
    assert (err.line, err.column) == (1, 5)
    assert "NUL" in err.message
    assert "\\x00" in str(err)  # the excerpt shows it escaped, caret aligned
    assert caret_column(err) == 5  # caret under the start of the escape


@pytest.mark.parametrize("char", ["\x07", "\x1b", "\u200b", "\u202e"])
def test_control_and_invisible_characters(char: str) -> None:
    err = error_of(f"R1 ·{char} R2")
    assert (err.line, err.column) == (1, 5)
    assert f"U+{ord(char):04X}" in err.message


def test_non_ascii_letter() -> None:
    err = error_of("R1 · é")
    assert (err.column, err.text) == (6, "é")
    assert "ASCII" in err.message


def test_errors_on_later_lines_use_that_line() -> None:
    err = error_of("wrist = R5 × R6\n# comment\n  R1 · · wrist")
    assert (err.line, err.column) == (3, 8)
    assert "R1 · · wrist" in str(err)


def test_crlf_and_unicode_line_breaks_count_as_lines() -> None:
    assert error_of("a = R1\r\nR1 ·· a").line == 2
    assert error_of("a = R1\u2028R1 ·· a").line == 2


@pytest.mark.parametrize(
    ("text", "line", "column", "words"),
    [
        ("R1 · R2 · R1", 1, 11, "position number 1 is used twice (R¹ at 1:1 and R¹ at 1:11)"),
        ("R1 × L2", 1, 6, "L2 is a link"),
        ("R1 × (R2 · R3)", 1, 6, "serial chain"),
        ("w = R2 + R3\nR1 × w", 2, 6, "parallel group"),
        ("R · R1", 1, 1, "position number required"),
        ("Rwrist", 1, 1, "undefined name `Rwrist`"),
        ("R1xR2", 1, 1, "did you mean `R1 x R2`"),
        ("wrist = R5 × R6\nR1 · wirst", 2, 6, "did you mean `wrist`"),
        ("r1 · R2", 1, 1, "did you mean R1"),
        ("a = b · R1\nb = a · R2\na", 2, 5, "recursive definition: `a` → `b` → `a`"),
        ("a = a · R1\na", 1, 5, "recursive definition: `a` → `a`"),
        ("a = R1\na = R2\na", 2, 1, "`a` is defined twice (first at 1:1)"),
        ("a = R1\na · a", 2, 5, "`a` is used twice"),
        ("R1\nR2", 2, 1, "more than one robot expression"),
        ("a = R1", 1, 1, "no robot expression"),
        ("a = R1 · R1\nR2", 1, 10, "used twice"),
    ],
)
def test_semantic_errors(text: str, line: int, column: int, words: str) -> None:
    err = error_of(text)
    assert isinstance(err, ExpressionError), type(err)
    assert (err.line, err.column) == (line, column), str(err)
    assert words in err.message
    assert caret_column(err) == column


def test_repeated_use_through_other_names_is_refused_without_blow_up() -> None:
    lines = ["a0 = R1"] + [f"a{i} = (a{i - 1}) + b{i - 1}\nb{i - 1} = a{i - 1} · R{i + 5}"
                           for i in range(1, 60)] + ["R2"]
    start = time.perf_counter()
    err = error_of("\n".join(lines))
    assert time.perf_counter() - start < 2.0
    assert isinstance(err, ExpressionError)
    assert "more than once" in err.message or "appears twice" in err.message


def test_long_cycle_is_found_iteratively_and_shortened() -> None:
    text = "\n".join(f"c{i} = c{(i + 1) % 3000} · R{i}" for i in range(3000)) + "\nc0"
    err = error_of(text)
    assert "recursive definition" in err.message
    assert "(3000 names)" in err.message
    assert len(err.message) < 300


def test_nesting_depth_cap_at_the_crossing_paren() -> None:
    ok = "(" * MAX_DEPTH + "R1" + ")" * MAX_DEPTH
    assert parse(ok).position == 1  # type: ignore[union-attr]
    err = error_of("R1 · " + "(" * (MAX_DEPTH + 1) + "R2" + ")" * (MAX_DEPTH + 1))
    assert isinstance(err, NestingDepthError)
    assert (err.line, err.column, err.text) == (1, 6 + MAX_DEPTH, "(")


def test_nesting_depth_100000_fails_fast() -> None:
    text = "(" * 100_000 + "R1" + ")" * 100_000
    start = time.perf_counter()
    with pytest.raises(NestingDepthError):
        parse(text)
    assert time.perf_counter() - start < 1.0


def test_nesting_in_comments_is_ignored() -> None:
    assert parse("R1 # " + "(" * 500).position == 1  # type: ignore[union-attr]


def test_expression_depth_through_names_is_capped_with_location() -> None:
    lines = ["a0 = R0"] + [f"a{i} = D{i} · (a{i - 1} + R{1000 + i})" for i in range(1, 80)]
    err = error_of("\n".join([*lines, "a79"]))
    assert isinstance(err, NestingDepthError)
    assert err.line is not None and err.line > 1


def test_non_text_input() -> None:
    err = error_of(b"R1 \xc2\xb7 R2")  # type: ignore[arg-type]
    assert "str" in err.message


def test_errors_pickle() -> None:
    err = error_of("R1 · · R2")
    assert err.__context__ is None  # no parser internals travel with the error
    again = pickle.loads(pickle.dumps(err))
    assert type(again) is type(err)
    assert str(again) == str(err)
