"""The degenerate cases of subproblem 6 (:mod:`acdm.ik.closed.subproblem6`) and the
Gauss–Newton steps shared with its regular case, on ``A [cos θ1, sin θ1, cos θ2, sin θ2]
= d``: both ``2 × 2`` blocks of rank ≤ 1 (one equation per angle, or a family of
pairs), and the least-squares pair when no pair solves the equations. Scalar floats
and preallocated arrays, so that numba compiles these unchanged
(:mod:`acdm.ik.kernels.quartic_kernel`).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

__all__ = ["STATIONARY_STEPS", "cost_step", "least_squares_pair", "newton", "residual",
           "split"]

Array = NDArray[np.float64]

STATIONARY_STEPS = 8
"""Newton steps on the gradient at most, polishing the least-squares pair
(:func:`_stationary`)."""


def residual(A: Array, d: Array, t1: float, t2: float) -> tuple[float, float]:
    c1, s1, c2, s2 = math.cos(t1), math.sin(t1), math.cos(t2), math.sin(t2)
    return (A[0, 0] * c1 + A[0, 1] * s1 + A[0, 2] * c2 + A[0, 3] * s2 - d[0],
            A[1, 0] * c1 + A[1, 1] * s1 + A[1, 2] * c2 + A[1, 3] * s2 - d[1])


def newton(A: Array, d: Array, t1: float, t2: float, steps: int, damping: float
            ) -> tuple[float, float]:
    """Gauss–Newton (Levenberg-damped when ``damping > 0``) on ``A x(θ) = d``."""
    a00, a01, a02, a03 = float(A[0, 0]), float(A[0, 1]), float(A[0, 2]), float(A[0, 3])
    a10, a11, a12, a13 = float(A[1, 0]), float(A[1, 1]), float(A[1, 2]), float(A[1, 3])
    d0, d1_ = float(d[0]), float(d[1])
    for _ in range(steps):
        c1, s1, c2, s2 = math.cos(t1), math.sin(t1), math.cos(t2), math.sin(t2)
        r1 = a00 * c1 + a01 * s1 + a02 * c2 + a03 * s2 - d0
        r2 = a10 * c1 + a11 * s1 + a12 * c2 + a13 * s2 - d1_
        j11 = -a00 * s1 + a01 * c1
        j12 = -a02 * s2 + a03 * c2
        j21 = -a10 * s1 + a11 * c1
        j22 = -a12 * s2 + a13 * c2
        # (JᵀJ + λ I) δ = −Jᵀ r
        n11 = j11 * j11 + j21 * j21 + damping
        n12 = j11 * j12 + j21 * j22
        n22 = j12 * j12 + j22 * j22 + damping
        g1 = j11 * r1 + j21 * r2
        g2 = j12 * r1 + j22 * r2
        det = n11 * n22 - n12 * n12
        if not det > 1e-300 or not math.isfinite(det):
            break
        e1 = -(n22 * g1 - n12 * g2) / det
        e2 = -(-n12 * g1 + n11 * g2) / det
        if not (math.isfinite(e1) and math.isfinite(e2)):
            break
        t1, t2 = t1 + e1, t2 + e2
        if abs(e1) + abs(e2) < 1e-15:
            break
    return math.atan2(math.sin(t1), math.cos(t1)), math.atan2(math.sin(t2), math.cos(t2))


def cost_step(A: Array, d: Array, t1: float, t2: float, damping: float
              ) -> tuple[float, float]:
    """One damped Newton step on the cost ``|A x(θ) − d|² / 2`` with its exact Hessian
    ``JᵀJ + Σ rᵢ ∇²rᵢ`` (``∇²rᵢ`` is diagonal: ``−(a cos θ + b sin θ)`` per angle).
    Gauss–Newton's ``JᵀJ`` alone vanishes where a residual that stays large is flattest
    (both angles at a crest of their cosines), and there it crawls; the full Hessian
    converges quadratically to the minimum. ``damping`` is added to the diagonal; a step
    of a Hessian that is not positive definite is not taken (the angles come back)."""
    c1, s1, c2, s2 = math.cos(t1), math.sin(t1), math.cos(t2), math.sin(t2)
    r1 = A[0, 0] * c1 + A[0, 1] * s1 + A[0, 2] * c2 + A[0, 3] * s2 - d[0]
    r2 = A[1, 0] * c1 + A[1, 1] * s1 + A[1, 2] * c2 + A[1, 3] * s2 - d[1]
    j11, j12 = -A[0, 0] * s1 + A[0, 1] * c1, -A[0, 2] * s2 + A[0, 3] * c2
    j21, j22 = -A[1, 0] * s1 + A[1, 1] * c1, -A[1, 2] * s2 + A[1, 3] * c2
    h11 = (j11 * j11 + j21 * j21 - r1 * (A[0, 0] * c1 + A[0, 1] * s1)
           - r2 * (A[1, 0] * c1 + A[1, 1] * s1) + damping)
    h22 = (j12 * j12 + j22 * j22 - r1 * (A[0, 2] * c2 + A[0, 3] * s2)
           - r2 * (A[1, 2] * c2 + A[1, 3] * s2) + damping)
    h12 = j11 * j12 + j21 * j22
    g1, g2 = j11 * r1 + j21 * r2, j12 * r1 + j22 * r2
    det = h11 * h22 - h12 * h12
    if not (h11 > 0.0 and det > 1e-300 and math.isfinite(det)):
        return t1, t2
    e1 = -(h22 * g1 - h12 * g2) / det
    e2 = -(-h12 * g1 + h11 * g2) / det
    if not (math.isfinite(e1) and math.isfinite(e2)):
        return t1, t2
    return t1 + e1, t2 + e2


def _one_angle(a: float, b: float, v: float, out: Array) -> int:
    """Every θ with ``a cos θ + b sin θ = v`` into ``out`` (the nearest θ when none)."""
    rho = math.hypot(a, b)
    phi = math.atan2(b, a)
    if rho == 0.0:
        out[0] = 0.0
        return 1
    ratio = v / rho
    if abs(ratio) < 1.0:
        delta = math.acos(ratio)
        out[0], out[1] = phi + delta, phi - delta
        return 2
    out[0] = phi if ratio > 0 else phi + math.pi
    return 1


def split(A: Array, d: Array, free: float, pairs: Array) -> tuple[int, bool]:
    """Both blocks of rank ≤ 1: ``u1 (v1 · x1) + u2 (v2 · x2) = d``. Returns the number
    of pairs written and whether the equations leave a family (degenerate)."""
    u = np.zeros((2, 2))
    v = np.zeros((2, 2))
    for side in range(2):
        c = 2 * side
        col0, col1 = math.hypot(A[0, c], A[1, c]), math.hypot(A[0, c + 1], A[1, c + 1])
        k = c if col0 >= col1 else c + 1
        size = max(col0, col1)
        if size > 0.0:
            u[side, 0], u[side, 1] = A[0, k] / size, A[1, k] / size
            v[side, 0] = u[side, 0] * A[0, c] + u[side, 1] * A[1, c]
            v[side, 1] = u[side, 0] * A[0, c + 1] + u[side, 1] * A[1, c + 1]
    det = u[0, 0] * u[1, 1] - u[0, 1] * u[1, 0]
    t1s, t2s = np.zeros(2), np.zeros(2)
    if abs(det) > 1e-6:  # independent directions: one equation per angle
        alpha = (d[0] * u[1, 1] - d[1] * u[1, 0]) / det
        beta = (u[0, 0] * d[1] - u[0, 1] * d[0]) / det
        n1 = _one_angle(v[0, 0], v[0, 1], alpha, t1s)
        n2 = _one_angle(v[1, 0], v[1, 1], beta, t2s)
        n = 0
        for i in range(n1):
            for j in range(n2):
                pairs[n, 0], pairs[n, 1] = t1s[i], t2s[j]
                n += 1
        return n, False
    # one direction u: (v1 · x1) + (v2 · x2) (u1 · u2) = u1 · d, θ1 free
    w = u[0] if abs(u[0, 0]) + abs(u[0, 1]) > 0 else u[1]
    s = w[0] * u[1, 0] + w[1] * u[1, 1]
    rhs = w[0] * d[0] + w[1] * d[1] - (v[0, 0] * math.cos(free) + v[0, 1] * math.sin(free))
    n2 = _one_angle(s * v[1, 0], s * v[1, 1], rhs, t2s)
    for j in range(n2):
        pairs[j, 0], pairs[j, 1] = free, t2s[j]
    return n2, True


def least_squares_pair(A: Array, d: Array, pairs: Array) -> Array:
    """The pair of smallest ``|A x − d|``: Levenberg–Marquardt (each step kept only when
    it lowers the residual) from the best point of each row and of each column of a
    24 × 24 grid (so that an angle the residual hardly depends on does not hide the
    other's minima), the best end."""
    cost = np.zeros((24, 24))
    for i in range(24):
        t1 = -math.pi + (i + 0.5) * math.pi / 12.0
        for j in range(24):
            t2 = -math.pi + (j + 0.5) * math.pi / 12.0
            e1, e2 = residual(A, d, t1, t2)
            cost[i, j] = e1 * e1 + e2 * e2
    best, b1, b2 = math.inf, 0.0, 0.0
    for start in range(48):
        if start < 24:
            i, j = start, int(np.argmin(cost[start]))
        else:
            i, j = int(np.argmin(cost[:, start - 24])), start - 24
        c = cost[i, j]
        s1 = -math.pi + (i + 0.5) * math.pi / 12.0
        s2 = -math.pi + (j + 0.5) * math.pi / 12.0
        lam = 1e-3 * float(np.sum(A * A)) + 1e-300
        for _ in range(60):
            n1, n2 = newton(A, d, s1, s2, 1, lam)
            e1, e2 = residual(A, d, n1, n2)
            if e1 * e1 + e2 * e2 < c:
                c, s1, s2 = e1 * e1 + e2 * e2, n1, n2
                lam *= 0.3
            else:
                lam *= 10.0
        if c < best:
            best, b1, b2 = c, s1, s2
    # the best end polished by Newton on the cost itself (see cost_step)
    c, lam = best, 0.0
    for _ in range(30):
        n1, n2 = cost_step(A, d, b1, b2, lam)
        e1, e2 = residual(A, d, n1, n2)
        if e1 * e1 + e2 * e2 < c:
            c, b1, b2 = e1 * e1 + e2 * e2, n1, n2
            lam *= 0.3
        else:
            lam = max(10.0 * lam, 1e-12 * float(np.sum(A * A)) + 1e-300)
            if lam > 1e12:
                break
    # then Newton on the gradient (cost_step undamped), each step kept while the
    # gradient shrinks. Why: once the angles are within about √ε of the minimum, a
    # step that lowers the cost cannot be told from one that does not (the cost is
    # flat to second order: 1e-8 rad moves it by 1e-16 of itself), so the loop above
    # stops anywhere in a band about 1e-8 rad wide, and two evaluations that differ by
    # one rounding (numba's libm and CPython's) stop at different places in it. The
    # gradient vanishes linearly there, and Newton on it converges to the minimum
    # itself, the same from anywhere in the band. (Written out here rather than as a
    # helper: acdm.ik.kernels.quartic_kernel compiles this function's own code.)
    g, p1, p2 = math.inf, b1, b2
    for step in range(STATIONARY_STEPS + 1):
        c1, s1, c2, s2 = math.cos(b1), math.sin(b1), math.cos(b2), math.sin(b2)
        e1, e2 = residual(A, d, b1, b2)
        g1 = (-A[0, 0] * s1 + A[0, 1] * c1) * e1 + (-A[1, 0] * s1 + A[1, 1] * c1) * e2
        g2 = (-A[0, 2] * s2 + A[0, 3] * c2) * e1 + (-A[1, 2] * s2 + A[1, 3] * c2) * e2
        size = abs(g1) + abs(g2)
        if not size < g:  # the last step did not shrink the gradient: undone
            b1, b2 = p1, p2
            break
        g = size
        if size == 0.0 or step == STATIONARY_STEPS:
            break
        n1, n2 = cost_step(A, d, b1, b2, 0.0)
        if abs(n1 - b1) + abs(n2 - b2) > 1e-4:  # not near a minimum: the point kept
            break
        p1, p2, b1, b2 = b1, b2, n1, n2
    pairs[0, 0] = math.atan2(math.sin(b1), math.cos(b1))
    pairs[0, 1] = math.atan2(math.sin(b2), math.cos(b2))
    return pairs
