"""Subproblem 5 (three rotations, a quartic).

Every ``(θ1, θ2, θ3)`` with ``p0 + rot(k1, θ1) p1 = rot(k2, θ2) (p2 + rot(k3, θ3) p3)``
(Elias & Wen, *IK-Geo*, 2022/2024). Written by hand from this derivation: the two
sides are the vectors ``v = p0 + rot(k1, θ1) p1`` and ``w = p2 + rot(k3, θ3) p3``, and a
rotation about ``k2`` takes ``w`` onto ``v`` exactly when they have the same component
along ``k2`` and the same length:

    k2 · rot(k1, θ1) p1 − k2 · rot(k3, θ3) p3 = k2 · (p2 − p0)
    2 p0 · rot(k1, θ1) p1 − 2 p2 · rot(k3, θ3) p3 = |p2|² + |p3|² − |p0|² − |p1|²,

two linear equations in ``(cos θ1, sin θ1, cos θ3, sin θ3)``: the quartic of
:func:`~acdm.ik.closed.subproblem6.two_circles` (at most 4 pairs). ``θ2`` then turns
``w`` onto ``v`` (subproblem 1; free, flagged ``degenerate``, when ``w`` lies on
``k2``). Scalar floats and preallocated arrays, so that numba can compile it unchanged.

>>> k1, k2, k3 = np.eye(3)
>>> p0, p1, p2, p3 = np.array([0.1, 0.2, 0.3]), k2 + k3, k1 + 0.5 * k3, k1 + k2
>>> th, n, exact, _ = sp5(p0, p1, p2, p3, k1, k2, k3)
>>> exact, n >= 1
(True, True)
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from acdm.ik.closed.subproblem6 import SOLVE_TOL, two_circles

__all__ = ["rotate", "sp5"]

Array = NDArray[np.float64]


def rotate(k: Array, theta: float, p: Array) -> Array:
    """``rot(k, θ) p`` (Rodrigues), a new ``(3,)`` array."""
    c, s = math.cos(theta), math.sin(theta)
    kp = k[0] * p[0] + k[1] * p[1] + k[2] * p[2]
    out = np.empty(3)
    out[0] = p[0] * c + (k[1] * p[2] - k[2] * p[1]) * s + k[0] * kp * (1.0 - c)
    out[1] = p[1] * c + (k[2] * p[0] - k[0] * p[2]) * s + k[1] * kp * (1.0 - c)
    out[2] = p[2] * c + (k[0] * p[1] - k[1] * p[0]) * s + k[2] * kp * (1.0 - c)
    return out


def _coefficients(h: Array, k: Array, p: Array, scale: float) -> tuple[float, float, float]:
    """``scale · h · rot(k, θ) p = a cos θ + b sin θ + c``."""
    kp = k[0] * p[0] + k[1] * p[1] + k[2] * p[2]
    hk = h[0] * k[0] + h[1] * k[1] + h[2] * k[2]
    hp = h[0] * p[0] + h[1] * p[1] + h[2] * p[2]
    b = (h[0] * (k[1] * p[2] - k[2] * p[1]) + h[1] * (k[2] * p[0] - k[0] * p[2])
         + h[2] * (k[0] * p[1] - k[1] * p[0]))
    return scale * (hp - hk * kp), scale * b, scale * hk * kp


def sp5(p0: Array, p1: Array, p2: Array, p3: Array, k1: Array, k2: Array, k3: Array,
        least_squares: bool = True, free1: float = 0.0, free2: float = 0.0
        ) -> tuple[Array, int, bool, bool]:
    """Subproblem 5 (see the module docstring).

    Args:
        p0, p1, p2, p3: ``(3,)`` vectors (length unit).
        k1, k2, k3: ``(3,)`` unit axes.
        least_squares: Without an exact solution, return the least-squares one of the
            two equations (else none).
        free1, free2: ``θ1`` where the pairs ``(θ1, θ3)`` form a family, ``θ2`` where
            ``w`` lies on ``k2`` (rad).

    Returns:
        ``(angles, n, exact, degenerate)``: ``angles[:n]`` (``(4, 3)``, rows
        ``(θ1, θ2, θ3)``, rad in ``(−π, π]``), whether they solve the equation, whether
        an angle was free.
    """
    A = np.zeros((2, 4))
    d = np.zeros(2)
    a, b, c = _coefficients(k2, k1, p1, 1.0)
    e, f, g = _coefficients(k2, k3, p3, -1.0)
    A[0, 0], A[0, 1], A[0, 2], A[0, 3] = a, b, e, f
    d[0] = (k2[0] * (p2[0] - p0[0]) + k2[1] * (p2[1] - p0[1]) + k2[2] * (p2[2] - p0[2])
            - c - g)
    a, b, c = _coefficients(p0, k1, p1, 2.0)
    e, f, g = _coefficients(p2, k3, p3, -2.0)
    A[1, 0], A[1, 1], A[1, 2], A[1, 3] = a, b, e, f
    sq = 0.0
    for i in range(3):
        sq += p2[i] * p2[i] + p3[i] * p3[i] - p0[i] * p0[i] - p1[i] * p1[i]
    d[1] = sq - c - g
    pairs, n, exact, degenerate = two_circles(A, d, least_squares, free1)
    out = np.zeros((4, 3))
    size = 0.0
    for i in range(3):
        size += abs(p0[i]) + abs(p1[i]) + abs(p2[i]) + abs(p3[i])
    for m in range(n):
        t1, t3 = pairs[m, 0], pairs[m, 1]
        v = rotate(k1, t1, p1) + p0
        w = rotate(k3, t3, p3) + p2
        # θ2 turns w onto v about k2 (subproblem 1 on the parts ⊥ k2)
        kv = k2[0] * v[0] + k2[1] * v[1] + k2[2] * v[2]
        kw = k2[0] * w[0] + k2[1] * w[1] + k2[2] * w[2]
        a0, a1, a2 = w[0] - kw * k2[0], w[1] - kw * k2[1], w[2] - kw * k2[2]
        b0, b1, b2 = v[0] - kv * k2[0], v[1] - kv * k2[1], v[2] - kv * k2[2]
        na = math.hypot(math.hypot(a0, a1), a2)  # numba: two-argument hypot only
        nb = math.hypot(math.hypot(b0, b1), b2)
        if min(na, nb) <= SOLVE_TOL * (size + 1e-300):
            t2 = free2
            degenerate = True
        else:
            cross = (k2[0] * (a1 * b2 - a2 * b1) + k2[1] * (a2 * b0 - a0 * b2)
                     + k2[2] * (a0 * b1 - a1 * b0))
            t2 = math.atan2(cross, a0 * b0 + a1 * b1 + a2 * b2)
        out[m, 0], out[m, 1], out[m, 2] = t1, t2, t3
    return out, n, exact, degenerate
