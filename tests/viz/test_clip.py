"""Polygons cut to a box: what is inside stays, what is outside goes, the cut edge lies
on the box."""

from __future__ import annotations

import numpy as np
import pytest

from acdm.viz.clip import clip_polygon

LO, HI = np.zeros(3), np.ones(3)


def _area(points: np.ndarray) -> float:
    """Area of a flat polygon (the norm of the vector area)."""
    total = np.zeros(3)
    for i in range(points.shape[0]):
        total += np.cross(points[i], points[(i + 1) % points.shape[0]])
    return float(np.linalg.norm(total) / 2)


def test_a_polygon_inside_is_kept_as_it_is() -> None:
    tri = np.array([[0.1, 0.1, 0.5], [0.9, 0.1, 0.5], [0.5, 0.9, 0.5]])
    out = clip_polygon(tri, LO, HI)
    assert out is not None and np.array_equal(out, tri)


def test_a_polygon_outside_is_dropped() -> None:
    tri = np.array([[2.0, 2, 2], [3, 2, 2], [2, 3, 2]])
    assert clip_polygon(tri, LO, HI) is None


def test_a_large_square_is_cut_to_the_box_face() -> None:
    square = np.array([[-5.0, -5, 0.5], [5, -5, 0.5], [5, 5, 0.5], [-5, 5, 0.5]])
    out = clip_polygon(square, LO, HI)
    assert out is not None
    assert _area(out) == pytest.approx(1.0)
    assert np.all(out >= LO - 1e-12) and np.all(out <= HI + 1e-12)


def test_a_triangle_across_a_corner_keeps_its_part_inside() -> None:
    # the right triangle x + y <= 1.5 at z = 0.5 inside [0, 1]²: area 1 − 0.5²/2
    tri = np.array([[0.0, 0, 0.5], [1.5, 0, 0.5], [0, 1.5, 0.5]])
    out = clip_polygon(tri, LO, HI)
    assert out is not None
    assert _area(out) == pytest.approx(1.0 - 0.125)
    assert np.all(out[:, 0] + out[:, 1] <= 1.5 + 1e-12)


def test_a_slanted_face_is_cut_by_several_planes() -> None:
    # a face that leaves the box through z and through x
    quad = np.array([[-1.0, 0.5, -1], [2, 0.5, -1], [2, 0.5, 2], [-1, 0.5, 2]])
    out = clip_polygon(quad, LO, HI)
    assert out is not None and _area(out) == pytest.approx(1.0)
    assert set(np.round(out[:, 1], 12)) == {0.5}
