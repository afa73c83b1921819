"""Closed-form IK of six R joints with a spherical wrist (axes 4, 5, 6 meet) and
either axes 2 ∥ 3 or axes 1 ∩ 2: Puma, ABB IRB, KUKA KR, Fanuc, IMPROV-like arms.

The wrist centre ``c`` is not moved by joints 4–6, so the first three joints put it
where the target says (:func:`~acdm.ik.closed.wrist.tool_point`):

- *1 ∩ 2* (at ``r``): joints 1 and 2 keep the distance to ``r``, so ``q3`` solves
  subproblem 3 ``|rot(h3, q3)(c − o3) − (r − o3)| = |c_t − r|``, then ``(q1, q2)``
  subproblem 2;
- *2 ∥ 3* (direction ``k``): joints 2 and 3 keep the component along ``k``, so ``q1``
  solves subproblem 4; then in the plane ``q3`` by subproblem 3 (distance to axis 2)
  and ``q2`` by subproblem 1.

At most 4 arm solutions, each with at most 2 wrist solutions
(:func:`~acdm.ik.closed.wrist.wrist_angles`): up to 8.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from acdm.ik.closed.screws import ScrewChain, norm, rotation
from acdm.ik.closed.subproblems import Angles, sp1, sp2, sp3, sp4
from acdm.ik.closed.wrist import Arm, Candidate, meeting_point, tool_point, with_wrist

__all__ = ["spherical_ik"]

Array = NDArray[np.float64]


def _arm_intersecting(s: ScrewChain, c: Array, ct: Array, free: Array) -> list[Arm]:
    h, o = s.axes, s.points
    r = meeting_point(h[0], o[0], h[1], o[1])
    third = sp3(c - o[2], r - o[2], h[2], float(norm(ct - r)), free[2])
    out: list[Arm] = []
    for q3 in third.values:
        c3 = o[2] + rotation(h[2], q3) @ (c - o[2])
        pairs = sp2(ct - r, c3 - r, h[0], h[1], -free[0])
        for t1, q2 in pairs.values:
            out.append((-t1, q2, q3, third.exact and pairs.exact,
                        third.degenerate or pairs.degenerate))
    return out


def _arm_parallel(s: ScrewChain, c: Array, ct: Array, free: Array) -> list[Arm]:
    h, o = s.axes, s.points
    k = h[1]
    first: Angles = sp4(k, ct - o[0], h[0], float(k @ (c - o[0])), -free[0])
    out: list[Arm] = []
    for t1 in first.values:
        y = o[0] + rotation(h[0], t1) @ (ct - o[0])
        f = o[1] + float(k @ (y - o[1])) * k
        third = sp3(c - o[2], f - o[2], h[2], float(norm(y - f)), free[2])
        for q3 in third.values:
            c3 = o[2] + rotation(h[2], q3) @ (c - o[2])
            second = sp1(c3 - o[1], y - o[1], h[1], free[1])
            out.append((-t1, second.values[0], q3,
                        first.exact and third.exact and second.exact,
                        first.degenerate or third.degenerate or second.degenerate))
    return out


def spherical_ik(s: ScrewChain, T: Array, parallel: bool, free: Array) -> list[Candidate]:
    """Every solution for the tool pose ``T`` of a chain of this module's families.

    Args:
        s: The chain (six R joints, axes 4–6 meeting; 2 ∥ 3 when ``parallel``, else
            1 ∩ 2).
        T: ``(4, 4)`` target tool pose, base frame.
        parallel: Use axes 2 ∥ 3 (else 1 ∩ 2).
        free: ``(6,)`` the angles to take where one is free (a singular pose), rad.

    Returns:
        Up to 8 ``(q, exact, degenerate)``, angles in ``(−π, π]``.
    """
    h, o = s.axes, s.points
    c = meeting_point(h[3], o[3], h[4], o[4])
    ct = tool_point(T, s.M, c)
    arms = (_arm_parallel if parallel else _arm_intersecting)(s, c, ct, free)
    return with_wrist(s, T, arms, float(free[3]))
