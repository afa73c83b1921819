"""The box surface layout (acdm.catalog.layout)."""

from __future__ import annotations

from fractions import Fraction

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from acdm.catalog.layout import BOX_SURFACE_CODES, DEFAULT_SURFACE, box_layout
from acdm.exact import Real

sizes = st.integers(1, 2000)

# Outward normal of each face in the module frame.
NORMALS = {1: (0, 0, 1), 2: (1, 0, 0), 3: (0, 1, 0), 4: (-1, 0, 0), 5: (0, -1, 0)}


@given(sizes, sizes, sizes)
def test_surfaces_sit_on_their_faces_with_z_out(x: int, y: int, h: int) -> None:
    layout = dict(box_layout((x, y, h)))
    assert tuple(layout) == BOX_SURFACE_CODES and DEFAULT_SURFACE == 1
    head = min(x, h)
    for code, pose in layout.items():
        m = pose.as_matrix()
        normal = np.array(NORMALS[code], dtype=float)
        np.testing.assert_allclose(m[:3, 2], normal, atol=1e-15)  # z out of the face
        assert np.isclose(np.linalg.det(m[:3, :3]), 1.0)
        if code == 1:
            assert pose.xyz == (0, 0, h)
            np.testing.assert_allclose(m[:3, :3], np.eye(3), atol=1e-15)
        else:
            half = Fraction(x if code in (2, 4) else y, 2)
            assert sum(c * n for c, n in zip(pose.xyz, NORMALS[code], strict=True)) == half
            assert pose.xyz[2] == h - Fraction(head, 2)
            np.testing.assert_allclose(m[:3, 0], [0, 0, -1], atol=1e-15)  # x back down


@given(sizes, sizes, sizes)
def test_rotations_are_exact_quarter_turns(x: int, y: int, h: int) -> None:
    for _, pose in box_layout((x, y, h)):
        for angle in pose.rpy:
            assert angle.rational == 0 and (angle.pi * 2).denominator == 1
        assert all(isinstance(c, Real) for c in pose.xyz)


def test_type1_numbers() -> None:
    layout = dict(box_layout((146, 146, 293)))
    assert layout[1].xyz == (0, 0, 293)
    assert layout[2].xyz == (73, 0, 220) and layout[2].rpy == (0, Real(pi=Fraction(1, 2)), 0)
    assert layout[3].xyz == (0, 73, 220) and layout[3].rpy[2] == Real(pi=Fraction(1, 2))
    assert layout[4].xyz == (-73, 0, 220) and layout[4].rpy[2] == Real(pi=1)
    assert layout[5].xyz == (0, -73, 220) and layout[5].rpy[2] == Real(pi=Fraction(-1, 2))


def test_flat_module_head_is_its_height() -> None:
    layout = dict(box_layout((200, 200, 50)))
    assert layout[2].xyz == (100, 0, 25)


def test_decimal_envelope_stays_exact() -> None:
    layout = dict(box_layout((90.5, 90.5, 181.25)))
    assert layout[2].xyz == (Fraction(181, 4), 0, Fraction(181.25 - 45.25))
