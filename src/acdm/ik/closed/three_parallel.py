"""Closed-form IK of six R joints with axes 2 ∥ 3 ∥ 4 (direction ``k``) and 5 ∩ 6:
the Universal Robots family.

Joints 2–4 turn about ``k`` together: ``R = rot(h1, q1) · rot(k, θ) · rot(h5, q5) ·
rot(h6, q6)`` with ``θ = q2 + q3 + q4``, and they keep every component along ``k``.

1. ``q1``: the meeting point ``w`` of axes 5 and 6 is not moved by joints 5 and 6, so
   ``k · rot(h1, −q1)(w_t − o1) = k · (w − o1)`` (subproblem 4, ≤ 2);
2. ``q5``: ``k · rot(h5, q5) h6 = k · rot(h1, −q1) R h6`` (subproblem 4, ≤ 2);
3. ``q6`` and ``θ`` by subproblem 1;
4. ``q2, q3``: the point ``o4`` on axis 4, placed from ``w_t`` and the now known
   rotation, is a planar two-link problem (subproblems 3 and 1, ≤ 2); ``q4 = θ − q2 − q3``.

Up to 8 solutions. ``w_t`` on axis 1 (the wrist over the base) leaves ``q1`` free;
``h6 ∥ k`` (the wrist aligned) leaves ``q6`` free: both take the given free angle and
are flagged degenerate.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from acdm.ik.closed.screws import ScrewChain, norm, rotation
from acdm.ik.closed.subproblems import sp1, sp3, sp4
from acdm.ik.closed.wrist import Candidate, meeting_point, perpendicular, tool_point

__all__ = ["three_parallel_ik"]

Array = NDArray[np.float64]


def _wrap(x: float) -> float:
    return float(np.arctan2(np.sin(x), np.cos(x)))


def three_parallel_ik(s: ScrewChain, T: Array, free: Array) -> list[Candidate]:
    """Every solution for the tool pose ``T`` (see the module docstring).

    Args:
        s: The chain (six R joints, 2 ∥ 3 ∥ 4, 5 ∩ 6).
        T: ``(4, 4)`` target tool pose, base frame.
        free: ``(6,)`` the angles to take where one is free (rad).

    Returns:
        Up to 8 ``(q, exact, degenerate)``, angles in ``(−π, π]``.
    """
    h, o = s.axes, s.points
    k = h[1]
    w = meeting_point(h[4], o[4], h[5], o[5])
    wt = tool_point(T, s.M, w)
    R = T[:3, :3] @ s.M[:3, :3].T
    v = perpendicular(k, h[0])
    out: list[Candidate] = []
    first = sp4(k, wt - o[0], h[0], float(k @ (w - o[0])), -free[0])
    for t1 in first.values:
        q1 = -t1
        A = rotation(h[0], t1) @ R  # rot(k, θ) rot(h5, q5) rot(h6, q6)
        fifth = sp4(k, h[5], h[4], float(k @ (A @ h[5])), free[4])
        for q5 in fifth.values:
            sixth = sp1(A.T @ k, rotation(h[4], -q5) @ k, h[5], free[5])
            q6 = sixth.values[0]
            B = A @ rotation(h[5], -q6) @ rotation(h[4], -q5)  # rot(k, θ)
            theta = sp1(v, B @ v, k).values[0]
            x4 = wt - rotation(h[0], q1) @ B @ (w - o[3])  # where o4 must be
            y = o[0] + rotation(h[0], t1) @ (x4 - o[0])
            f = o[1] + float(k @ (y - o[1])) * k
            third = sp3(o[3] - o[2], f - o[2], k, float(norm(y - f)), free[2])
            for q3 in third.values:
                p3 = o[2] + rotation(k, q3) @ (o[3] - o[2])
                second = sp1(p3 - o[1], y - o[1], k, free[1])
                q2 = second.values[0]
                q = np.array([q1, q2, q3, _wrap(theta - q2 - q3), q5, q6])
                exact = first.exact and fifth.exact and sixth.exact and third.exact \
                    and second.exact
                degenerate = first.degenerate or fifth.degenerate or sixth.degenerate \
                    or third.degenerate or second.degenerate
                out.append((q, exact, degenerate))
    return out
