"""Paden–Kahan subproblems 1–4, the building blocks of closed-form IK.

Written here by hand: no maintained Python library offers them as functions over
arrays (ik_geo ships only whole-robot solvers, and its Rust/C++ subproblems are not
exposed). The formulas follow Paden (1986) and Elias & Wen, *IK-Geo* (2022/2024):
every subproblem reduces to one equation ``A cos θ + B sin θ = c``.

Vectors are ``(3,)`` float64 arrays, relative to a point on the rotation axis (the
caller subtracts it); ``k`` is a unit axis; angles are rad, in ``(−π, π]``. Each
function returns :class:`Angles`: the solutions, whether they satisfy the equation
(``exact``; else the least-squares angle), and whether the angle is free (the
equation holds for every θ: ``degenerate``, the given ``free`` angle is returned).
Nothing here returns NaN or inf for finite input.

>>> k = np.array([0.0, 0.0, 1.0])
>>> sp1(np.array([1.0, 0.0, 0.5]), np.array([0.0, 1.0, 0.5]), k).values
(1.5707963267948966,)
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from acdm.ik.closed.screws import cross, norm, rotation

__all__ = ["REL_TOL", "Angles", "Pair", "sp1", "sp2", "sp3", "sp4"]

Array = NDArray[np.float64]

REL_TOL = 1e-9
"""An equation counts as solvable when it is off by at most this, relative to the
size of its terms (rounding of the inputs makes a tangent case miss by ~1e-16)."""


@dataclass(frozen=True, slots=True)
class Angles:
    """Solutions of a one-angle subproblem.

    Attributes:
        values: One or two angles (rad).
        exact: The angles satisfy the equation (else: the least-squares angle).
        degenerate: Every angle satisfies it; ``values`` is the ``free`` angle given.
    """

    values: tuple[float, ...]
    exact: bool
    degenerate: bool = False


@dataclass(frozen=True, slots=True)
class Pair:
    """Solutions of subproblem 2: pairs ``(θ1, θ2)``.

    Attributes:
        values: One or two pairs (rad).
        exact: The pairs satisfy the equation (else least squares).
        degenerate: A whole family of pairs does (parallel axes, or a vector on an
            axis); one member is returned, with the given ``free`` angle.
    """

    values: tuple[tuple[float, float], ...]
    exact: bool
    degenerate: bool = False


def _wrap(theta: float) -> float:
    return math.atan2(math.sin(theta), math.cos(theta))


def sp4(h: Array, p: Array, k: Array, d: float, free: float = 0.0,
        size: float = 0.0) -> Angles:
    """Subproblem 4: every θ with ``h · rot(k, θ) p = d``.

    ``h · rot(k, θ) p = A cos θ + B sin θ + C``; at most two solutions. Without one,
    the θ nearest to it (least squares of the residual). ``size``: the magnitude of
    the terms ``d`` was computed from (its rounding is tolerated).

    >>> k = np.array([0.0, 0.0, 1.0])
    >>> x = np.array([1.0, 0.0, 0.0])
    >>> sorted(round(t, 12) for t in sp4(x, x, k, 0.0).values)
    [-1.570796326795, 1.570796326795]
    """
    kp = float(k @ p)
    perp = p - kp * k
    A = float(h @ perp)
    B = float(h @ cross(k, p))
    C = float(h @ k) * kp
    rho = math.hypot(A, B)
    rhs = d - C
    scale = REL_TOL * (float(norm(h)) * float(norm(p)) + abs(d) + size)
    if rho + abs(rhs) <= scale:  # every θ solves it within the tolerance
        return Angles((_wrap(free),), True, True)
    if rho == 0.0:  # h · rot p does not depend on θ, and misses d
        return Angles((_wrap(free),), False, True)
    phi = math.atan2(B, A)
    ratio = rhs / rho
    if abs(ratio) < 1.0:
        delta = math.acos(ratio)
        return Angles((_wrap(phi + delta), _wrap(phi - delta)), True)
    near = abs(rhs) - rho <= scale  # a tangent, missed by rounding
    return Angles((_wrap(phi if ratio > 0 else phi + math.pi),), near)


def sp1(p1: Array, p2: Array, k: Array, free: float = 0.0) -> Angles:
    """Subproblem 1: θ with ``rot(k, θ) p1 = p2``.

    One solution; least squares (the θ that minimises ``|rot(k, θ) p1 − p2|``) when
    the two differ in length or in their component along ``k``.

    >>> k = np.array([1.0, 0.0, 0.0])
    >>> round(sp1(np.array([0.0, 1.0, 0.0]), np.array([0.0, 0.0, 2.0]), k).values[0], 12)
    1.570796326795
    >>> sp1(np.array([0.0, 1.0, 0.0]), np.array([0.0, 0.0, 2.0]), k).exact
    False
    """
    a = p1 - float(k @ p1) * k
    b = p2 - float(k @ p2) * k
    na, nb = float(norm(a)), float(norm(b))
    scale = REL_TOL * max(float(norm(p1)), float(norm(p2)), 1e-300)
    ok = abs(na - nb) <= scale and abs(float(k @ p1) - float(k @ p2)) <= scale
    if na <= scale or nb <= scale:
        return Angles((_wrap(free),), ok, True)
    theta = math.atan2(float(k @ cross(a, b)), float(a @ b))
    return Angles((theta,), ok)


def sp3(p1: Array, p2: Array, k: Array, d: float, free: float = 0.0) -> Angles:
    """Subproblem 3: every θ with ``|rot(k, θ) p1 − p2| = d`` (``d ≥ 0``).

    It is subproblem 4 with ``h = p2``: ``p2 · rot(k, θ) p1 = (|p1|² + |p2|² − d²) / 2``.
    So it is *degenerate* when every θ solves that equation of squared distances to
    :data:`REL_TOL`; with ``p1`` or ``p2`` within about ``sqrt(REL_TOL)`` of the axis,
    the distance itself is then only known to about ``sqrt(REL_TOL · |p|²)``.

    >>> k = np.array([0.0, 0.0, 1.0])
    >>> [round(t, 12) for t in sp3(np.array([1.0, 0, 0]), np.array([2.0, 0, 0]), k, 1.0).values]
    [0.0]
    """
    a, b = float(p1 @ p1), float(p2 @ p2)
    return sp4(p2, p1, k, 0.5 * (a + b - d * d), free, 0.5 * (a + b + d * d))


def sp2(p1: Array, p2: Array, k1: Array, k2: Array, free: float = 0.0) -> Pair:
    """Subproblem 2: every ``(θ1, θ2)`` with ``rot(k1, θ1) p1 = rot(k2, θ2) p2``.

    ``rot(k2, θ2) p2`` keeps its component along ``k2``, so θ1 solves subproblem 4
    ``k2 · rot(k1, θ1) p1 = k2 · p2``; θ2 then solves subproblem 1. At most two
    pairs; degenerate (``free`` used for θ1) when ``k1 ∥ k2`` or ``p1`` lies on ``k1``.

    >>> k1, k2 = np.array([0.0, 0.0, 1.0]), np.array([1.0, 0.0, 0.0])
    >>> p1, p2 = np.array([1.0, 0.0, 0.0]), np.array([0.0, 0.0, 1.0])
    >>> r = sp2(p1, p2, k1, k2)
    >>> all(np.allclose(rotation(k1, a) @ p1, rotation(k2, b) @ p2) for a, b in r.values)
    True
    """
    first = sp4(k2, p1, k1, float(k2 @ p2), free)
    pairs = []
    exact, degenerate = first.exact, first.degenerate
    for t1 in first.values:
        second = sp1(p2, rotation(k1, t1) @ p1, k2, free)
        pairs.append((t1, second.values[0]))
        exact = exact and second.exact
        degenerate = degenerate or second.degenerate
    return Pair(tuple(pairs), exact, degenerate)
