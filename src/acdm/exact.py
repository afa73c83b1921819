"""Exact reals of the form ``a + b·π`` and a safe reader for them.

User files write angles and lengths as short expressions: ``pi/2``, ``-3*pi/4``,
``90 deg``, ``420``, ``0.5``. :func:`parse_real` reads them into a :class:`Real`, a
rational part plus a rational multiple of π, so that a symbolic model built from
them stays exact (``cos(pi/2)`` is ``0``, not ``6.1e-17``). Nothing is evaluated
as code.

>>> parse_real("90 deg", angle=True) == Real(pi=Fraction(1, 2))
True
>>> str(parse_real("1/2 + 2pi/6"))
'1/2 + pi/3'
>>> float(parse_real("-pi/4 rad", angle=True))
-0.7853981633974483
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from fractions import Fraction
from functools import cache
from typing import TYPE_CHECKING, TypeAlias

from acdm.errors import ParseError

if TYPE_CHECKING:
    import sympy

__all__ = ["MAX_DEPTH", "MAX_LENGTH", "Real", "RealLike", "parse_real"]

#: Longest text :func:`parse_real` reads (characters); long enough for ``str()`` of
#: any value it returns, so that every result re-parses.
MAX_LENGTH = 4096
#: Deepest nesting of parentheses and unary signs :func:`parse_real` accepts.
MAX_DEPTH = 32
#: Largest magnitude of a literal's exponent (so ``1e999`` is refused), and of each
#: part of a result and of its denominator (10**300: every result is a finite float
#: and its ``str()`` fits in :data:`MAX_LENGTH`).
_MAX_EXPONENT = 300
_MAX_MAGNITUDE = 10**_MAX_EXPONENT
#: Bound on numerators and denominators while reading (keeps the work small).
_MAX_WORKING = 10**1000


def _out_of_range(value: Real, limit: int, *, magnitude: bool) -> bool:
    for part in (value.rational, value.pi):
        if part.denominator > limit or abs(part.numerator) > (limit * limit):
            return True
        if magnitude and abs(part) > limit:
            return True
    return False


def _frac(x: int | Fraction) -> Fraction:
    if isinstance(x, bool) or not isinstance(x, int | Fraction):
        raise TypeError(f"expected an int or a Fraction, got {type(x).__name__}")
    return Fraction(x)


@dataclass(frozen=True, eq=False, init=False)
class Real:
    """The exact real number ``rational + pi·π``.

    Attributes:
        rational: The rational part.
        pi: The coefficient of π.

    Arithmetic stays exact: sums and differences always, products and quotients when
    the result is again of this form (one factor, or the divisor, purely rational;
    or a quotient of two proportional values); otherwise :class:`TypeError`.
    Equality is exact and agrees with ``int`` and ``Fraction``; ordering is exact too.

    >>> half_pi = Real(pi=Fraction(1, 2))
    >>> half_pi * 2 == Real(pi=1), half_pi / half_pi == 1
    (True, True)
    >>> str(Real(Fraction(1, 2), Fraction(1, 3)) - 1)
    '-1/2 + pi/3'
    >>> Real.of(0.1) == Fraction(1, 10)
    True
    >>> Real(3) < Real(pi=1) < 4
    True
    """

    rational: Fraction
    pi: Fraction

    def __init__(self, rational: int | Fraction = 0, pi: int | Fraction = 0) -> None:
        object.__setattr__(self, "rational", _frac(rational))
        object.__setattr__(self, "pi", _frac(pi))

    @classmethod
    def of(cls, x: RealLike) -> Real:
        """Convert ``x`` exactly; a float is taken as the decimal it prints as.

        Raises:
            ValueError: ``x`` is a non-finite float.
            TypeError: ``x`` is not an int, float, Fraction or Real (a bool is refused).

        >>> Real.of(2.5), Real.of(Fraction(-1, 3)), Real.of(7)
        (Real('5/2'), Real('-1/3'), Real('7'))
        """
        if isinstance(x, Real):
            return x
        if isinstance(x, float):
            if not math.isfinite(x):
                raise ValueError(f"not a finite number: {x!r}")
            return cls(Fraction(repr(x)))
        return cls(_frac(x))

    # -- conversions -------------------------------------------------------------------

    def __float__(self) -> float:
        return float(self.rational) + float(self.pi) * math.pi

    def to_sympy(self) -> sympy.Expr:
        """The value as an exact sympy expression (``Rational`` and ``sympy.pi``).

        >>> Real(1, Fraction(-1, 4)).to_sympy()
        1 - pi/4
        """
        import sympy

        r, p = self.rational, self.pi
        rational = sympy.Rational(r.numerator, r.denominator)
        return rational + sympy.Rational(p.numerator, p.denominator) * sympy.pi

    @property
    def is_zero(self) -> bool:
        """Whether the value is exactly zero."""
        return self.rational == 0 and self.pi == 0

    @property
    def is_rational(self) -> bool:
        """Whether the π coefficient is zero."""
        return self.pi == 0

    def __bool__(self) -> bool:
        return not self.is_zero

    # -- arithmetic --------------------------------------------------------------------

    def __neg__(self) -> Real:
        return Real(-self.rational, -self.pi)

    def __pos__(self) -> Real:
        return self

    def __abs__(self) -> Real:
        return -self if self < 0 else self

    def __add__(self, other: object) -> Real:
        o = _coerce(other)
        if o is None:
            return NotImplemented
        return Real(self.rational + o.rational, self.pi + o.pi)

    __radd__ = __add__

    def __sub__(self, other: object) -> Real:
        o = _coerce(other)
        if o is None:
            return NotImplemented
        return Real(self.rational - o.rational, self.pi - o.pi)

    def __rsub__(self, other: object) -> Real:
        o = _coerce(other)
        if o is None:
            return NotImplemented
        return o - self

    def __mul__(self, other: object) -> Real:
        o = _coerce(other)
        if o is None:
            return NotImplemented
        if o.is_rational:
            return Real(self.rational * o.rational, self.pi * o.rational)
        if self.is_rational:
            return Real(o.rational * self.rational, o.pi * self.rational)
        raise TypeError(f"({self}) * ({o}) is not of the form a + b*pi")

    __rmul__ = __mul__

    def __truediv__(self, other: object) -> Real:
        o = _coerce(other)
        if o is None:
            return NotImplemented
        if o.is_zero:
            raise ZeroDivisionError(f"({self}) / 0")
        if o.is_rational:
            return Real(self.rational / o.rational, self.pi / o.rational)
        k = self.pi / o.pi
        if self.rational == k * o.rational:  # proportional: the quotient is rational
            return Real(k)
        raise TypeError(f"({self}) / ({o}) is not of the form a + b*pi")

    def __rtruediv__(self, other: object) -> Real:
        o = _coerce(other)
        if o is None:
            return NotImplemented
        return o / self

    # -- comparison --------------------------------------------------------------------

    def __eq__(self, other: object) -> bool:
        o = _coerce(other)
        if o is None:
            return NotImplemented
        return self.rational == o.rational and self.pi == o.pi

    def __hash__(self) -> int:
        return hash(self.rational) if self.pi == 0 else hash((self.rational, self.pi))

    def _sign_of_difference(self, other: object) -> int | None:
        o = _coerce(other)
        return None if o is None else _sign(self.rational - o.rational, self.pi - o.pi)

    def __lt__(self, other: object) -> bool:
        s = self._sign_of_difference(other)
        return NotImplemented if s is None else s < 0

    def __le__(self, other: object) -> bool:
        s = self._sign_of_difference(other)
        return NotImplemented if s is None else s <= 0

    def __gt__(self, other: object) -> bool:
        s = self._sign_of_difference(other)
        return NotImplemented if s is None else s > 0

    def __ge__(self, other: object) -> bool:
        s = self._sign_of_difference(other)
        return NotImplemented if s is None else s >= 0

    # -- text --------------------------------------------------------------------------

    def __str__(self) -> str:
        r, p = self.rational, self.pi
        if p == 0:
            return str(r)
        num, den = abs(p.numerator), p.denominator
        pi_text = ("pi" if num == 1 else f"{num}*pi") + ("" if den == 1 else f"/{den}")
        if r == 0:
            return ("-" if p < 0 else "") + pi_text
        return f"{r} {'-' if p < 0 else '+'} {pi_text}"

    def __repr__(self) -> str:
        return f"Real({str(self)!r})"


RealLike: TypeAlias = int | float | Fraction | Real


def _coerce(x: object) -> Real | None:
    if isinstance(x, Real):
        return x
    if isinstance(x, bool):
        return None
    if isinstance(x, int | Fraction):
        return Real(x)
    return None


@cache
def _pi_scaled(digits: int) -> int:
    """``floor(π·10**digits)`` within ±10, by Machin's formula in integer arithmetic."""
    scale = 10 ** (digits + 10)

    def arctan_inv(n: int) -> int:
        total, term, k, sign = 0, scale // n, 1, 1
        while term:
            total += sign * (term // k)
            term //= n * n
            k += 2
            sign = -sign
        return total

    return (16 * arctan_inv(5) - 4 * arctan_inv(239)) // 10**10


def _sign(a: Fraction, b: Fraction) -> int:
    """Exact sign of ``a + b·π`` (π is irrational, so it is 0 only when a = b = 0)."""
    if b == 0:
        return (a > 0) - (a < 0)
    digits = 40
    while True:
        scale = 10**digits
        p = _pi_scaled(digits)
        lo, hi = a + b * Fraction(p - 20, scale), a + b * Fraction(p + 20, scale)
        if lo > 0 and hi > 0:
            return 1
        if lo < 0 and hi < 0:
            return -1
        digits *= 2


# -- the reader ------------------------------------------------------------------------
#
# Hand-written rather than a lark grammar: the language is five token kinds and four
# precedence levels, and a small recursive-descent reader gives exact columns, a hard
# bound on nesting (each level costs one Python frame), and one error message per
# situation, with no grammar file to ship as package data.
#
#   value   := expr [unit]            (unit only when angle=True)
#   expr    := term (('+' | '-') term)*
#   term    := unary (('*' | '/') unary)*
#   unary   := ('+' | '-') unary | product
#   product := primary (primary)*     implicit product, '2pi', '3(pi/4)': binds tighter
#   primary := NUMBER | 'pi' | 'π' | '(' expr ')'   than '*' and '/', so 1/2pi = 1/(2π)

_TOKEN = re.compile(
    r"(?P<ws>\s+)"
    r"|(?P<num>(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)"
    r"|(?P<name>[A-Za-z_][A-Za-z_0-9]*)"
    r"|(?P<pow>\*\*|\^)"
    r"|(?P<op>[-+*/()−·×°π])"
)
_OPERAND = ("a number", "'pi'", "'('", "'-'", "'+'")
_AFTER_OPERAND = ("'+'", "'-'", "'*'", "'/'", "'pi'", "'('")
_UNITS = ("'deg'", "'°'", "'rad'")
_SYMBOL = {"−": "-", "·": "*", "×": "*", "π": "pi", "°": "deg"}


@dataclass(frozen=True)
class _Tok:
    kind: str  # "num", "pi", "unit", "op", "end"
    text: str
    value: str
    offset: int


class _Reader:
    def __init__(self, text: str, angle: bool) -> None:
        self.text = text
        self.angle = angle
        self.tokens = self._tokenize()
        self.i = 0
        self.depth = 0

    def fail(self, message: str, offset: int, expected: tuple[str, ...] = ()) -> ParseError:
        before = self.text[:offset]
        line = before.count("\n") + 1
        column = offset - (before.rfind("\n") + 1) + 1
        m = _TOKEN.match(self.text, offset)
        tok_text = m.group() if m else self.text[offset:offset + 1]
        return ParseError(message, source=self.text, line=line, column=column,
                          text=tok_text, expected=expected)

    def _expected_after_operand(self) -> tuple[str, ...]:
        return _AFTER_OPERAND + (_UNITS if self.angle else ()) + ("end of input",)

    def _tokenize(self) -> list[_Tok]:
        tokens: list[_Tok] = []
        pos, text = 0, self.text
        while pos < len(text):
            m = _TOKEN.match(text, pos)
            if m is None:
                raise self.fail(f"unexpected character {text[pos]!r}", pos,
                                _OPERAND + _AFTER_OPERAND[2:4])
            kind, raw = m.lastgroup or "", m.group()
            if kind == "pow":
                raise self.fail(f"{raw!r} (power) is not supported; write the product out",
                                pos, _AFTER_OPERAND[:4])
            if kind == "name":
                kind = self._name_kind(raw, pos)
            elif kind == "op":
                value = _SYMBOL.get(raw, raw)
                kind = {"pi": "pi", "deg": "unit"}.get(value, "op")
                if kind == "unit" and not self.angle:
                    raise self.fail("'°' is only allowed in an angle", pos, _AFTER_OPERAND)
            if kind != "ws":
                tokens.append(_Tok(kind, raw, _SYMBOL.get(raw, raw), pos))
            pos = m.end()
        tokens.append(_Tok("end", "", "", len(text)))
        return tokens

    def _name_kind(self, name: str, pos: int) -> str:
        if name == "pi":
            return "pi"
        if name in ("deg", "rad"):
            if self.angle:
                return "unit"
            raise self.fail(f"unit {name!r} is only allowed in an angle", pos, _AFTER_OPERAND)
        valid = "'pi', and the units 'deg', 'rad'" if self.angle else "'pi'"
        raise self.fail(f"unknown name {name!r}: the only names allowed are {valid}",
                        pos, _OPERAND)

    def peek(self) -> _Tok:
        return self.tokens[self.i]

    def take(self) -> _Tok:
        tok = self.tokens[self.i]
        self.i += 1
        return tok

    def combine(self, op: _Tok, a: Real, b: Real) -> Real:
        try:
            if op.value == "+":
                out = a + b
            elif op.value == "-":
                out = a - b
            elif op.value == "*":
                out = a * b
            else:
                out = a / b
        except ZeroDivisionError:
            raise self.fail("division by zero", op.offset) from None
        except TypeError:
            what = "a product of two terms with pi" if op.value == "*" else \
                "a division by a term with pi (note: '1/2pi' means 1/(2*pi))"
            raise self.fail(f"{what} is not exact (not of the form a + b*pi); "
                            "write e.g. 'pi/2' or '3*pi/4'", op.offset) from None
        if _out_of_range(out, _MAX_WORKING, magnitude=False):
            raise self.fail("numbers too large or too finely divided", op.offset)
        return out

    def enter(self, offset: int) -> None:
        self.depth += 1
        if self.depth > MAX_DEPTH:
            raise self.fail(f"nested more than {MAX_DEPTH} levels deep", offset)

    def parse(self) -> Real:
        value, had_sum = self.expr()
        tok = self.peek()
        if tok.kind == "unit":
            self.take()
            if had_sum:
                raise self.fail(f"a unit after a sum is ambiguous; write '(...) {tok.text}'",
                                tok.offset)
            if tok.value == "deg":
                if not value.is_rational:
                    raise self.fail("'deg' needs a plain number before it, e.g. '90 deg'",
                                    tok.offset)
                value = Real(pi=value.rational / 180)
            tok = self.peek()
        if tok.kind != "end":
            raise self.fail(f"unexpected {tok.text!r}", tok.offset,
                            self._expected_after_operand())
        if _out_of_range(value, _MAX_MAGNITUDE, magnitude=True):
            raise self.fail("value too large or too finely divided (a magnitude or a "
                            "denominator beyond 1e300)", 0)
        return value

    def expr(self) -> tuple[Real, bool]:
        value = self.term()
        had_sum = False
        while self.peek().kind == "op" and self.peek().value in "+-":
            op = self.take()
            value = self.combine(op, value, self.term())
            had_sum = True
        return value, had_sum

    def term(self) -> Real:
        value = self.unary()
        while self.peek().kind == "op" and self.peek().value in "*/":
            op = self.take()
            value = self.combine(op, value, self.unary())
        return value

    def unary(self) -> Real:
        tok = self.peek()
        if tok.kind == "op" and tok.value in "+-":
            self.take()
            self.enter(tok.offset)
            operand = self.unary()
            self.depth -= 1
            return -operand if tok.value == "-" else operand
        return self.product()

    def product(self) -> Real:
        value = self.primary()
        while self.peek().kind == "pi" or self.peek().value == "(":
            tok = self.peek()
            value = self.combine(_Tok("op", "", "*", tok.offset), value, self.primary())
        return value

    def primary(self) -> Real:
        tok = self.take()
        if tok.kind == "num":
            return self.number(tok)
        if tok.kind == "pi":
            return Real(pi=1)
        if tok.value == "(" and tok.kind == "op":
            self.enter(tok.offset)
            value, _ = self.expr()
            close = self.take()
            if close.value != ")" or close.kind != "op":
                raise self.fail(f"expected ')' to close the '(' at column {tok.offset + 1}"
                                + ("" if close.kind == "end" else f", got {close.text!r}"),
                                close.offset, ("')'", *_AFTER_OPERAND[:4]))
            self.depth -= 1
            return value
        what = "end of input" if tok.kind == "end" else repr(tok.text)
        raise self.fail(f"expected a number, 'pi' or '(', got {what}", tok.offset, _OPERAND)

    def number(self, tok: _Tok) -> Real:
        exponent = tok.text.lower().partition("e")[2]
        if exponent and abs(int(exponent)) > _MAX_EXPONENT:
            raise self.fail(f"exponent out of range (at most ±{_MAX_EXPONENT})", tok.offset)
        return Real(Fraction(tok.text))


def parse_real(text: str, *, angle: bool = False) -> Real:
    """Read an exact real from ``text``; never evaluates code.

    Accepted: decimal numbers (``12``, ``0.5``, ``1e-3``), ``pi`` or ``π``, ``+ - * /``,
    parentheses, unary signs, implicit products (``2pi``, ``3(pi/4)``; they bind
    tighter than ``*`` and ``/``). With ``angle=True`` a trailing unit ``deg``, ``°`` or
    ``rad`` may follow (no unit means radians); degrees convert exactly.

    Args:
        text: The expression, at most :data:`MAX_LENGTH` characters.
        angle: Whether ``text`` is an angle (allows the unit); the result is in rad.

    Returns:
        The exact value.

    Raises:
        ParseError: With line, column and what would be valid, for anything else:
            names other than ``pi``, ``**``, calls, division by zero, a result not of
            the form ``a + b·π`` (``pi*pi``, ``1/pi``), a magnitude or a denominator
            above 1e300.

    >>> parse_real("pi/2"), parse_real("-3*pi/4"), parse_real("1e-3")
    (Real('pi/2'), Real('-3*pi/4'), Real('1/1000'))
    >>> parse_real("45.5°", angle=True)
    Real('91*pi/360')
    >>> parse_real("cos(1)")
    Traceback (most recent call last):
    ...
    acdm.errors.ParseError: 1:1: unknown name 'cos': the only names allowed are 'pi'
      cos(1)
      ^
    expected one of: a number, 'pi', '(', '-', '+'
    """
    if not isinstance(text, str):
        raise TypeError(f"parse_real() needs a str, got {type(text).__name__}")
    if len(text) > MAX_LENGTH:
        raise ParseError(f"expression too long ({len(text)} characters; at most {MAX_LENGTH})",
                         source=text[:MAX_LENGTH], line=1, column=MAX_LENGTH)
    return _Reader(text, angle).parse()
