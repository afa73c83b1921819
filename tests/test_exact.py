"""Exact reals and the safe reader (acdm.exact)."""

from __future__ import annotations

import math
import re
from fractions import Fraction

import pytest
import sympy
from hypothesis import given
from hypothesis import strategies as st

from acdm.errors import ParseError
from acdm.exact import MAX_DEPTH, MAX_LENGTH, Real, parse_real

HALF_PI = Real(pi=Fraction(1, 2))

fractions = st.fractions(max_denominator=10**6).filter(lambda f: abs(f) < 10**9)
reals = st.builds(Real, fractions, fractions)


# -- Real ---------------------------------------------------------------------------------

def test_fields_are_fractions() -> None:
    r = Real(3, 2)
    assert isinstance(r.rational, Fraction) and isinstance(r.pi, Fraction)
    assert (r.rational, r.pi) == (3, 2)


@pytest.mark.parametrize("bad", [True, 1.5, "1", None])
def test_constructor_refuses_non_exact(bad: object) -> None:
    with pytest.raises(TypeError):
        Real(bad)  # type: ignore[arg-type]


def test_of_takes_the_decimal_as_written() -> None:
    assert Real.of(0.1) == Fraction(1, 10)
    assert Real.of(-2.5e-3) == Fraction(-1, 400)
    assert Real.of(7) == 7 and Real.of(Fraction(2, 3)) == Fraction(2, 3)
    assert Real.of(HALF_PI) is HALF_PI


@pytest.mark.parametrize("bad", [math.inf, -math.inf, math.nan])
def test_of_refuses_non_finite(bad: float) -> None:
    with pytest.raises(ValueError, match="finite"):
        Real.of(bad)


def test_of_refuses_bool_and_str() -> None:
    with pytest.raises(TypeError):
        Real.of(True)
    with pytest.raises(TypeError):
        Real.of("1")  # type: ignore[arg-type]


def test_float_and_sympy_are_exact() -> None:
    assert float(HALF_PI) == math.pi / 2
    assert float(Real(1, -1)) == 1 - math.pi
    assert HALF_PI.to_sympy() == sympy.pi / 2
    assert sympy.cos(HALF_PI.to_sympy()) == 0
    assert Real(Fraction(1, 3), 2).to_sympy() == sympy.Rational(1, 3) + 2 * sympy.pi


def test_arithmetic() -> None:
    a, b = Real(1, Fraction(1, 2)), Real(Fraction(-1, 3), 2)
    assert a + b == Real(Fraction(2, 3), Fraction(5, 2))
    assert a - b == Real(Fraction(4, 3), Fraction(-3, 2))
    assert -a == Real(-1, Fraction(-1, 2)) and +a is a
    assert a * 2 == 2 * a == Real(2, 1)
    assert a * Fraction(1, 2) == Real(Fraction(1, 2), Fraction(1, 4))
    assert a / 2 == Real(Fraction(1, 2), Fraction(1, 4))
    assert 1 - a == Real(0, Fraction(-1, 2)) and 1 + a == a + 1
    assert Real(4) / Real(2) == 2 and 1 / Real(4) == Fraction(1, 4)
    assert HALF_PI / Real(pi=1) == Fraction(1, 2)  # proportional values
    assert Real(2, 4) / Real(1, 2) == 2
    assert abs(Real(3, -1)) == Real(-3, 1)


def test_non_representable_products_raise() -> None:
    with pytest.raises(TypeError):
        HALF_PI * HALF_PI
    with pytest.raises(TypeError):
        Real(1) / Real(pi=1)
    with pytest.raises(TypeError):
        Real(1, 1) / Real(1, 2)
    with pytest.raises(ZeroDivisionError):
        HALF_PI / 0


def test_equality_and_hash_agree_with_numbers() -> None:
    assert Real(3) == 3 and Real(Fraction(1, 2)) == Fraction(1, 2)
    assert hash(Real(3)) == hash(3) and hash(Real(Fraction(1, 2))) == hash(Fraction(1, 2))
    assert Real(3) != Real(3, 1) and Real(1) != True  # noqa: E712
    assert {Real(1), Real(1, 0), Real(0, 1)} == {Real(1), Real(pi=1)}
    assert Real(pi=1) != math.pi  # a float is not exact: never equal


def test_ordering_is_exact_near_pi() -> None:
    assert Real(Fraction(355, 113)) > Real(pi=1) > Real(Fraction(333, 106))
    close = Fraction(5419351, 1725033)  # a convergent of pi, 2e-14 above it
    assert Real(close) > Real(pi=1) and Real(-close, 1) < 0
    assert Real(pi=1) <= Real(pi=1) and Real(pi=1) >= Real(pi=1)
    assert sorted([Real(4), Real(pi=1), Real(3)]) == [Real(3), Real(pi=1), Real(4)]
    assert not HALF_PI.is_zero and Real().is_zero and not Real()


@given(reals, reals)
def test_ordering_matches_floats_when_far_apart(a: Real, b: Real) -> None:
    fa, fb = float(a), float(b)
    if abs(fa - fb) > 1e-6 * max(1.0, abs(fa), abs(fb)):
        assert (a < b) == (fa < fb)
    assert (a == b) == (a.rational == b.rational and a.pi == b.pi)


@pytest.mark.parametrize(("value", "text"), [
    (Real(), "0"), (Real(420), "420"), (Real(pi=Fraction(1, 2)), "pi/2"),
    (Real(pi=Fraction(-1, 4)), "-pi/4"), (Real(Fraction(1, 10)), "1/10"),
    (Real(pi=Fraction(3, 4)), "3*pi/4"), (Real(Fraction(1, 2), Fraction(1, 3)), "1/2 + pi/3"),
    (Real(-1, -2), "-1 - 2*pi"), (Real(pi=1), "pi"), (Real(pi=-1), "-pi"),
])
def test_str(value: Real, text: str) -> None:
    assert str(value) == text
    assert parse_real(text) == value
    assert repr(value) == f"Real({text!r})"


@given(reals)
def test_str_round_trips(value: Real) -> None:
    assert parse_real(str(value)) == value


def test_str_round_trips_at_the_limits() -> None:
    big = 10**300
    value = Real(Fraction(big * big // 7, big - 1), Fraction(-(big * big // 11), big - 3))
    assert len(str(value)) > 1200
    assert parse_real(str(value)) == value


# -- parse_real ---------------------------------------------------------------------------

@pytest.mark.parametrize(("text", "expected"), [
    ("0", Real()), ("420", Real(420)), ("-12", Real(-12)), ("0.5", Real(Fraction(1, 2))),
    (".25", Real(Fraction(1, 4))), ("1.", Real(1)), ("1e-3", Real(Fraction(1, 1000))),
    ("2.5E2", Real(250)), ("pi", Real(pi=1)), ("π", Real(pi=1)), ("pi/2", HALF_PI),
    ("-pi/4", Real(pi=Fraction(-1, 4))), ("+pi", Real(pi=1)), ("--pi", Real(pi=1)),
    ("3*pi/4", Real(pi=Fraction(3, 4))), ("2pi", Real(pi=2)), ("2 pi", Real(pi=2)),
    ("3(pi/4)", Real(pi=Fraction(3, 4))), ("(1+2)(3)", Real(9)), ("1 - pi", Real(1, -1)),
    ("(1 + pi)/2", Real(Fraction(1, 2), Fraction(1, 2))), ("1/2 + pi/3",
     Real(Fraction(1, 2), Fraction(1, 3))), ("2*3-4/8", Real(Fraction(11, 2))),
    ("−π·2", Real(pi=-2)), ("3×2", Real(6)), (" \t pi / 2 \n", HALF_PI),
    ("(pi + 1)/(2pi + 2)", Real(Fraction(1, 2))), ("1 - 1 + pi - pi", Real()),
])
def test_parse_values(text: str, expected: Real) -> None:
    assert parse_real(text) == expected
    assert parse_real(text, angle=True) == expected


@pytest.mark.parametrize(("text", "expected"), [
    ("90 deg", HALF_PI), ("90deg", HALF_PI), ("90°", HALF_PI),
    ("45.5°", Real(pi=Fraction(91, 360))), ("-180 deg", Real(pi=-1)),
    ("-pi/4 rad", Real(pi=Fraction(-1, 4))), ("1 rad", Real(1)), ("(30 + 60) deg", HALF_PI),
    ("360deg", Real(pi=2)), ("0.002 deg", Real(pi=Fraction(1, 90000))),
    ("3*30 deg", HALF_PI),
])
def test_parse_angle_units(text: str, expected: Real) -> None:
    assert parse_real(text, angle=True) == expected


def test_ninety_degrees_is_exactly_half_pi() -> None:
    assert parse_real("90 deg", angle=True) == Real(pi=Fraction(1, 2))
    assert parse_real("90 deg", angle=True).to_sympy() == sympy.pi / 2


@pytest.mark.parametrize(("text", "column", "fragment"), [
    ("x", 1, "unknown name 'x'"),
    ("__import__('os')", 1, "unknown name '__import__'"),
    ("cos(1)", 1, "unknown name 'cos'"),
    ("2**3", 2, "power"),
    ("2^3", 2, "power"),
    ("1/0", 2, "division by zero"),
    ("pi*pi", 3, "not exact"),
    ("1/pi", 2, "not exact"),
    ("1/2pi", 2, "1/(2*pi)"),
    ("1 +", 4, "got end of input"),
    ("", 1, "got end of input"),
    ("(1", 3, "expected ')'"),
    ("1)", 2, "unexpected ')'"),
    ("2 3", 3, "unexpected '3'"),
    ("pi 2", 4, "unexpected '2'"),
    ("1e400", 1, "exponent"),
    ("1e-400", 1, "exponent"),
    ("inf", 1, "unknown name 'inf'"),
    ("nan", 1, "unknown name 'nan'"),
    ("1,5", 2, "unexpected character ','"),
    ("1 ; 2", 3, "unexpected character ';'"),
    ("'1'", 1, "unexpected character"),
    ("1e", 2, "unknown name 'e'"),
    ("1e300 * 1e300", 1, "too large"),
    ("1e-300 / 1e300", 1, "too finely divided"),
    ("0." + "0" * 300 + "1", 1, "too finely divided"),
    ("*".join(["1e300"] * 7), 36, "numbers too large"),
])
def test_parse_errors(text: str, column: int, fragment: str) -> None:
    with pytest.raises(ParseError) as info:
        parse_real(text)
    err = info.value
    assert fragment in str(err)
    assert (err.line, err.column) == (1, column)
    assert err.source == text


@pytest.mark.parametrize(("text", "column", "fragment"), [
    ("90 deg", 4, "only allowed in an angle"),
    ("90°", 3, "only allowed in an angle"),
    ("1 rad", 3, "only allowed in an angle"),
])
def test_units_only_for_angles(text: str, column: int, fragment: str) -> None:
    with pytest.raises(ParseError, match=fragment) as info:
        parse_real(text)
    assert info.value.column == column


@pytest.mark.parametrize(("text", "fragment"), [
    ("pi deg", "plain number"), ("1 + 2 deg", "after a sum"), ("90 deg deg", "unexpected"),
    ("deg", "expected a number"), ("90 deg 2", "unexpected '2'"), ("(90 deg)", "expected ')'"),
])
def test_angle_unit_errors(text: str, fragment: str) -> None:
    with pytest.raises(ParseError, match=re.escape(fragment)):
        parse_real(text, angle=True)


def test_error_lists_what_is_valid() -> None:
    with pytest.raises(ParseError) as info:
        parse_real("1 +")
    assert "a number" in info.value.expected and "'pi'" in info.value.expected
    with pytest.raises(ParseError) as info:
        parse_real("1 2", angle=True)
    assert "'deg'" in info.value.expected and "end of input" in info.value.expected
    assert "expected one of:" in str(info.value)


def test_error_position_on_later_line() -> None:
    with pytest.raises(ParseError) as info:
        parse_real("1 +\n  x")
    assert (info.value.line, info.value.column) == (2, 3)


def test_depth_and_length_limits() -> None:
    ok = "(" * MAX_DEPTH + "1" + ")" * MAX_DEPTH
    assert parse_real(ok) == 1
    with pytest.raises(ParseError, match="nested"):
        parse_real("(" * (MAX_DEPTH + 1) + "1" + ")" * (MAX_DEPTH + 1))
    with pytest.raises(ParseError, match="nested"):
        parse_real("-" * (MAX_DEPTH + 1) + "1")
    with pytest.raises(ParseError, match="too long"):
        parse_real("1" + "+1" * MAX_LENGTH)


def test_needs_a_string() -> None:
    with pytest.raises(TypeError):
        parse_real(1.5)  # type: ignore[arg-type]


@given(st.text(max_size=40))
def test_fuzz_any_text_gives_real_or_parse_error(text: str) -> None:
    for angle in (False, True):
        try:
            value = parse_real(text, angle=angle)
        except ParseError as err:
            assert err.line is not None and err.column is not None
        else:
            assert isinstance(value, Real) and math.isfinite(float(value))


@given(st.text(alphabet="0123456789.eE+-*/() piπdegrad°x", max_size=30))
def test_fuzz_grammar_alphabet(text: str) -> None:
    for angle in (False, True):
        try:
            value = parse_real(text, angle=angle)
        except ParseError:
            continue
        assert parse_real(str(value)) == value


@given(fractions, fractions)
def test_parse_matches_fraction_arithmetic(a: Fraction, b: Fraction) -> None:
    assert parse_real(f"({a}) + ({b})*pi") == Real(a, b)
    assert parse_real(f"({a}) * 180 deg", angle=True) == Real(pi=a)
    if b:
        assert parse_real(f"({a}) / ({b})") == Real(a / b)
