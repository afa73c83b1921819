"""Transforms over both backends; Equation (2) and Table 2 → Equations (3)-(8) exactly."""

from __future__ import annotations

import math

import numpy as np
import pytest
import sympy
from hypothesis import given, settings
from hypothesis import strategies as st

from acdm.kinematics import (
    MDH,
    SYMPY,
    inv_transform,
    is_rotation,
    mdh,
    pose,
    rot_axis,
    rotx,
    roty,
    rotz,
    rpy,
    step_matrix,
    trans,
)
from tests.kinematics import paper
from tests.kinematics.strategies import unit_vectors

angle = st.floats(-2 * math.pi, 2 * math.pi)
al, a, th, d, q = sympy.symbols("alpha a theta d q", real=True)


def _floats(M: sympy.Matrix) -> set[sympy.Basic]:
    return set(M.atoms(sympy.Float))


def test_equation_2_symbolically() -> None:
    """mdh() is the paper's Equation (2) and the product RotX·TransX·RotZ·TransZ."""
    ca, sa, ct, st_ = sympy.cos(al), sympy.sin(al), sympy.cos(th), sympy.sin(th)
    eq2 = sympy.Matrix([[ct, -st_, 0, a], [st_ * ca, ct * ca, -sa, -d * sa],
                        [st_ * sa, ct * sa, ca, d * ca], [0, 0, 0, 1]])
    got = mdh(al, a, th, d, backend=SYMPY)
    product = (rotx(al, SYMPY) * trans(a, 0, 0, SYMPY) * rotz(th, SYMPY) * trans(0, 0, d, SYMPY))
    assert got == eq2
    assert sympy.simplify(product - eq2) == sympy.zeros(4, 4)


@pytest.mark.parametrize("i", range(1, 7))
def test_table_2_gives_equations_3_to_8_exactly(i: int) -> None:
    alpha, a_prev, offset, d_i = paper.table2()[i - 1]
    theta = paper.THETA[i - 1]
    expected = paper.equation(i)
    direct = mdh(alpha, a_prev, theta, d_i, backend=SYMPY)
    via_step = step_matrix(MDH(alpha, a_prev, offset, d_i, joint="R"),
                           theta - offset.to_sympy(), SYMPY)  # theta_i = q_i + offset_i
    assert direct == expected  # structural equality: exact 0, ±1 and integers
    assert via_step == expected
    assert not _floats(direct) and not _floats(via_step)


def test_right_angles_are_exact() -> None:
    got = mdh(sympy.pi / 2, 0, q + sympy.pi / 2, 0, backend=SYMPY)
    expected = sympy.Matrix([[-sympy.sin(q), -sympy.cos(q), 0, 0], [0, 0, -1, 0],
                             [sympy.cos(q), -sympy.sin(q), 0, 0], [0, 0, 0, 1]])
    assert got == expected
    R = rpy(sympy.pi / 2, 0, sympy.pi, SYMPY)
    assert not _floats(R) and set(R) <= {0, 1, -1}


@pytest.mark.parametrize(("axis", "expected"), [
    ((0, 0, 1), rotz(q, SYMPY)), ((1, 0, 0), rotx(q, SYMPY)),
    ((0, -1, 0), roty(-q, SYMPY)), ((0.0, 0.0, -1.0), rotz(-q, SYMPY)),
])
def test_rot_axis_is_exact_for_aligned_axes(axis: tuple[float, ...], expected: object) -> None:
    got = rot_axis(axis, q, SYMPY)
    assert got == expected and not _floats(got)


def test_rot_axis_about_a_line_exact() -> None:
    got = rot_axis((0, 0, 1), q, SYMPY, point=(10, 0, 0))
    assert got[:3, 3] == sympy.Matrix([10 - 10 * sympy.cos(q), -10 * sympy.sin(q), 0])


@settings(max_examples=100, deadline=None)
@given(unit_vectors(), angle, angle, st.tuples(*[st.floats(-100, 100)] * 3))
def test_rot_axis_properties(k: tuple[float, ...], t1: float, t2: float,
                             p: tuple[float, ...]) -> None:
    R = rot_axis(k, t1)
    assert is_rotation(R)
    assert np.allclose(R[:3, :3] @ np.array(k), k, atol=1e-12)
    assert math.isclose(np.trace(R[:3, :3]), 1 + 2 * math.cos(t1), abs_tol=1e-12)
    assert np.allclose(rot_axis(k, t1) @ rot_axis(k, t2), rot_axis(k, t1 + t2), atol=1e-12)
    T = rot_axis(k, t1, point=p)
    assert np.allclose(T @ [*p, 1.0], [*p, 1.0], atol=1e-11)  # points on the line stay
    sym = rot_axis(k, sympy.Float(t1), SYMPY)
    assert np.allclose(np.array(sym, dtype=float), R, atol=1e-12)


@settings(max_examples=100, deadline=None)
@given(angle, angle, angle, st.floats(-1e3, 1e3), st.floats(-1e3, 1e3))
def test_numeric_identities(r: float, p: float, y: float, x: float, z: float) -> None:
    assert np.allclose(rpy(r, p, y), rotz(y) @ roty(p) @ rotx(r), atol=1e-15)
    assert np.allclose(pose((x, 0, z), (r, p, y)), trans(x, 0, z) @ rpy(r, p, y), atol=1e-12)
    assert np.allclose(mdh(r, x, p, z), rotx(r) @ trans(x, 0, 0) @ rotz(p) @ trans(0, 0, z),
                       atol=1e-12)
    T = pose((x, 1.0, z), (r, p, y))
    assert np.allclose(inv_transform(T) @ T, np.eye(4), atol=1e-12)
    assert is_rotation(T)
    sym = mdh(sympy.Float(r), x, sympy.Float(p), z, SYMPY)
    assert np.allclose(np.array(sym, dtype=float), mdh(r, x, p, z), atol=1e-9)


def test_batched_shapes_and_values() -> None:
    t = np.linspace(-3, 3, 7)
    for f in (rotx, roty, rotz):
        M = f(t)
        assert M.shape == (7, 4, 4)
        assert all(np.array_equal(M[i], f(float(t[i]))) for i in range(7))
    assert mdh(0.1, 2.0, t, 3.0).shape == (7, 4, 4)
    assert rot_axis((0.6, 0.8, 0.0), t, point=(1, 2, 3)).shape == (7, 4, 4)
    assert inv_transform(mdh(0.1, 2.0, t, 3.0)).shape == (7, 4, 4)
    assert is_rotation(rotx(t))


def test_is_rotation_rejects() -> None:
    assert not is_rotation(np.diag([1.0, 1.0, -1.0]))
    assert not is_rotation(np.eye(3) * (1 + 1e-9))
    assert not is_rotation(np.full((3, 3), np.nan))
    assert not is_rotation(np.eye(2))
