"""Exact numbers: reals of the form ``a + b·π`` and a safe reader for them.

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

from fractions import Fraction  # noqa: F401 - the doctests above use it
from typing import TYPE_CHECKING

from acdm.lazy import lazy_exports

if TYPE_CHECKING:
    from acdm.exact.bounds import MAX_INPUT, input_problem, parse_input
    from acdm.exact.reader import MAX_LENGTH, parse_real
    from acdm.exact.real import MAX_DEPTH, Real, RealLike
else:  # the names load their module on first use (acdm.lazy)
    __getattr__, __dir__ = lazy_exports(__name__, {
        "acdm.exact.bounds": ["MAX_INPUT", "input_problem", "parse_input"],
        "acdm.exact.reader": ["MAX_LENGTH", "parse_real"],
        "acdm.exact.real": ["MAX_DEPTH", "Real", "RealLike"],
    })

__all__ = ["MAX_DEPTH", "MAX_INPUT", "MAX_LENGTH", "Real", "RealLike", "input_problem",
           "parse_input", "parse_real"]
