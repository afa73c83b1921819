"""The numeric and symbolic backends."""

from __future__ import annotations

import subprocess
import sys
from fractions import Fraction

import numpy as np
import pytest
import sympy

from acdm.errors import ModelError
from acdm.exact import Real
from acdm.kinematics import NUMPY, SYMPY


def test_import_does_not_import_sympy() -> None:
    code = "import sys, acdm.kinematics; print('sympy' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


@pytest.mark.parametrize(("value", "expected"), [
    (3, 3.0), (Fraction(1, 4), 0.25), (0.5, 0.5), (Real(pi=Fraction(1, 2)), np.pi / 2),
    (np.float32(2.0), 2.0), (np.int64(7), 7.0),
])
def test_numpy_const(value: object, expected: float) -> None:
    out = NUMPY.const(value)
    assert isinstance(out, float) and out == expected


def test_numpy_const_arrays_are_float64() -> None:
    out = NUMPY.const([1, 2, 3])
    assert out.dtype == np.float64 and out.shape == (3,)


@pytest.mark.parametrize("backend", [NUMPY, SYMPY])
@pytest.mark.parametrize("bad", [True, "1.0", None, object()])
def test_const_rejects_non_numbers(backend: object, bad: object) -> None:
    with pytest.raises(ModelError, match="expected a number"):
        backend.const(bad)  # type: ignore[attr-defined]


def test_sympy_const_is_exact() -> None:
    assert SYMPY.const(3) == sympy.Integer(3) and isinstance(SYMPY.const(3), sympy.Integer)
    assert SYMPY.const(Fraction(2, 3)) == sympy.Rational(2, 3)
    assert SYMPY.const(Real(Fraction(1, 2), Fraction(-1, 4))) == sympy.Rational(1, 2) - sympy.pi / 4
    assert isinstance(SYMPY.const(0.5), sympy.Float)  # only a user float becomes a Float
    q = sympy.Symbol("q")
    assert SYMPY.const(q) is q
    assert SYMPY.cos(Real(pi=Fraction(1, 2))) == 0 and SYMPY.sin(Real(pi=1)) == 0


def test_numpy_matrix_broadcasts() -> None:
    q = np.linspace(0, 1, 5)
    M = NUMPY.matrix([[1, q], [NUMPY.cos(q), Fraction(1, 2)]])
    assert M.shape == (5, 2, 2) and M.dtype == np.float64
    assert np.array_equal(M[:, 0, 1], q) and np.all(M[:, 1, 1] == 0.5)
    assert NUMPY.matrix([[1, 2], [3, 4]]).shape == (2, 2)


def test_matmul_and_identity() -> None:
    A = np.arange(16.0).reshape(4, 4)
    assert np.array_equal(NUMPY.matmul(NUMPY.identity(), A), A)
    batch = np.stack([A, 2 * A])
    assert NUMPY.matmul(A, batch).shape == (2, 4, 4)
    S = SYMPY.matrix([[sympy.Symbol("x")] * 4] * 4)
    assert SYMPY.matmul(SYMPY.identity(), S) == S


class _OtherExact:
    """An exact constant of another library: only the ExactLike protocol."""

    def __float__(self) -> float:
        return 0.125

    def to_sympy(self) -> object:
        return sympy.Rational(1, 8)


@pytest.mark.parametrize(("value", "ok"), [
    (3, True), (2.5, True), (Fraction(1, 3), True), (Real(pi=Fraction(1, 2)), True),
    (np.float64(1.0), True), (_OtherExact(), True), (_OtherExact(), True),
    (True, False), (np.bool_(True), False), ("1", False), (None, False), (object(), False),
])
def test_is_scalar(value: object, ok: bool) -> None:
    """The fast type checks agree with the protocol check, the second time too (the
    remembered classes)."""
    from acdm.kinematics.backend import is_scalar

    assert is_scalar(value) is ok
    assert is_scalar(value) is ok
    if ok:
        assert NUMPY.const(value) == float(value)  # type: ignore[arg-type]
    else:
        with pytest.raises(ModelError, match="expected a number"):
            NUMPY.const(value)
