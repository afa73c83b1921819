"""The safe reader of exact reals: :func:`parse_real`.

Hand-written rather than a lark grammar: the language is five token kinds and four
precedence levels, and a small recursive-descent reader gives exact columns, a hard
bound on nesting (each level costs one Python frame), and one error message per
situation, with no grammar file to ship as package data. Nothing is evaluated:
tokens are matched by one regular expression and combined with exact arithmetic.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from fractions import Fraction

from acdm.errors import ParseError
from acdm.exact.real import MAX_DEPTH, Real

__all__ = ["MAX_LENGTH", "parse_real"]

#: Longest text :func:`parse_real` reads (characters); long enough for ``str()`` of
#: any value it returns, so that every result re-parses.
MAX_LENGTH = 4096

#: Largest magnitude of a literal's exponent (so ``1e999`` is refused), and of each
#: part of a result and of its denominator (10**300: every result is a finite float
#: and its ``str()`` fits in ``acdm.exact.MAX_LENGTH``).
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


# Grammar:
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
