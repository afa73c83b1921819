"""Length units of catalogs and robots.

>>> metres_per("mm")
Fraction(1, 1000)
"""

from __future__ import annotations

from fractions import Fraction

from acdm.errors import CatalogError, quote

__all__ = ["LENGTH_UNITS", "metres_per"]

#: Metres per length unit, exactly.
LENGTH_UNITS: dict[str, Fraction] = {"mm": Fraction(1, 1000), "cm": Fraction(1, 100),
                                     "m": Fraction(1)}


def metres_per(unit: str) -> Fraction:
    """Metres in one ``unit`` (``mm``, ``cm`` or ``m``), exactly."""
    try:
        return LENGTH_UNITS[unit]
    except KeyError:
        raise CatalogError(f"unknown length unit {quote(unit)}; valid units: mm, cm, m",
                           path="<catalog>") from None
