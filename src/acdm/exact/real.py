"""Exact reals of the form ``a + b·π``: a rational part plus a rational multiple of π,
so that a symbolic model built from them stays exact (``cos(pi/2)`` is ``0``, not
``6.1e-17``). :func:`acdm.exact.parse_real` reads them from text.

>>> Real(Fraction(1, 2), Fraction(1, 3))
Real('1/2 + pi/3')
>>> float(Real(pi=Fraction(-1, 4)))
-0.7853981633974483
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction
from functools import cache
from typing import TYPE_CHECKING, TypeAlias

if TYPE_CHECKING:
    import sympy

__all__ = ["MAX_DEPTH", "Real", "RealLike"]

#: Deepest nesting of parentheses and unary signs :func:`parse_real` accepts.
MAX_DEPTH = 32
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
