"""Closed-form IK of the two families that need a quartic: a general spherical wrist
(subproblem 5) and three parallel axes without a meeting pair (subproblem 6).

*Spherical* (axes 4, 5, 6 meet at ``c``; nothing else assumed): the wrist centre is
moved by joints 1–3 only, ``c_t = o1 + rot1 (o2 − o1) + rot1 rot2 (o3 − o2) + rot1 rot2
rot3 (c − o3)``, i.e. ``−(o2 − o1) + rot(h1, −q1)(c_t − o1) = rot(h2, q2)((o3 − o2) +
rot(h3, q3)(c − o3))``: subproblem 5 (≤ 4), then the wrist
(:func:`~acdm.ik.closed.wrist.wrist_angles`, ≤ 2 each).

*Three parallel* (2 ∥ 3 ∥ 4, direction ``k``): joints 2–4 keep every component along
``k``. With ``p = o6_t − o1`` (axis 6's point where the target puts it) and
``R = rot1 ··· rot6``:

    k · rot(h1, −q1) p − k · rot(h5, q5)(o6 − o5) = k · (o5 − o1)
    k · rot(h1, −q1) R h6 − k · rot(h5, q5) h6 = 0,

subproblem 6 in ``(−q1, q5)`` (≤ 4). Then ``q6`` by subproblem 1
(``rot(h6, −q6) rot(h5, −q5) k = Rᵀ rot(h1, q1) k``), the sum ``θ = q2 + q3 + q4`` by
subproblem 1, and ``q2, q3`` by the planar two-link problem of the point ``o4``
(subproblems 3 and 1, ≤ 2); ``q4 = θ − q2 − q3`` (signs flipped for an axis that
points against ``k``).

A candidate that misses the equations (a double root at a singular target, known to
about 1e-8) is polished on the whole chain and kept as exact where that meets the
target; the others are the least-squares answers of an unreachable target. Up to 8
solutions for each family.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from acdm.ik.closed.screws import ScrewChain, norm, rotation
from acdm.ik.closed.search_families import polish, singular
from acdm.ik.closed.subproblem5 import sp5
from acdm.ik.closed.subproblem6 import sp6
from acdm.ik.closed.subproblems import sp1, sp3
from acdm.ik.closed.wrist import Candidate, meeting_point, perpendicular, tool_point, with_wrist

__all__ = ["spherical_general_ik", "three_parallel_general_ik"]

Array = NDArray[np.float64]

ALIGNED = 1e-6
"""Axis 6 counts as parallel to the three parallel axes (``q6`` free) when the sine of
their angle is at most this."""


def _wrap(x: float) -> float:
    return math.atan2(math.sin(x), math.cos(x))


NEAR = 1e-4
"""A candidate that missed is polished only when its pose is within this × the length
scale (and rad) of the target: a least-squares answer to an unreachable target is
not, and polishing it would only cost time."""


def _near(s: ScrewChain, T: Array, q: Array) -> bool:
    F = s.fk(q)
    return bool(float(norm(F[:3, 3] - T[:3, 3])) <= NEAR * s.length_scale
                and float(np.abs(F[:3, :3] - T[:3, :3]).max()) <= NEAR)


def _repaired(s: ScrewChain, T: Array, found: list[Candidate]) -> list[Candidate]:
    """Candidates that missed the equations polished on the whole chain
    (:func:`~acdm.ik.closed.search_families.polish`): at a singular target the quartic
    has a double root, known only to about 1e-8, and the joints after it inherit that
    error; kept as exact where the polish meets the target, flagged singular where the
    Jacobian there loses rank."""
    out: list[Candidate] = []
    for q, exact, degenerate in found:
        if not exact and _near(s, T, q):
            x, ok = polish(s, T, q)
            if ok:
                x = np.array([_wrap(v) for v in x])
                out.append((x, True, degenerate or singular(s, x)))
                continue
        out.append((q, exact, degenerate))
    return out


def spherical_general_ik(s: ScrewChain, T: Array, free: Array) -> list[Candidate]:
    """Every solution of a six-R chain whose axes 4, 5, 6 meet (module docstring).

    Args:
        s: The chain.
        T: ``(4, 4)`` target tool pose, base frame.
        free: ``(6,)`` the angles to take where one is free (rad).

    Returns:
        Up to 8 ``(q, exact, degenerate)``, angles in ``(−π, π]``.
    """
    h, o = s.axes, s.points
    c = meeting_point(h[3], o[3], h[4], o[4])
    ct = tool_point(T, s.M, c)
    found, n, exact, degenerate = sp5(o[0] - o[1], ct - o[0], o[2] - o[1], c - o[2], h[0],
                                      h[1], h[2], True, -float(free[0]), float(free[1]))
    arms = [(_wrap(-found[m, 0]), float(found[m, 1]), float(found[m, 2]), exact, degenerate)
            for m in range(n)]
    return _repaired(s, T, with_wrist(s, T, arms, float(free[3])))


def three_parallel_general_ik(s: ScrewChain, T: Array, free: Array) -> list[Candidate]:
    """Every solution of a six-R chain with axes 2 ∥ 3 ∥ 4 (module docstring).

    Args:
        s: The chain.
        T: ``(4, 4)`` target tool pose, base frame.
        free: ``(6,)`` the angles to take where one is free (rad).

    Returns:
        Up to 8 ``(q, exact, degenerate)``, angles in ``(−π, π]``.
    """
    h, o = s.axes, s.points
    k = h[1]
    R = T[:3, :3] @ s.M[:3, :3].T
    p = tool_point(T, s.M, o[5]) - o[0]
    H = np.array([k, k, k, k])
    K = np.array([h[0], h[4], h[0], h[4]])
    P = np.array([p, o[4] - o[5], R @ h[5], -h[5]])
    pairs, n, exact, degenerate = sp6(H, K, P, float(k @ (o[4] - o[0])), 0.0, True,
                                      -float(free[0]))
    v = perpendicular(k, h[0])
    out: list[Candidate] = []
    for m in range(n):
        q1, q5 = -pairs[m, 0], pairs[m, 1]
        R1, R5 = rotation(h[0], q1), rotation(h[4], q5)
        a = R5.T @ k
        if float(norm(a - float(a @ h[5]) * h[5])) <= ALIGNED:
            # axis 6 ∥ k (the wrist aligned): q6 is free, only q4 + q6 counts; q5 is
            # a double root known to ~1e-8, so this is decided before subproblem 1
            # would see a direction of rounding noise
            q6, six_ok, six_free = float(free[5]), True, True
        else:
            sixth = sp1(a, R.T @ (R1 @ k), h[5], -float(free[5]))
            q6, six_ok, six_free = -sixth.values[0], sixth.exact, sixth.degenerate
        R6 = rotation(h[5], q6)
        B = R1.T @ R @ R6.T @ R5.T  # rot(k, q2 + q3 + q4)
        theta = sp1(v, B @ v, k).values[0]
        # where o4 is: fixed by joint 4, carried back from the tool through joints 6, 5
        y0 = o[4] + R5.T @ (o[3] - o[4])
        x4 = tool_point(T, s.M, o[5] + R6.T @ (y0 - o[5]))
        y = o[0] + R1.T @ (x4 - o[0])
        f = o[1] + float(k @ (y - o[1])) * k
        third = sp3(o[3] - o[2], f - o[2], h[2], float(norm(y - f)), float(free[2]))
        for q3 in third.values:
            p3 = o[2] + rotation(h[2], q3) @ (o[3] - o[2])
            second = sp1(p3 - o[1], y - o[1], k, float(free[1]))
            q2 = second.values[0]
            # θ = q2 + σ3 q3 + σ4 q4 where h3 = σ3 k, h4 = σ4 k (anti-parallel axes)
            q4 = (theta - q2 - float(h[2] @ k) * q3) * float(h[3] @ k)
            q = np.array([_wrap(q1), q2, q3, _wrap(q4), q5, _wrap(q6)])
            ok = exact and six_ok and third.exact and second.exact
            flat = degenerate or six_free or third.degenerate or second.degenerate
            out.append((q, ok, flat))
    return _repaired(s, T, out)
