"""Chain steps: validation, hashability, evaluation on both backends."""

from __future__ import annotations

import dataclasses
import math
from fractions import Fraction

import numpy as np
import pytest
import sympy
from hypothesis import given, settings

from acdm.errors import ModelError
from acdm.exact import Real
from acdm.kinematics import (
    MDH,
    NUMPY,
    SYMPY,
    Fixed,
    FixedMatrix,
    Prismatic,
    Revolute,
    joint_kind,
    mdh,
    pose,
    rot_axis,
    step_matrix,
    trans,
)
from tests.kinematics.strategies import fixed_steps, joint_steps

HALF_PI = Real(pi=Fraction(1, 2))


@pytest.mark.parametrize(("make", "message"), [
    (lambda: Revolute(axis=(0, 0, 2)), "unit vector"),
    (lambda: Revolute(axis=(0, 0)), "3 numbers, got 2"),  # type: ignore[arg-type]
    (lambda: Prismatic(axis="xyz"), "3 numbers"),  # type: ignore[arg-type]
    (lambda: Fixed(xyz=(0, math.nan, 0)), r"Fixed.xyz\[1\] must be finite"),
    (lambda: Fixed(rpy=(True, 0, 0)), "must be a number"),
    (lambda: MDH(0, 0, "pi", 0), "MDH.theta must be a number"),  # type: ignore[arg-type]
    (lambda: MDH(0, 0, 0, 0, joint="P"), "'R', 'D' or None"),  # type: ignore[arg-type]
    (lambda: FixedMatrix.from_array(np.ones((4, 4))), "rigid transform"),
    (lambda: FixedMatrix(((1.0, 0.0),)), "4×4"),
])
def test_bad_steps_are_model_errors(make: object, message: str) -> None:
    with pytest.raises(ModelError, match=message):
        make()  # type: ignore[operator]


def test_steps_are_frozen_hashable_data() -> None:
    a = MDH(HALF_PI, 254, HALF_PI, 0)
    assert a == MDH(HALF_PI, 254, HALF_PI, 0) and hash(a) == hash(MDH(HALF_PI, 254, HALF_PI, 0))
    r = Revolute(axis=[0, 0, 1], point=np.array([1.0, 2.0, 3.0]))  # type: ignore[arg-type]
    assert r.axis == (0, 0, 1) and r.point == (1.0, 2.0, 3.0)
    assert isinstance(r.point[0], float)
    assert len({a, r, Fixed(), Prismatic(), FixedMatrix.from_array(np.eye(4))}) == 5
    with pytest.raises(dataclasses.FrozenInstanceError):
        r.axis = (1, 0, 0)  # type: ignore[misc]


def test_joint_kinds_and_missing_q() -> None:
    assert [joint_kind(s) for s in (Revolute(), Prismatic(), MDH(0, 0, 0, 0, "D"),
                                    MDH(0, 0, 0, 0, None), Fixed())] == ["R", "D", "D", None, None]
    with pytest.raises(ModelError, match="needs a joint value"):
        step_matrix(Revolute(), None)


def test_step_values() -> None:
    assert np.allclose(step_matrix(Revolute((0, 0, 1), (5, 0, 0)), math.pi)[:3, 3], [10, 0, 0])
    assert np.allclose(step_matrix(Prismatic((0.6, 0.8, 0)), 10.0)[:3, 3], [6, 8, 0])
    assert np.allclose(step_matrix(MDH(0.1, 2, 0.3, 4, "R"), 0.5), mdh(0.1, 2, 0.8, 4))
    assert np.allclose(step_matrix(MDH(0.1, 2, 0.3, 4, "D"), 0.5), mdh(0.1, 2, 0.3, 4.5))
    assert np.allclose(step_matrix(MDH(0.1, 2, 0.3, 4, None), 99.0), mdh(0.1, 2, 0.3, 4))
    assert np.allclose(step_matrix(Fixed((1, 2, 3), (0.1, 0.2, 0.3)), None),
                       pose((1, 2, 3), (0.1, 0.2, 0.3)))
    T = pose((1, 2, 3), (0.1, 0.2, 0.3))
    assert np.array_equal(step_matrix(FixedMatrix.from_array(T), None), T)


def test_batched_joint_values() -> None:
    q = np.linspace(-1, 1, 9)
    for step in (Revolute((0.6, 0, 0.8), (1, 2, 3)), Prismatic((0, 1, 0)), MDH(1, 2, 3, 4, "D")):
        M = step_matrix(step, q)
        assert M.shape == (9, 4, 4)
        assert all(np.allclose(M[i], step_matrix(step, float(q[i]))) for i in range(9))


def test_symbolic_steps_are_exact() -> None:
    x = sympy.Symbol("x")
    assert step_matrix(Revolute((0, 0, 1), (10, 0, 0)), x, SYMPY) == rot_axis(
        (0, 0, 1), x, SYMPY, point=(10, 0, 0))
    assert step_matrix(Prismatic((0, 0, 1)), x, SYMPY) == trans(0, 0, x, SYMPY)
    fixed = step_matrix(Fixed((0, 0, 420), (HALF_PI, 0, -HALF_PI)), None, SYMPY)
    assert not fixed.atoms(sympy.Float) and fixed[2, 3] == 420


@settings(max_examples=100, deadline=None)
@given(joint_steps, fixed_steps)
def test_symbolic_equals_numeric(joint: object, fixed: object) -> None:
    x = sympy.Symbol("x")
    for step, value in ((joint, 0.7), (fixed, None)):
        sym = step_matrix(step, x if value is not None else None, SYMPY)  # type: ignore[arg-type]
        if value is not None:
            sym = sym.subs(x, value)
        num = step_matrix(step, value, NUMPY)  # type: ignore[arg-type]
        assert np.allclose(np.array(sym.evalf(), dtype=float), num, atol=1e-9)
