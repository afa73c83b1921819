"""Every solution of a pointing (5-DOF) task on five R joints of any structure that a
6R family serves: the tool axis taken as a sixth joint.

A 5R chain puts the tool point at ``p_t`` with the tool's z axis along ``n_t`` (any
roll about it) exactly when the chain with one more R joint — about the tool's z axis
through the tool point, at ``q = 0`` — reaches the whole pose ``T`` (``p_t``, and any
rotation whose z column is ``n_t``): the sixth angle takes up the roll, and for given
``q1 … q5`` that roll is unique. So the 5R pointing task is the 6R pose task of the
augmented chain, whose IK-Geo family is read off its axes like any other
(:func:`~acdm.ik.closed.structure.family_of`, also from the tool back), and solved by
that family's closed form (:data:`~acdm.ik.closed.dispatch.CLOSED`) or IK-Geo's 1D/2D
search (:func:`~acdm.ik.closed.search_families.search_ik`); the sixth angle is then
dropped. Common 5-DOF arms this covers (the 4 ∩ 5-on-the-tool-axis arm has its own
form, :mod:`acdm.ik.closed.pointing`):

- three parallel axes 2 ∥ 3 ∥ 4 with axis 5 meeting the tool axis (a UR-type arm less
  its last joint, whose axis was the tool axis): *three parallel + two intersecting*,
  subproblems only, up to 8;
- 2 ∥ 3 ∥ 4 with the tool axis skew to axis 5: *three parallel*, a quartic, up to 8;
- a spherical shoulder (1, 2, 3 through one point) and any two more joints: read from
  the tool back, *spherical*, a quartic;
- axes 4 ∩ 5 meeting off the tool axis, the tool axis crossing axis 5 (a 5R arm with
  an offset wrist): *two parallel* (with 2 ∥ 3) or *two intersecting*, the 1D
  search; anything else 6R: the 2D search.

Solutions of the augmented chain where an angle was free (the tool axis in line with
axis 4 or 5: that joint and the roll turn alike) are flagged degenerate; the free
angle is then taken so that the real joints keep ``free``'s values where they can.

>>> from acdm.kinematics.chain import Chain
>>> from acdm.kinematics.steps import Fixed, Revolute
>>> from acdm.ik.closed.screws import screw_chain
>>> y = (0, 1, 0)
>>> arm = screw_chain(Chain((Revolute(), Fixed(xyz=(0, 0, 200)), Revolute(axis=y),
...     Fixed(xyz=(0, 0, 300)), Revolute(axis=y), Fixed(xyz=(0, 0, 250)),
...     Revolute(axis=y), Fixed(xyz=(0, 60, 90)), Revolute(),
...     Fixed(xyz=(0, 0, 70), rpy=(0, np.pi / 2, 0)))))
>>> pointing6_structure(arm)
('three parallel + two intersecting', False)
>>> q = np.array([0.3, -0.4, 0.9, 0.5, 0.7])
>>> T = arm.fk(q)
>>> sols = pointing6_ik(arm, "three parallel + two intersecting", False, T[:3, 3],
...                     T[:3, 2], np.zeros(5))
>>> exact = [x for x, e, _ in sols if e]  # the others: least squares (unreachable)
>>> len(exact), any(np.allclose(x, q) for x in exact)
(4, True)
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from acdm.ik.closed.dispatch import CLOSED_FAMILIES, closed_form
from acdm.ik.closed.screws import ScrewChain, cross, norm
from acdm.ik.closed.search_families import search_ik
from acdm.ik.closed.structure import Family, family_of
from acdm.ik.closed.wrist import Candidate, perpendicular

__all__ = ["SEARCHED", "augmented", "pointing6_ik", "pointing6_structure"]

Array = NDArray[np.float64]

SEARCHED: tuple[Family, ...] = ("two parallel", "two intersecting", "general 6R")
"""The augmented chain's families solved by IK-Geo's searches (as
:data:`acdm.ik.closed.every.SEARCH_FAMILIES`)."""


def augmented(s: ScrewChain) -> ScrewChain:
    """The 5R chain ``s`` with a sixth R joint about the tool's z axis through the tool
    point (at ``q = 0``); the same tool frame."""
    p, n = s.M[:3, 3], s.M[:3, 2]
    # the same length scale: the path base → axis points → tool point is unchanged
    return ScrewChain(np.vstack((s.axes, n)), np.vstack((s.points, p)),
                      np.append(s.revolute, True), s.M, s.length_scale)


def pointing6_structure(s: ScrewChain) -> tuple[Family, bool] | None:
    """The family of the augmented chain and whether it is solved from the tool back
    (a closed family first, either way round; else a searched one), or ``None`` for a
    chain that is not five R joints."""
    if s.dof != 5 or not bool(np.all(s.revolute)):
        return None
    a = augmented(s)
    ahead = family_of(a)
    if ahead in CLOSED_FAMILIES:
        return ahead, False
    back = family_of(a.reversed())
    if back in CLOSED_FAMILIES:
        return back, True
    return (ahead, False) if ahead in SEARCHED else None


def _pose(pt: Array, nt: Array) -> Array:
    """A pose with origin ``pt`` and z axis ``nt`` (its roll is immaterial)."""
    z = nt / norm(nt)
    x = perpendicular(z, np.array([1.0, 0.0, 0.0]))
    T = np.eye(4)
    T[:3, 0], T[:3, 1], T[:3, 2], T[:3, 3] = x, cross(z, x), z, pt
    return T


def pointing6_ik(s: ScrewChain, family: Family, reverse: bool, pt: Array, nt: Array,
                 free: Array) -> list[Candidate]:
    """Every ``q`` of the 5R chain ``s`` with the tool point at ``pt`` and the tool's z
    axis along ``nt`` (module docstring).

    Args:
        s: The chain (five R joints).
        family: :func:`pointing6_structure`'s family of the augmented chain.
        reverse: Solve it from the tool back.
        pt: ``(3,)`` target tool point, base frame (length unit).
        nt: ``(3,)`` target tool axis (unit).
        free: ``(5,)`` the angles to take where one is free (rad).

    Returns:
        ``(q, exact, degenerate)`` (``q``: 5 angles in ``(−π, π]``).
    """
    a = augmented(s)
    T = _pose(pt, nt)
    # the sixth angle that ``free`` would need (the roll from its pose to T's), so that
    # where an angle is free (axis 4 or 5 in line with the tool axis) the real joints
    # keep ``free``'s values and the roll takes up the rest
    F0 = s.fk(np.asarray(free, dtype=np.float64))
    roll = F0[:3, :3].T @ T[:3, :3]
    free6 = np.append(free, float(np.arctan2(roll[1, 0], roll[0, 0])))
    if family in CLOSED_FAMILIES:
        if reverse:
            Ti = np.asarray(np.linalg.inv(T), dtype=np.float64)
            found = [(-q[::-1], e, d) for q, e, d in
                     closed_form(a.reversed(), family, Ti, -free6[::-1])]
        else:
            found = closed_form(a, family, T, free6)
    else:
        found = search_ik(a, T, free6)
    return [(np.asarray(q[:5], dtype=np.float64).copy(), e, d) for q, e, d in found]
