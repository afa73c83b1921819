"""One source of truth for numeric and symbolic math.

Every transform in :mod:`acdm.kinematics.transforms` is written once over a
:class:`Backend` and runs on floats, on ``(N,)`` arrays of joint values (batched,
float64) with :data:`NUMPY`, or on sympy symbols with :data:`SYMPY` (spatialmath
style). sympy is imported only when :data:`SYMPY` is first used, so
``import acdm.kinematics`` does not import it.

Constants (lengths, angles) may be ``int``, :class:`fractions.Fraction`, ``float`` or
an exact value with ``__float__`` and ``to_sympy()`` (:class:`acdm.exact.Real`).
:data:`SYMPY` keeps ``int``, ``Fraction`` and exact values exact; only a ``float``
given by the user becomes a ``sympy.Float``.

>>> NUMPY.matrix([[1, 0], [0, NUMPY.cos(0)]]).tolist()
[[1.0, 0.0], [0.0, 1.0]]
>>> NUMPY.matrix([[NUMPY.const([0.0, 1.0]), 2]]).shape
(2, 1, 2)
>>> SYMPY.const(Fraction(1, 2))
1/2
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from fractions import Fraction
from typing import Any, Protocol, TypeGuard, runtime_checkable

import numpy as np

from acdm.errors import ModelError, quote

__all__ = ["NUMPY", "SYMPY", "Backend", "ExactLike", "NumpyBackend", "Scalar", "SympyBackend",
           "is_scalar"]


@runtime_checkable
class ExactLike(Protocol):
    """An exact constant (e.g. :class:`acdm.exact.Real`): a float value and a sympy value."""

    def __float__(self) -> float: ...

    def to_sympy(self) -> Any: ...


Scalar = ExactLike | Fraction | int | float
"""A constant of a kinematic description (a length in the robot's unit or an angle in rad)."""


class Backend(Protocol):
    """The operations the transforms need. Values are backend-native (floats/arrays or sympy).

    Attributes:
        name: ``"numpy"`` or ``"sympy"``.
        exact: True when the backend keeps exact constants exact (no rounding).
    """

    name: str
    exact: bool

    def const(self, x: Any) -> Any:
        """Convert a constant (or pass a backend-native value through)."""

    def cos(self, x: Any) -> Any:
        """Cosine of an angle in rad."""

    def sin(self, x: Any) -> Any:
        """Sine of an angle in rad."""

    def matrix(self, rows: Sequence[Sequence[Any]]) -> Any:
        """A matrix from nested rows (numpy: broadcast to ``(..., rows, cols)``)."""

    def matmul(self, a: Any, b: Any) -> Any:
        """Matrix product ``a · b`` (numpy: broadcast over leading axes)."""

    def identity(self) -> Any:
        """The 4×4 identity."""


_EXACT_CLASSES: set[type] = set()


def is_scalar(x: object) -> TypeGuard[Scalar]:
    """Whether ``x`` is a constant: an ``int`` (not a ``bool``), ``float``, ``Fraction``
    or :class:`ExactLike` value.

    ``isinstance`` against a runtime-checkable Protocol inspects the class's attributes
    at every call (several µs: a quarter of the design search's census time went there),
    so the classes found to be :class:`ExactLike` are remembered.

    >>> is_scalar(Fraction(1, 3)), is_scalar(True), is_scalar("1")
    (True, False, False)
    """
    t = type(x)
    if t is float or t is int or t is Fraction or t in _EXACT_CLASSES:
        return True
    if t is bool:
        return False
    if isinstance(x, int | float | Fraction):
        return not isinstance(x, bool)
    if isinstance(x, ExactLike):
        _EXACT_CLASSES.add(t)
        return True
    return False


def _check_number(x: object) -> None:
    if not is_scalar(x):
        raise ModelError(f"expected a number (int, Fraction, float or exact value), got {quote(x)}")


class NumpyBackend:
    """float64 numpy: scalars give ``(4, 4)``, ``(N,)`` joint arrays give ``(N, 4, 4)``."""

    name = "numpy"
    exact = False

    def const(self, x: Any) -> Any:
        """Return ``x`` as float, or an array of float64 for array input.

        >>> NUMPY.const(Fraction(1, 4))
        0.25
        """
        t = type(x)
        if t is float:
            return x
        if t is int or t is np.float64:
            return float(x)
        if isinstance(x, np.ndarray | list | tuple):
            return np.asarray(x, dtype=np.float64)
        if isinstance(x, np.floating | np.integer):
            return float(x)
        _check_number(x)
        return float(x)

    def cos(self, x: Any) -> Any:
        """Cosine (``math.cos`` for a float, ``np.cos`` for an array)."""
        return math.cos(x) if isinstance(x, float) else np.cos(x)

    def sin(self, x: Any) -> Any:
        """Sine (``math.sin`` for a float, ``np.sin`` for an array)."""
        return math.sin(x) if isinstance(x, float) else np.sin(x)

    def matrix(self, rows: Sequence[Sequence[Any]]) -> Any:
        """Broadcast scalar and array entries into one ``(..., len(rows), len(rows[0]))`` array."""
        values = [[self.const(v) for v in row] for row in rows]
        if all(isinstance(v, float) for row in values for v in row):
            return np.array(values, dtype=np.float64)
        batch = np.broadcast_shapes(*(np.shape(v) for row in values for v in row))
        out = np.empty((*batch, len(values), len(values[0])), dtype=np.float64)
        for i, row in enumerate(values):
            for j, v in enumerate(row):
                out[..., i, j] = v
        return out

    def matmul(self, a: Any, b: Any) -> Any:
        """``a @ b`` with broadcasting."""
        return np.matmul(a, b)

    def identity(self) -> Any:
        """``np.eye(4)``."""
        return np.eye(4)


class SympyBackend:
    """Exact sympy: ``int`` → Integer, ``Fraction`` → Rational, exact values via ``to_sympy()``."""

    name = "sympy"
    exact = True

    def const(self, x: Any) -> Any:
        """Return ``x`` as a sympy number; sympy expressions pass through unchanged.

        >>> SYMPY.const(3), SYMPY.const(0.5)
        (3, 0.500000000000000)
        """
        import sympy

        if isinstance(x, sympy.Basic):
            return x
        if isinstance(x, np.integer):
            return sympy.Integer(int(x))
        if isinstance(x, np.floating):
            return sympy.Float(float(x))
        _check_number(x)
        if isinstance(x, int):
            return sympy.Integer(x)
        if isinstance(x, Fraction):
            return sympy.Rational(x.numerator, x.denominator)
        if isinstance(x, float):
            return sympy.Float(x)
        value = x.to_sympy()
        if not isinstance(value, sympy.Basic):
            raise ModelError(f"{quote(x)}.to_sympy() did not return a sympy object")
        return value

    def cos(self, x: Any) -> Any:
        """``sympy.cos`` (exact at multiples of π/2: ``cos(pi/2)`` is ``0``)."""
        import sympy

        return sympy.cos(self.const(x))

    def sin(self, x: Any) -> Any:
        """``sympy.sin``."""
        import sympy

        return sympy.sin(self.const(x))

    def matrix(self, rows: Sequence[Sequence[Any]]) -> Any:
        """A ``sympy.Matrix`` of the entries (constants converted exactly)."""
        import sympy

        return sympy.Matrix([[self.const(v) for v in row] for row in rows])

    def matmul(self, a: Any, b: Any) -> Any:
        """``a * b`` (sympy evaluates products with exact 0 and 1 exactly)."""
        return a * b

    def identity(self) -> Any:
        """``sympy.eye(4)``."""
        import sympy

        return sympy.eye(4)


NUMPY: Backend = NumpyBackend()
"""float64 numpy backend (batched over leading axes)."""

SYMPY: Backend = SympyBackend()
"""Exact sympy backend."""
