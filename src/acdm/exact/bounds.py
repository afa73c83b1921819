"""The largest magnitude of a number that ``acdm`` takes from a user.

Finite but huge inputs (``a: 1e308``) are as hostile as non-finite ones: sums, squares
and products of them overflow to ``inf`` or ``nan`` deep inside a computation (a D-H
derivation, an inertia, a forward kinematics result). Every reader of user numbers
(catalogs, robot files, D-H tables, URDF, poses and joint values on the command line)
refuses a number above :data:`MAX_INPUT` (10³⁰) in magnitude, with its location,
before it can do so. The bound is far beyond any robot in any unit, above the 1e16
that URDF files write for "no limit", and small enough that sums over the longest
allowed chain of such values, their squares (inertias) and the higher products of
dynamics and D-H derivation stay finite float64 values (below 1e300).

>>> input_problem(1e308)
'1e+308 is too large: acdm reads numbers up to 1e30 in magnitude'
>>> input_problem(420) is None, input_problem(Real(pi=3)) is None
(True, True)
"""

from __future__ import annotations

from fractions import Fraction

from acdm.errors import ParseError
from acdm.exact.reader import parse_real
from acdm.exact.real import Real

__all__ = ["MAX_INPUT", "input_problem", "parse_input"]

#: Largest magnitude of a number read from a user.
MAX_INPUT = 1e30
_LIMIT = Fraction(10**30)


def input_problem(value: Real | float | int | Fraction) -> str | None:
    """Why ``value`` is out of the input range, or ``None`` when it is in it.

    Exact values are compared exactly (no float conversion that could overflow); a
    ``Real`` ``a + b·π`` is in range when ``|a| + 4·|b|`` is at most the bound.
    """
    if isinstance(value, Real):
        size = abs(value.rational) + 4 * abs(value.pi)
        shown = f"{float(value):.6g}" if size < 10**300 else "a number above 1e300"
    elif isinstance(value, float):
        if -MAX_INPUT < value < MAX_INPUT:  # the common case, exact: no float below
            return None                     # 1e30 exceeds 10**30
        if value != value or value in (float("inf"), float("-inf")):
            return f"the non-finite number {value} is not allowed"
        size, shown = Fraction(abs(value)), f"{value:.6g}"
    else:
        size = abs(Fraction(value))
        shown = f"{float(size):.6g}" if size < 10**300 else "a number above 1e300"
        if value < 0 and size < 10**300:
            shown = "-" + shown
    if size > _LIMIT:
        return f"{shown} is too large: acdm reads numbers up to 1e30 in magnitude"
    return None


def parse_input(text: str, *, angle: bool = False) -> Real:
    """:func:`~acdm.exact.parse_real` for a number a user typed: also refuses a
    magnitude above :data:`MAX_INPUT`.

    Raises:
        ParseError: What :func:`~acdm.exact.parse_real` refuses, and a value too large.

    >>> parse_input("pi/2")
    Real('pi/2')
    >>> parse_input("2e40")
    Traceback (most recent call last):
    ...
    acdm.errors.ParseError: 1:1: 2e+40 is too large: acdm reads numbers up to 1e30 in magnitude
      2e40
      ^
    """
    value = parse_real(text, angle=angle)
    problem = input_problem(value)
    if problem is not None:
        raise ParseError(problem, source=text, line=1, column=1)
    return value
