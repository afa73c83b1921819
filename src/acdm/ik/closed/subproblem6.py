"""Subproblem 6 (two-by-two rotations, a quartic) and the quartic it rests on.

Subproblem 6 (Elias & Wen, *IK-Geo*, 2022/2024): every ``(θ1, θ2)`` with

    h1 · rot(k1, θ1) p1 + h2 · rot(k2, θ2) p2 = d1
    h3 · rot(k3, θ1) p3 + h4 · rot(k4, θ2) p4 = d2.

Each term is ``a cos θ + b sin θ + c`` (Rodrigues), so the pair is two linear
equations ``A [cos θ1, sin θ1, cos θ2, sin θ2] = d`` on two unit circles
(:func:`two_circles`, shared with subproblem 5). Written by hand from that derivation
(no maintained Python library offers it; the numbers are kept in scalar floats and
preallocated arrays so that numba can compile these functions unchanged):

1. eliminate the angle whose ``2 × 2`` block is better conditioned: with
   ``D = det A2`` and ``adj`` its adjugate, ``D x2 = adj (d − A1 x1)``, and
   ``|x2| = 1`` is ``f(θ1) = |adj (d − A1 x1)|² − D² = 0``, a trigonometric polynomial
   of degree 2 (at most 4 roots);
2. ``f`` in ``t = tan(ψ / 2)``, ``θ1 = φ + ψ``, with ``φ`` turned so that the leading
   coefficient ``f(φ + π)`` is the largest sampled ``|f|``: a real quartic, solved in
   closed form (Ferrari, complex arithmetic), its real roots polished by Newton;
3. ``θ2`` from ``x2``, then both angles polished by Newton on the two equations.

Both blocks singular (rank ≤ 1 each; :mod:`acdm.ik.closed.subproblem6_degenerate`): the
equations split into one equation per
angle (subproblem 4 twice, up to 4 pairs), or, when they are one equation, a family
of pairs (``degenerate``; ``θ1`` takes the given free angle). No exact pair: the
least-squares pair (the smallest ``|A x − d|``: Levenberg–Marquardt from the best
point of each row and column of a 24 × 24 grid),
flagged inexact, unless ``least_squares`` is False (then none). Nothing returns NaN.

>>> z, x, y = np.array([0.0, 0, 1]), np.array([1.0, 0, 0]), np.array([0.0, 1, 0])
>>> H, K, P = np.array([x, x, y, y]), np.array([z, z, z, z]), np.array([x, y, x, y])
>>> th, n, exact, _ = sp6(H, K, P, np.cos(0.3) - np.sin(0.5), np.sin(0.3) + np.cos(0.5))
>>> exact, any(np.allclose(th[i], [0.3, 0.5]) for i in range(n))
(True, True)
"""

from __future__ import annotations

import cmath
import math

import numpy as np
from numpy.typing import NDArray

from acdm.ik.closed.subproblem6_degenerate import least_squares_pair, newton, residual, split

__all__ = ["QUARTIC_IMAG_TOL", "SOLVE_TOL", "quartic_real_roots", "sp6", "trig_coefficients",
           "two_circles"]

Array = NDArray[np.float64]

SOLVE_TOL = 1e-9
"""A pair solves the equations when ``|A x − d|`` is at most this × ``(|A| + |d|)``."""

QUARTIC_IMAG_TOL = 1e-6
"""A quartic root counts as real (and is then polished) when its imaginary part is at
most this × ``(1 + |root|)``: a double (tangent) root splits into a complex pair of
about the square root of the rounding."""

RANK_TOL = 1e-9
"""A ``2 × 2`` block is singular when ``|det| ≤ RANK_TOL × |block|²`` (Frobenius)."""


def _cubic_largest(a: float, b: float, c: float) -> complex:
    """The root of largest modulus of ``m³ + a m² + b m + c`` (Cardano, complex)."""
    p = b - a * a / 3.0
    q = 2.0 * a * a * a / 27.0 - a * b / 3.0 + c
    disc = cmath.sqrt(q * q / 4.0 + p * p * p / 27.0)
    u3 = -q / 2.0 + disc
    if abs(u3) < abs(-q / 2.0 - disc):
        u3 = -q / 2.0 - disc
    best = complex(0.0)
    if abs(u3) == 0.0:  # p = q = 0: a triple root
        return complex(-a / 3.0)
    u = cmath.exp(cmath.log(u3) / 3.0)
    w = complex(-0.5, math.sqrt(3.0) / 2.0)
    for _ in range(3):
        z = u - p / (3.0 * u)
        m = z - a / 3.0
        if abs(m) > abs(best):
            best = m
        u = u * w
    return best


def _polish(c: Array, t: float) -> float:
    """Newton steps on ``c[0] t⁴ + … + c[4]`` from ``t``, each kept only when it lowers
    ``|f|`` (near a double root that rounding made a complex pair, plain Newton on the
    real line would jump away from the pair's real part)."""
    f = (((c[0] * t + c[1]) * t + c[2]) * t + c[3]) * t + c[4]
    for _ in range(6):
        g = ((4.0 * c[0] * t + 3.0 * c[1]) * t + 2.0 * c[2]) * t + c[3]
        if g == 0.0:
            break
        nxt = t - f / g
        fn = (((c[0] * nxt + c[1]) * nxt + c[2]) * nxt + c[3]) * nxt + c[4]
        if not abs(fn) < abs(f):
            break
        t, f = nxt, fn
    return t


def quartic_real_roots(c: Array, out: Array) -> int:
    """The real roots of ``c[0] t⁴ + c[1] t³ + c[2] t² + c[3] t + c[4]`` (``c[0] ≠ 0``),
    written into ``out[:n]`` (``(4,)``); returns ``n``. Ferrari's method in complex
    arithmetic; roots whose imaginary part is within :data:`QUARTIC_IMAG_TOL` are kept
    as real and polished by Newton.

    >>> out = np.zeros(4)
    >>> n = quartic_real_roots(np.array([1.0, 0, -5, 0, 4]), out)  # (t² − 1)(t² − 4)
    >>> sorted(np.round(out[:n], 12).tolist())
    [-2.0, -1.0, 1.0, 2.0]
    """
    b, cc, d, e = c[1] / c[0], c[2] / c[0], c[3] / c[0], c[4] / c[0]
    p = cc - 3.0 * b * b / 8.0
    q = d - b * cc / 2.0 + b * b * b / 8.0
    r = e - b * d / 4.0 + b * b * cc / 16.0 - 3.0 * b * b * b * b / 256.0
    ys = np.zeros(4, dtype=np.complex128)
    size = 1.0 + abs(p) + math.sqrt(abs(r))
    if abs(q) <= 1e-14 * size * math.sqrt(size):  # biquadratic: y² = (−p ± √(p² − 4r)) / 2
        s = cmath.sqrt(p * p - 4.0 * r)
        y1, y2 = cmath.sqrt((-p + s) / 2.0), cmath.sqrt((-p - s) / 2.0)
        ys[0], ys[1], ys[2], ys[3] = y1, -y1, y2, -y2
    else:
        m = _cubic_largest(p, p * p / 4.0 - r, -q * q / 8.0)
        s = cmath.sqrt(2.0 * m)
        for sign in (1.0, -1.0):  # y² ∓ s y + (p/2 + m ± q/(2s)) = 0
            B = -sign * s
            C = p / 2.0 + m + sign * q / (2.0 * s)
            root = cmath.sqrt(B * B - 4.0 * C)
            i = 0 if sign > 0 else 2
            ys[i], ys[i + 1] = (-B + root) / 2.0, (-B - root) / 2.0
    n = 0
    for y in ys:
        if abs(y.imag) <= QUARTIC_IMAG_TOL * (1.0 + abs(y)):
            out[n] = _polish(c, y.real - b / 4.0)
            n += 1
    return n


def _trig_eval(a: Array, theta: float) -> float:
    return float(a[0] + a[1] * math.cos(theta) + a[2] * math.sin(theta)
                 + a[3] * math.cos(2.0 * theta) + a[4] * math.sin(2.0 * theta))


def trig_roots(a: Array, out: Array) -> int:
    """Every root in ``(−π, π]`` of ``a0 + a1 cos θ + a2 sin θ + a3 cos 2θ + a4 sin 2θ``
    (not all of ``a1 … a4`` zero) into ``out[:n]``; returns ``n ≤ 4``."""
    best, phi = -1.0, 0.0
    for j in range(8):  # the largest |f| goes to t = ∞, where the quartic loses a degree
        theta = -math.pi + j * math.pi / 4.0
        v = abs(_trig_eval(a, theta))
        if v > best:
            best, phi = v, theta - math.pi
    c1, s1, c2, s2 = math.cos(phi), math.sin(phi), math.cos(2 * phi), math.sin(2 * phi)
    a0 = a[0]
    a1 = a[1] * c1 + a[2] * s1
    b1 = a[2] * c1 - a[1] * s1
    a2 = a[3] * c2 + a[4] * s2
    b2 = a[4] * c2 - a[3] * s2
    coeffs = np.array([a0 - a1 + a2, 2 * b1 - 4 * b2, 2 * a0 - 6 * a2, 2 * b1 + 4 * b2,
                       a0 + a1 + a2])
    ts = np.zeros(4)
    n = quartic_real_roots(coeffs, ts)
    for i in range(n):
        theta = phi + 2.0 * math.atan(ts[i])
        out[i] = math.atan2(math.sin(theta), math.cos(theta))
    return n


def trig_coefficients(A: Array, d: Array, swap: bool) -> tuple[Array, float]:
    """``f(θ) = |adj B (d − C x(θ))|² − det(B)²`` as ``(a0, a1, b1, a2, b2)`` and
    ``det B``, where ``C, B`` are ``A``'s blocks of the kept and the eliminated angle
    (``swap``: the second angle is kept)."""
    i, j = (2, 0) if swap else (0, 2)  # columns of the kept (C) and eliminated (B) angle
    c11, c12, c21, c22 = A[0, i], A[0, i + 1], A[1, i], A[1, i + 1]
    b11, b12, b21, b22 = A[0, j], A[0, j + 1], A[1, j], A[1, j + 1]
    D = b11 * b22 - b12 * b21
    # M = adj(B) C, e = adj(B) d
    m11 = b22 * c11 - b12 * c21
    m12 = b22 * c12 - b12 * c22
    m21 = -b21 * c11 + b11 * c21
    m22 = -b21 * c12 + b11 * c22
    e1 = b22 * d[0] - b12 * d[1]
    e2 = -b21 * d[0] + b11 * d[1]
    q11 = m11 * m11 + m21 * m21
    q12 = m11 * m12 + m21 * m22
    q22 = m12 * m12 + m22 * m22
    g1 = m11 * e1 + m21 * e2
    g2 = m12 * e1 + m22 * e2
    a = np.array([(q11 + q22) / 2 + e1 * e1 + e2 * e2 - D * D, -2 * g1, -2 * g2,
                  (q11 - q22) / 2, q12])
    return a, D


def two_circles(A: Array, d: Array, least_squares: bool = True, free: float = 0.0
                ) -> tuple[Array, int, bool, bool]:
    """Every ``(θ1, θ2)`` with ``A [cos θ1, sin θ1, cos θ2, sin θ2] = d``.

    Args:
        A: ``(2, 4)`` coefficients.
        d: ``(2,)`` right-hand side.
        least_squares: Without an exact pair, return the least-squares one (else none).
        free: ``θ1`` where the pairs form a family.

    Returns:
        ``(pairs, n, exact, degenerate)``: ``pairs[:n]`` (``(4, 2)``, rad, in ``(−π, π]``),
        whether they solve the equations (else the least-squares pair), whether the
        equations leave a family of pairs.
    """
    pairs = np.zeros((4, 2))
    scale = float(np.sum(np.abs(A)) + abs(d[0]) + abs(d[1]))
    if scale == 0.0:
        return pairs, 1, True, True
    tol = SOLVE_TOL * scale
    n1 = A[0, 0] ** 2 + A[0, 1] ** 2 + A[1, 0] ** 2 + A[1, 1] ** 2
    n2 = A[0, 2] ** 2 + A[0, 3] ** 2 + A[1, 2] ** 2 + A[1, 3] ** 2
    r1 = abs(A[0, 0] * A[1, 1] - A[0, 1] * A[1, 0]) / max(n1, 1e-300)
    r2 = abs(A[0, 2] * A[1, 3] - A[0, 3] * A[1, 2]) / max(n2, 1e-300)
    degenerate = False
    cand = np.zeros((4, 2))
    if max(r1, r2) <= RANK_TOL:
        n, degenerate = split(A, d, free, cand)
    else:
        swap = r1 > r2  # keep the angle whose block is worse; eliminate the better one
        a, D = trig_coefficients(A, d, swap)
        thetas = np.zeros(4)
        if abs(a[1]) + abs(a[2]) + abs(a[3]) + abs(a[4]) <= 1e-14 * (abs(a[0]) + D * D):
            thetas[0], n, degenerate = free, 1, True  # f constant: a family, or none
        else:
            n = trig_roots(a, thetas)
        i, j = (2, 0) if swap else (0, 2)
        for m in range(n):
            c, s = math.cos(thetas[m]), math.sin(thetas[m])
            r0 = d[0] - A[0, i] * c - A[0, i + 1] * s
            r1_ = d[1] - A[1, i] * c - A[1, i + 1] * s
            x = A[1, j + 1] * r0 - A[0, j + 1] * r1_
            y = -A[1, j] * r0 + A[0, j] * r1_
            if D < 0:
                x, y = -x, -y
            other = math.atan2(y, x)
            if swap:
                cand[m, 0], cand[m, 1] = other, thetas[m]
            else:
                cand[m, 0], cand[m, 1] = thetas[m], other
    count = 0
    for m in range(n):
        t1, t2 = cand[m, 0], cand[m, 1]
        if not degenerate:
            t1, t2 = newton(A, d, t1, t2, 6, 0.0)
        e1, e2 = residual(A, d, t1, t2)
        if abs(e1) + abs(e2) > tol:
            continue
        duplicate = False
        for k in range(count):
            g1 = abs(math.atan2(math.sin(t1 - pairs[k, 0]), math.cos(t1 - pairs[k, 0])))
            g2 = abs(math.atan2(math.sin(t2 - pairs[k, 1]), math.cos(t2 - pairs[k, 1])))
            if g1 + g2 < 1e-7:
                duplicate = True
        if not duplicate:
            pairs[count, 0], pairs[count, 1] = t1, t2
            count += 1
    if count > 0 or not least_squares:
        return pairs, count, count > 0, degenerate
    return least_squares_pair(A, d, pairs), 1, False, degenerate


def _row(h: Array, k: Array, p: Array) -> tuple[float, float, float]:
    """``h · rot(k, θ) p = a cos θ + b sin θ + c``: ``(a, b, c)``."""
    kp = k[0] * p[0] + k[1] * p[1] + k[2] * p[2]
    hk = h[0] * k[0] + h[1] * k[1] + h[2] * k[2]
    hp = h[0] * p[0] + h[1] * p[1] + h[2] * p[2]
    kxp0 = k[1] * p[2] - k[2] * p[1]
    kxp1 = k[2] * p[0] - k[0] * p[2]
    kxp2 = k[0] * p[1] - k[1] * p[0]
    return hp - hk * kp, h[0] * kxp0 + h[1] * kxp1 + h[2] * kxp2, hk * kp


def sp6(H: Array, K: Array, P: Array, d1: float, d2: float, least_squares: bool = True,
        free: float = 0.0) -> tuple[Array, int, bool, bool]:
    """Subproblem 6: every ``(θ1, θ2)`` with ``h1 · rot(k1, θ1) p1 + h2 · rot(k2, θ2) p2
    = d1`` and ``h3 · rot(k3, θ1) p3 + h4 · rot(k4, θ2) p4 = d2``.

    Args:
        H, K, P: ``(4, 3)`` the vectors ``h_i``, unit axes ``k_i`` and ``p_i``.
        d1, d2: Right-hand sides.
        least_squares, free: As :func:`two_circles`.

    Returns:
        As :func:`two_circles`: up to 4 pairs.
    """
    A = np.zeros((2, 4))
    d = np.zeros(2)
    for row in range(2):
        a, b, c = _row(H[2 * row], K[2 * row], P[2 * row])
        e, f, g = _row(H[2 * row + 1], K[2 * row + 1], P[2 * row + 1])
        A[row, 0], A[row, 1], A[row, 2], A[row, 3] = a, b, e, f
        d[row] = (d1 if row == 0 else d2) - c - g
    return two_circles(A, d, least_squares, free)
