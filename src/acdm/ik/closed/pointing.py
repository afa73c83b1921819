"""Closed-form IK of a pointing task on five R joints: the tool point at a target and
the tool's z axis along a target direction, the roll about that axis free.

The structure solved (a 6R arm with a spherical wrist, less its roll joint): axes 4
and 5 meet in a point ``c``, and the tool's z axis passes through ``c``. Then ``c`` is
a fixed distance ``L`` back along the tool axis, ``c_t = p_t − L n_t``, wherever
joints 4 and 5 are; the first three joints put ``c`` there
(:func:`~acdm.ik.closed.position.position_ik`, ≤ 4), and joints 4 and 5 turn the tool
axis onto ``R_03ᵀ n_t`` (subproblem 2, ≤ 2): up to 8 solutions.

>>> from acdm.kinematics.chain import Chain
>>> from acdm.kinematics.steps import Fixed, Revolute
>>> from acdm.ik.closed.screws import screw_chain
>>> y = (0, 1, 0)
>>> arm = screw_chain(Chain((Revolute(), Revolute(axis=y), Fixed(xyz=(0, 0, 300)),
...                          Revolute(axis=y), Fixed(xyz=(0, 0, 250)), Revolute(),
...                          Revolute(axis=y), Fixed(xyz=(0, 0, 80)))))
>>> pointing_structure(arm)
'1 ∩ 2; 4 ∩ 5 on the tool axis'
>>> q = np.array([0.3, -0.4, 0.9, 0.5, 0.7])
>>> T = arm.fk(q)
>>> sols = pointing_ik(arm, T[:3, 3], T[:3, 2], np.zeros(5))
>>> len(sols), any(np.allclose(x, q) for x, _, _ in sols)
(8, True)
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from acdm.ik.closed.position import position_ik, position_structure
from acdm.ik.closed.screws import ScrewChain, cross, norm, rotation
from acdm.ik.closed.structure import LENGTH_TOL, _meet
from acdm.ik.closed.subproblems import sp2
from acdm.ik.closed.wrist import Candidate, meeting_point

__all__ = ["pointing_ik", "pointing_structure"]

Array = NDArray[np.float64]


def _centre(s: ScrewChain) -> Array | None:
    """The meeting point of axes 4 and 5 when the tool axis passes through it."""
    if s.dof != 5 or not bool(s.revolute[3] and s.revolute[4]) or not _meet(s, 3, 4):
        return None
    c = meeting_point(s.axes[3], s.points[3], s.axes[4], s.points[4])
    p, n = s.M[:3, 3], s.M[:3, 2]
    if norm(cross(c - p, n)) > LENGTH_TOL * s.length_scale:
        return None
    return c


def pointing_structure(s: ScrewChain) -> str | None:
    """How :func:`pointing_ik` solves ``s`` (five joints, the last two R; the first
    three R or D as :func:`~acdm.ik.closed.position.position_structure` takes them), or
    ``None`` when it has no closed form here."""
    c = _centre(s)
    arm = position_structure(s) if c is not None else None
    return None if arm is None else f"{arm}; 4 ∩ 5 on the tool axis"


def pointing_ik(s: ScrewChain, pt: Array, nt: Array, free: Array) -> list[Candidate]:
    """Every ``q`` of the 5R chain ``s`` with the tool point at ``pt`` and the tool's z
    axis along the unit vector ``nt`` (base frame; module docstring).

    Args:
        s: The chain (:func:`pointing_structure` not ``None``).
        pt: ``(3,)`` target tool point (length unit).
        nt: ``(3,)`` target tool axis (unit).
        free: ``(5,)`` the angles to take where one is free (rad).

    Returns:
        Up to 8 ``(q, exact, degenerate)``, angles in ``(−π, π]``.
    """
    c = _centre(s)
    if c is None:
        return []
    p0, n0 = s.M[:3, 3], s.M[:3, 2]
    ct = pt + float(n0 @ (c - p0)) * nt
    h = s.axes
    out: list[Candidate] = []
    for arm, a_exact, a_degenerate in position_ik(s, c, ct, free[:3]):
        R03 = np.eye(3)
        for j in range(3):  # a D joint (the position forms with slides) turns nothing
            R03 = R03 @ rotation(h[j], arm[j]) if s.revolute[j] else R03
        # rot(h4, q4) rot(h5, q5) n0 = R03ᵀ nt  ⇔  rot(h4, −q4) R03ᵀ nt = rot(h5, q5) n0
        pairs = sp2(R03.T @ nt, n0, h[3], h[4], -free[3])
        for t4, q5 in pairs.values:
            out.append((np.concatenate((arm, [-t4, q5])), a_exact and pairs.exact,
                        a_degenerate or pairs.degenerate))
    return out
