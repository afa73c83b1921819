"""Closed-form position IK of three R joints with no special relation between their
axes (skew, not meeting): subproblem 5, IK-Geo's "3R position" case.

The point ``p0`` (base frame at ``q = 0``, carried by link 3) reaches ``pt`` when

    o1 + R1 ((o2 − o1) + R2 ((o3 − o2) + R3 (p0 − o3))) = pt,   Ri = rot(hi, qi),

i.e. ``−(o2 − o1) + rot(h1, −q1) (pt − o1) = rot(h2, q2) ((o3 − o2) + rot(h3, q3)
(p0 − o3))``: subproblem 5 (:func:`~acdm.ik.closed.subproblem5.sp5`) in
``(−q1, q2, q3)``, at most 4 solutions (a quartic, solved in closed form). The points
``o2``, ``o3`` are taken at the feet of the common perpendiculars of axes 1–2 and 2–3
(any point of an axis would do; these keep the vectors short). Where the pairs form
a family the free angle takes ``free``'s value and the solution is flagged degenerate;
an unreachable point gives the least-squares angles, flagged not exact.

>>> from acdm.kinematics.chain import Chain
>>> from acdm.kinematics.steps import Fixed, Revolute
>>> from acdm.ik.closed.screws import screw_chain
>>> arm = screw_chain(Chain((Revolute(), Fixed(xyz=(100, 0, 0), rpy=(0.7, 0, 0)),
...                          Revolute(), Fixed(xyz=(300, 0, 50), rpy=(0, 0.9, 0)),
...                          Revolute(), Fixed(xyz=(250, 40, 0)))))
>>> q = np.array([0.3, -0.4, 0.9])
>>> sols = general_3r_ik(arm, arm.M[:3, 3], arm.fk(q)[:3, 3], np.zeros(3))
>>> any(np.allclose(x, q) for x, _, _ in sols), all(e for _, e, _ in sols)
(True, True)
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from acdm.ik.closed.screws import ScrewChain, cross
from acdm.ik.closed.subproblem5 import sp5
from acdm.ik.closed.wrist import Candidate

__all__ = ["GENERAL_3R", "general_3r_ik"]

Array = NDArray[np.float64]

GENERAL_3R = "general 3R (subproblem 5)"
"""How :mod:`acdm.ik.closed.position` names this case."""


def _foot(h: Array, o: Array, k: Array, p: Array) -> Array:
    """The point of the line ``(o, h)`` nearest the line ``(p, k)`` (``o`` itself when
    the lines are parallel)."""
    n = cross(h, k)
    nn = float(n @ n)
    if nn <= 1e-24:
        return o
    # o + t h − (p + u k) ⊥ h and ⊥ k: t = ((p − o) × k) · n / |n|²
    t = float(cross(p - o, k) @ n) / nn
    out: Array = o + t * h
    return out


def general_3r_ik(s: ScrewChain, p0: Array, pt: Array, free: Array) -> list[Candidate]:
    """Every ``(q1, q2, q3)`` of the first three joints of ``s`` (R) that carries the
    point ``p0`` to ``pt`` (module docstring).

    Args:
        s: The chain (its first three joints R).
        p0: ``(3,)`` the point at ``q = 0``, base frame (length unit).
        pt: ``(3,)`` its target (base frame).
        free: ``(3,)`` the angles to take where one is free (rad).

    Returns:
        Up to 4 ``(q, exact, degenerate)``, angles in ``(−π, π]``; one least-squares
        candidate (not exact) when ``pt`` is out of reach.
    """
    h = s.axes
    o1 = s.points[0]
    o2 = _foot(h[1], s.points[1], h[0], o1)
    o3 = _foot(h[2], s.points[2], h[1], o2)
    angles, n, exact, degenerate = sp5(-(o2 - o1), pt - o1, o3 - o2, p0 - o3, h[0], h[1],
                                       h[2], True, -float(free[0]), float(free[1]))
    out: list[Candidate] = []
    for m in range(n):
        q = np.array([-angles[m, 0], angles[m, 1], angles[m, 2]])
        q[0] = float(np.remainder(q[0] + np.pi, 2 * np.pi) - np.pi)
        if q[0] == -np.pi:
            q[0] = np.pi
        out.append((q, exact, degenerate))
    return out

