"""Paden–Kahan subproblems 1–4 and the wrist, compiled: a transcription of
:mod:`acdm.ik.closed.subproblems` and :mod:`acdm.ik.closed.wrist` (the same equations,
branches and tolerances, the same order of solutions) on 3-vectors carried as tuples
of floats, so that nothing is allocated. Cosines and sines are those of
:mod:`acdm.kinematics.kernels.trig` (libm's to 1 ulp), and an angle is brought into
``(−π, π]`` by whole turns: values agree with the numpy path to rounding.

Every subproblem takes ``rel``, the relative tolerance
:data:`acdm.ik.closed.subproblems.REL_TOL` (passed in, not frozen into the compiled
code). Results are plain tuples: a one-angle subproblem gives ``(count, θ0, θ1, exact,
degenerate)``; subproblem 1 ``(θ, exact, degenerate)``; subproblem 2 ``(count, a0, b0,
a1, b1, exact, degenerate)``. Rotations are tuples of three rows.
"""

from __future__ import annotations

import math
from typing import Any

from acdm.ik.kernels.linked import jit_helper
from acdm.kinematics.kernels.trig import cos_sin

__all__ = ["add", "cross", "dot", "matmul", "matvec", "meeting_point", "norm",
           "perpendicular", "rotation", "scale", "sp1", "sp2", "sp3", "sp4", "sub",
           "transpose", "wrap"]

V = Any  # a 3-tuple of floats (numba's UniTuple)
R = Any  # a 3-tuple of rows


@jit_helper
def dot(a: V, b: V) -> float:
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]  # type: ignore[no-any-return]


@jit_helper
def cross(a: V, b: V) -> V:
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


@jit_helper
def add(a: V, b: V) -> V:
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


@jit_helper
def sub(a: V, b: V) -> V:
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


@jit_helper
def scale(a: V, s: float) -> V:
    return (a[0] * s, a[1] * s, a[2] * s)


@jit_helper
def norm(a: V) -> float:
    """Euclidean length (``sqrt`` of the squares: libm's ``hypot`` costs about 20 ns a
    call, most of a subproblem's time; the kernels' lengths are far from overflow,
    :data:`acdm.exact.MAX_INPUT`)."""
    return math.sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2])


@jit_helper
def matvec(M: R, v: V) -> V:
    return (dot(M[0], v), dot(M[1], v), dot(M[2], v))


@jit_helper
def transpose(M: R) -> R:
    return ((M[0][0], M[1][0], M[2][0]), (M[0][1], M[1][1], M[2][1]),
            (M[0][2], M[1][2], M[2][2]))


@jit_helper
def matmul(A: R, B: R) -> R:
    Bt = transpose(B)
    return (matvec(Bt, A[0]), matvec(Bt, A[1]), matvec(Bt, A[2]))


@jit_helper
def rotation(k: V, theta: float) -> R:
    """Rodrigues' rotation by ``theta`` about the unit ``k``
    (:func:`acdm.ik.closed.screws.rotation`)."""
    c, s = cos_sin(theta)
    x, y, z = k[0], k[1], k[2]
    C = 1.0 - c
    return ((c + x * x * C, x * y * C - z * s, x * z * C + y * s),
            (y * x * C + z * s, c + y * y * C, y * z * C - x * s),
            (z * x * C - y * s, z * y * C + x * s, c + z * z * C))


@jit_helper
def wrap(theta: float) -> float:
    """``theta`` in ``(−π, π]`` (a whole turn added or taken off without trigonometry
    in the common case; ``atan2(sin, cos)`` beyond three half turns)."""
    if -math.pi < theta <= math.pi:
        return theta
    if math.pi < theta <= 3.0 * math.pi:
        return theta - 2.0 * math.pi
    if -3.0 * math.pi < theta <= -math.pi:
        return theta + 2.0 * math.pi
    c, s = cos_sin(theta)
    return math.atan2(s, c)


@jit_helper
def sp4(h: V, p: V, k: V, d: float, free: float, size: float, rel: float
        ) -> tuple[int, float, float, bool, bool]:
    """Every θ with ``h · rot(k, θ) p = d`` (:func:`acdm.ik.closed.subproblems.sp4`)."""
    kp = dot(k, p)
    A = dot(h, sub(p, scale(k, kp)))
    B = dot(h, cross(k, p))
    C = dot(h, k) * kp
    rho = math.sqrt(A * A + B * B)
    rhs = d - C
    tol = rel * (norm(h) * norm(p) + abs(d) + size)
    if rho <= tol:  # h · rot p does not depend on θ
        return 1, wrap(free), 0.0, abs(rhs) <= tol, True
    phi = math.atan2(B, A)
    ratio = rhs / rho
    if abs(ratio) < 1.0:
        delta = math.acos(ratio)
        return 2, wrap(phi + delta), wrap(phi - delta), True, False
    near = abs(rhs) - rho <= tol  # a tangent, missed by rounding
    return 1, wrap(phi if ratio > 0 else phi + math.pi), 0.0, near, False


@jit_helper
def sp1(p1: V, p2: V, k: V, free: float, rel: float) -> tuple[float, bool, bool]:
    """θ with ``rot(k, θ) p1 = p2``, least squares (:func:`~acdm.ik.closed.subproblems.sp1`)."""
    k1, k2 = dot(k, p1), dot(k, p2)
    a = sub(p1, scale(k, k1))
    b = sub(p2, scale(k, k2))
    na, nb = norm(a), norm(b)
    tol = rel * max(norm(p1), norm(p2), 1e-300)
    ok = abs(na - nb) <= tol and abs(k1 - k2) <= tol
    if na <= tol or nb <= tol:
        return wrap(free), ok, True
    return math.atan2(dot(k, cross(a, b)), dot(a, b)), ok, False


@jit_helper
def sp3(p1: V, p2: V, k: V, d: float, free: float, rel: float
        ) -> tuple[int, float, float, bool, bool]:
    """Every θ with ``|rot(k, θ) p1 − p2| = d`` (subproblem 4 with ``h = p2``)."""
    a, b = dot(p1, p1), dot(p2, p2)
    return sp4(p2, p1, k, 0.5 * (a + b - d * d), free, 0.5 * (a + b + d * d), rel)


@jit_helper
def sp2(p1: V, p2: V, k1: V, k2: V, free: float, rel: float
        ) -> tuple[int, float, float, float, float, bool, bool]:
    """Every ``(θ1, θ2)`` with ``rot(k1, θ1) p1 = rot(k2, θ2) p2``
    (:func:`~acdm.ik.closed.subproblems.sp2`)."""
    n, t0, t1, exact, degenerate = sp4(k2, p1, k1, dot(k2, p2), free, 0.0, rel)
    s0, e0, d0 = sp1(p2, matvec(rotation(k1, t0), p1), k2, free, rel)
    exact = exact and e0
    degenerate = degenerate or d0
    s1 = 0.0
    if n == 2:
        s1, e1, d1 = sp1(p2, matvec(rotation(k1, t1), p1), k2, free, rel)
        exact = exact and e1
        degenerate = degenerate or d1
    return n, t0, s0, t1, s1, exact, degenerate


@jit_helper
def perpendicular(k: V, hint: V) -> V:
    """A unit vector ⊥ ``k`` (:func:`acdm.ik.closed.wrist.perpendicular`)."""
    for i in range(3):
        v = hint if i == 0 else ((1.0, 0.0, 0.0) if i == 1 else (0.0, 1.0, 0.0))
        w = sub(v, scale(k, dot(k, v)))
        n = norm(w)
        if n > 0.1 * norm(v):
            return scale(w, 1.0 / n)
    return (1.0, 0.0, 0.0)  # unreachable: x or y is ⊥ enough to any unit k


@jit_helper
def meeting_point(h1: V, o1: V, h2: V, o2: V) -> V:
    """The point of line 1 nearest line 2 (:func:`acdm.ik.closed.wrist.meeting_point`)."""
    n = cross(h1, h2)
    t = dot(cross(sub(o2, o1), h2), n) / dot(n, n)
    return add(o1, scale(h1, t))
