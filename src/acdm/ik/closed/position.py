"""Closed-form position IK of three R joints: every ``(q1, q2, q3)`` that puts a point
carried by the last link at a target (an elbow arm, the first three joints of an arm
with a spherical wrist, the wrist centre of a 5-DOF arm).

Read off the axes (1-based, at ``q = 0``; the first pair that holds is used):

========= ===========================================================================
``1 ∩ 2`` joints 1, 2 keep the distance to their meeting point ``r``: ``q3`` by
          subproblem 3, then ``(q1, q2)`` by subproblem 2
``2 ∥ 3`` joints 2, 3 keep the component along their direction ``k``: ``q1`` by
          subproblem 4, ``q3`` by subproblem 3 (distance to axis 2), ``q2`` by 1
``2 ∩ 3`` joints 2, 3 keep the distance to their meeting point: ``q1`` by subproblem
          3, then ``(q2, q3)`` by subproblem 2
``1 ∥ 2`` joints 1, 2 keep the component along ``k``: ``q3`` by subproblem 4, ``q2``
          by 3 (distance to axis 1), ``q1`` by 1
========= ===========================================================================

At most 4 solutions. Three skew axes with none of these relations: subproblem 5, a
quartic, at most 4 (:mod:`acdm.ik.closed.position3r`). With prismatic joints: a
Cartesian, cylindrical, Stanford- or SCARA-type arrangement
(:mod:`acdm.ik.closed.position_prismatic`).

>>> from acdm.kinematics.chain import Chain
>>> from acdm.kinematics.steps import Fixed, Revolute
>>> from acdm.ik.closed.screws import screw_chain
>>> arm = screw_chain(Chain((Revolute(), Revolute(axis=(0, 1, 0)), Fixed(xyz=(0, 0, 300)),
...                          Revolute(axis=(0, 1, 0)), Fixed(xyz=(0, 0, 250)))))
>>> position_structure(arm)
'1 ∩ 2'
>>> q = np.array([0.3, -0.4, 0.9])
>>> sols = position_ik(arm, arm.M[:3, 3], arm.fk(q)[:3, 3], np.zeros(3))
>>> len(sols), any(np.allclose(x, q) for x, _, _ in sols)
(4, True)
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from acdm.ik.closed.position3r import GENERAL_3R, general_3r_ik
from acdm.ik.closed.position_prismatic import (
    PRISMATIC_CASES,
    prismatic_position_ik,
    prismatic_structure,
)
from acdm.ik.closed.screws import ScrewChain, norm, rotation
from acdm.ik.closed.structure import _meet, _parallel
from acdm.ik.closed.subproblems import sp1, sp2, sp3, sp4
from acdm.ik.closed.wrist import Candidate, meeting_point

__all__ = ["POSITION_CASES", "position_ik", "position_structure"]

Array = NDArray[np.float64]

POSITION_CASES = ("1 ∩ 2", "2 ∥ 3", "2 ∩ 3", "1 ∥ 2", GENERAL_3R)
"""The axis relations of three R joints solved here, in the order they are tried."""


def position_structure(s: ScrewChain) -> str | None:
    """The relation :func:`position_ik` uses for the first three joints of ``s`` (all
    R), or of :data:`~acdm.ik.closed.position_prismatic.PRISMATIC_CASES` (with D
    joints), or ``None``."""
    if s.dof < 3:
        return None
    if not bool(np.all(s.revolute[:3])):  # prismatic joints among them
        return prismatic_structure(s)
    if _meet(s, 0, 1):
        return "1 ∩ 2"
    if _parallel(s.axes, 1, 2):
        return "2 ∥ 3"
    if _meet(s, 1, 2):
        return "2 ∩ 3"
    if _parallel(s.axes, 0, 1):
        return "1 ∥ 2"
    return GENERAL_3R


def _point(h: Array, o: Array, q: float, x: Array) -> Array:
    out: Array = o + rotation(h, q) @ (x - o)
    return out


def position_ik(s: ScrewChain, p0: Array, pt: Array, free: Array) -> list[Candidate]:
    """Every ``(q1, q2, q3)`` of the first three joints of ``s`` that carries the point
    ``p0`` (base frame at ``q = 0``, fixed to link 3) to ``pt`` (module docstring).

    Args:
        s: The chain (its first three joints R, with a relation of
            :data:`POSITION_CASES`).
        p0: ``(3,)`` the point at ``q = 0`` (length unit).
        pt: ``(3,)`` its target (base frame).
        free: ``(3,)`` the angles to take where one is free (rad).

    Returns:
        Up to 4 ``(q, exact, degenerate)``, angles in ``(−π, π]`` (``[]`` without a
        relation of :data:`POSITION_CASES`).
    """
    case = position_structure(s)
    h, o = s.axes, s.points
    out: list[Candidate] = []
    if case == "1 ∩ 2":
        r = meeting_point(h[0], o[0], h[1], o[1])
        third = sp3(p0 - o[2], r - o[2], h[2], norm(pt - r), free[2])
        for q3 in third.values:
            c3 = _point(h[2], o[2], q3, p0)
            pairs = sp2(pt - r, c3 - r, h[0], h[1], -free[0])
            for t1, q2 in pairs.values:
                out.append((np.array([-t1, q2, q3]), third.exact and pairs.exact,
                            third.degenerate or pairs.degenerate))
    elif case == "2 ∥ 3":
        k = h[1]
        first = sp4(k, pt - o[0], h[0], float(k @ (p0 - o[0])), -free[0])
        for t1 in first.values:
            y = _point(h[0], o[0], t1, pt)  # the target with joint 1 undone
            f = o[1] + float(k @ (y - o[1])) * k
            third = sp3(p0 - o[2], f - o[2], h[2], norm(y - f), free[2])
            for q3 in third.values:
                second = sp1(_point(h[2], o[2], q3, p0) - o[1], y - o[1], h[1], free[1])
                out.append((np.array([-t1, second.values[0], q3]),
                            first.exact and third.exact and second.exact,
                            first.degenerate or third.degenerate or second.degenerate))
    elif case == "2 ∩ 3":
        r = meeting_point(h[1], o[1], h[2], o[2])
        first = sp3(pt - o[0], r - o[0], h[0], norm(p0 - r), -free[0])
        for t1 in first.values:
            y = _point(h[0], o[0], t1, pt)
            # rot(h2, q2) rot(h3, q3) (p0 − r) = y − r  ⇔  rot(h2, −q2)(y − r) = rot(h3, q3)(p0 − r)
            pairs = sp2(y - r, p0 - r, h[1], h[2], -free[1])
            for t2, q3 in pairs.values:
                out.append((np.array([-t1, -t2, q3]), first.exact and pairs.exact,
                            first.degenerate or pairs.degenerate))
    elif case == GENERAL_3R:
        out = general_3r_ik(s, p0, pt, free)
    elif case in PRISMATIC_CASES:
        out = prismatic_position_ik(s, case, p0, pt, free)
    elif case == "1 ∥ 2":
        k = h[0]
        third = sp4(k, p0 - o[2], h[2], float(k @ (pt - o[2])), free[2])
        for q3 in third.values:
            c3 = _point(h[2], o[2], q3, p0)
            f = o[0] + float(k @ (c3 - o[0])) * k  # on axis 1, level with c3
            d = norm((pt - o[0]) - float(k @ (pt - o[0])) * k)
            second = sp3(c3 - o[1], f - o[1], h[1], d, free[1])
            for q2 in second.values:
                x = _point(h[1], o[1], q2, c3)
                first = sp1(x - o[0], pt - o[0], h[0], free[0])
                out.append((np.array([first.values[0], q2, q3]),
                            third.exact and second.exact and first.exact,
                            third.degenerate or second.degenerate or first.degenerate))
    return out
