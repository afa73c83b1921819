"""Polygons cut to an axis-aligned box, so that a large obstacle (a machine, a floor)
can be drawn around a small robot without stretching the view.

>>> import numpy as np
>>> square = np.array([[-1.0, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]])
>>> cut = clip_polygon(square, np.array([0.0, 0, -1]), np.array([2.0, 2, 1]))
>>> sorted(map(tuple, cut.tolist()))
[(0.0, 0.0, 0.0), (0.0, 1.0, 0.0), (1.0, 0.0, 0.0), (1.0, 1.0, 0.0)]
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

__all__ = ["clip_polygon"]

Array = NDArray[np.float64]


def _cut(points: Array, axis: int, limit: float, keep_below: bool) -> Array:
    """One Sutherland–Hodgman pass: the part of the closed polygon ``points`` on one side
    of the plane ``x[axis] = limit``."""
    side = points[:, axis] - limit
    inside = side <= 0.0 if keep_below else side >= 0.0
    out: list[Array] = []
    n = points.shape[0]
    for i in range(n):
        j = (i + 1) % n
        if inside[i]:
            out.append(points[i])
        if inside[i] != inside[j]:
            s = side[i] / (side[i] - side[j])
            out.append(points[i] + s * (points[j] - points[i]))
    return np.array(out, dtype=np.float64).reshape(-1, 3)


def clip_polygon(points: Array, lo: Array, hi: Array) -> Array | None:
    """The part of a flat polygon inside the box ``[lo, hi]``.

    Args:
        points: ``(k, 3)`` vertices of a convex or concave flat polygon, in order.
        lo: ``(3,)`` lower corner of the box (same frame and unit as ``points``).
        hi: ``(3,)`` upper corner.

    Returns:
        The cut polygon's vertices ``(m, 3)`` (the polygon itself when it lies inside),
        or ``None`` when less than a triangle is left.
    """
    pts = np.asarray(points, dtype=np.float64)
    if bool(np.all(pts >= lo)) and bool(np.all(pts <= hi)):
        return pts
    for axis in range(3):
        pts = _cut(pts, axis, float(lo[axis]), keep_below=False)
        if pts.shape[0] < 3:
            return None
        pts = _cut(pts, axis, float(hi[axis]), keep_below=True)
        if pts.shape[0] < 3:
            return None
    return pts
