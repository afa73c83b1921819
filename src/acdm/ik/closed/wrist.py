"""The orientation part shared by the closed forms: the last three joints given the
rotation they must make, ``rot(h4, q4) · rot(h5, q5) · rot(h6, q6) = R`` (axes at
``q = 0``, base frame), by subproblems 2 and 1; and the small helpers of the solvers.

>>> h = np.eye(3)
>>> R = rotation(h[2], 0.3) @ rotation(h[1], 0.4) @ rotation(h[2], 0.5)
>>> sols = wrist_angles(h[2], h[1], h[2], R, 0.0)
>>> any(np.allclose(q, [0.3, 0.4, 0.5]) for q, _, _ in sols)
True
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from acdm.ik.closed.screws import ScrewChain, cross, norm, rotation
from acdm.ik.closed.subproblems import sp1, sp2

__all__ = ["Arm", "Candidate", "meeting_point", "perpendicular", "tool_point", "with_wrist",
           "wrist_angles"]

Array = NDArray[np.float64]

#: One solution of a closed form: ``q``, whether every subproblem was solved exactly,
#: and whether an angle was free (a singular pose; that angle is the given free one).
Candidate = tuple[Array, bool, bool]
#: One solution of the first three joints: ``(q1, q2, q3, exact, degenerate)``.
Arm = tuple[float, float, float, bool, bool]


def perpendicular(k: Array, hint: Array) -> Array:
    """A unit vector ⊥ ``k``: ``hint``'s part ⊥ ``k``, or another when that is tiny.

    >>> perpendicular(np.array([0.0, 0, 1]), np.array([0.0, 0, 1])).tolist()
    [1.0, 0.0, 0.0]
    """
    for v in (hint, np.array([1.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0])):
        w = v - float(k @ v) * k
        n = float(norm(w))
        if n > 0.1 * float(norm(v)):
            out: Array = w / n
            return out
    raise AssertionError("unreachable: x or y is ⊥ enough to any unit k")


def meeting_point(h1: Array, o1: Array, h2: Array, o2: Array) -> Array:
    """The point of line 1 nearest line 2 (their meeting point when they meet; the
    lines must not be parallel).

    >>> meeting_point(np.array([1.0, 0, 0]), np.zeros(3), np.array([0.0, 1, 0]),
    ...               np.array([2.0, 5, 0])).tolist()
    [2.0, 0.0, 0.0]
    """
    n = cross(h1, h2)
    t = float(cross(o2 - o1, h2) @ n) / float(n @ n)
    out: Array = o1 + t * h1
    return out


def tool_point(T: Array, M: Array, x: Array) -> Array:
    """Where the point ``x`` (base frame at ``q = 0``, carried by the last link) is when
    the tool is at ``T``: ``T · M⁻¹ · x``."""
    out: Array = T[:3, :3] @ (M[:3, :3].T @ (x - M[:3, 3])) + T[:3, 3]
    return out


def wrist_angles(h4: Array, h5: Array, h6: Array, R: Array, free4: float
                 ) -> list[tuple[Array, bool, bool]]:
    """Every ``(q4, q5, q6)`` with ``rot(h4, q4) rot(h5, q5) rot(h6, q6) = R``.

    ``h6`` is fixed by its own rotation: ``rot(h4, q4) rot(h5, q5) h6 = R h6``
    (subproblem 2, at most two pairs); then ``q6`` by subproblem 1 on a vector ⊥
    ``h6``. When ``R h6`` lies along ``h4`` (the wrist aligned), only ``q4 + q6`` is
    determined: ``q4 = free4`` and the solution is flagged degenerate.
    """
    pairs = sp2(R @ h6, h6, h4, h5, -free4)
    out = []
    v = perpendicular(h6, h5)
    for t4, q5 in pairs.values:
        q4 = -t4
        w = rotation(h5, -q5) @ (rotation(h4, -q4) @ (R @ v))
        last = sp1(v, w, h6)
        out.append((np.array([q4, q5, last.values[0]]), pairs.exact and last.exact,
                    pairs.degenerate or last.degenerate))
    return out


def with_wrist(s: ScrewChain, T: Array, arms: list[Arm], free4: float) -> list[Candidate]:
    """Every solution of a chain whose axes 4–6 meet, after each solution of its first
    three joints: the wrist makes ``R03ᵀ · R_T · R_Mᵀ`` (:func:`wrist_angles`), in the
    order of ``arms``, flags combined (shared by
    :func:`acdm.ik.closed.spherical.spherical_ik` and
    :func:`acdm.ik.closed.quartic_families.spherical_general_ik`)."""
    h = s.axes
    R06 = T[:3, :3] @ s.M[:3, :3].T  # rot(h1, q1) ··· rot(h6, q6)
    out: list[Candidate] = []
    for q1, q2, q3, exact, degenerate in arms:
        R03 = rotation(h[0], q1) @ rotation(h[1], q2) @ rotation(h[2], q3)
        for wrist, w_exact, w_degenerate in wrist_angles(h[3], h[4], h[5], R03.T @ R06,
                                                         free4):
            out.append((np.concatenate(([q1, q2, q3], wrist)), exact and w_exact,
                        degenerate or w_degenerate))
    return out
