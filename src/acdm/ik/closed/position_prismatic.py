"""Closed-form position IK of three joints with prismatic ones: every joint vector that
puts a point carried by the last link at a target (a Cartesian gantry, a cylindrical
arm, a Stanford-type or SCARA-type arm, or the first three joints of a 5-DOF arm with a
prismatic joint whose wrist centre they place).

A D joint ``j`` moves what follows by ``q_j u_j`` (``u_j`` its direction at ``q = 0``,
turned by the R joints before it). Read off the joint kinds and axes (1-based, at
``q = 0``):

=============== ==============================================================
``D D D``       ``q1 u1 + q2 u2 + q3 u3 = pt − p0``, a 3 × 3 linear system
``R D D``       the slides keep the component along ``n = u2 × u3``: ``q1`` by
                subproblem 4 (≤ 2), then ``(q2, q3)`` linear
``R R D, 1 ∩ 2`` joints 1, 2 keep the distance to their meeting point ``r``:
                ``|p0 + q3 u3 − r| = |pt − r|``, a quadratic in ``q3`` (≤ 2),
                then ``(q1, q2)`` by subproblem 2
``R R D, 1 ∥ 2`` joints 1, 2 keep the component along ``k`` (``k · u3 ≠ 0``):
                ``q3`` linear, then ``q2`` by subproblem 3 and ``q1`` by 1 (≤ 2)
=============== ==============================================================

Hand-written (no maintained library solves these as functions of the axes), from
Paden–Kahan's subproblems (:mod:`acdm.ik.closed.subproblems`). At most 4 solutions.
Where the system is singular (slides in line, ``n`` along axis 1) the free value is
``free``'s and the solution is flagged degenerate; an unreachable point gives the
least-squares values, flagged not exact.

>>> from acdm.kinematics.chain import Chain
>>> from acdm.kinematics.steps import Fixed, Prismatic, Revolute
>>> from acdm.ik.closed.screws import screw_chain
>>> arm = screw_chain(Chain((Revolute(), Prismatic(), Fixed(xyz=(0, 0, 300)),
...                          Prismatic(axis=(1, 0, 0)), Fixed(xyz=(200, 0, 0)))))
>>> prismatic_structure(arm)
'R D D'
>>> q = np.array([0.7, 120.0, 80.0])
>>> sols = prismatic_position_ik(arm, "R D D", arm.M[:3, 3], arm.fk(q)[:3, 3], np.zeros(3))
>>> len(sols), any(np.allclose(x, q) for x, _, _ in sols)
(2, True)
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from acdm.ik.closed.screws import ScrewChain, cross, norm, rotation
from acdm.ik.closed.structure import ANGLE_TOL, LENGTH_TOL, _meet, _parallel
from acdm.ik.closed.subproblems import REL_TOL, sp1, sp2, sp3, sp4
from acdm.ik.closed.wrist import Candidate, meeting_point

__all__ = ["PRISMATIC_CASES", "negated", "prismatic_position_ik", "prismatic_structure"]

Array = NDArray[np.float64]

PRISMATIC_CASES = ("D D D", "R D D", "R R D, 1 ∩ 2", "R R D, 1 ∥ 2")
"""The arrangements of three joints with a D joint solved here."""


def negated(t: float) -> float:
    """``−t`` in ``(−π, π]`` (rad): the subproblems solve joint 1 turned the other way,
    and ``−π`` (from ``t = π``) is written ``π``, as :mod:`.position3r` does."""
    v = float(np.remainder(-t + np.pi, 2 * np.pi) - np.pi)
    return math.pi if v <= -math.pi else v


def prismatic_structure(s: ScrewChain) -> str | None:
    """The case of :data:`PRISMATIC_CASES` of the first three joints of ``s``, or
    ``None`` (all R, or an arrangement not solved here)."""
    if s.dof < 3:
        return None
    kinds = " ".join("R" if r else "D" for r in s.revolute[:3].tolist())
    h = s.axes
    if kinds == "D D D":
        return kinds if abs(float(np.linalg.det(h[:3]))) > ANGLE_TOL else None
    if kinds == "R D D":
        return kinds if norm(cross(h[1], h[2])) > ANGLE_TOL else None
    if kinds == "R R D":
        if _meet(s, 0, 1):
            return "R R D, 1 ∩ 2"
        if _parallel(h, 0, 1) and abs(float(h[0] @ h[2])) > ANGLE_TOL:
            return "R R D, 1 ∥ 2"
    return None


def _linear(A: Array, b: Array, free: Array, scale: float
            ) -> tuple[Array, bool, bool]:
    """Least-squares ``x`` of ``A x = b`` (``A``: 3 × m), whether it solves it (to
    :data:`REL_TOL` of ``scale``) and whether ``A`` loses rank (the lost part of ``x``
    then takes ``free``'s)."""
    x0 = np.asarray(free, dtype=np.float64)
    step, _, rank, _ = np.linalg.lstsq(A, b - A @ x0, rcond=1e-9)
    x: Array = np.asarray(step + x0, dtype=np.float64)
    exact = bool(norm(A @ x - b) <= REL_TOL * max(scale, 1e-300) * 10)
    return x, exact, bool(int(rank) < A.shape[1])


def _quadratic(a: float, b: float, c: float, scale: float) -> tuple[list[float], bool]:
    """Real roots of ``a x² + b x + c = 0`` (``a > 0``), or the least-squares one
    (the vertex) and ``False`` when there is none."""
    disc = b * b - 4 * a * c
    if disc < -REL_TOL * (b * b + abs(4 * a * c) + scale):
        return [-b / (2 * a)], False
    root = math.sqrt(max(disc, 0.0))
    if root == 0.0:
        return [-b / (2 * a)], True
    # the stable pair: no cancellation between b and the root
    big = -(b + math.copysign(root, b)) / 2
    return sorted({big / a, c / big}), True


def prismatic_position_ik(s: ScrewChain, case: str, p0: Array, pt: Array, free: Array
                          ) -> list[Candidate]:
    """Every ``(q1, q2, q3)`` (rad for R, length unit for D) of the first three joints
    of ``s`` that carries the point ``p0`` (base frame at ``q = 0``) to ``pt``.

    Args:
        s: The chain (:func:`prismatic_structure` gives ``case``).
        case: One of :data:`PRISMATIC_CASES`.
        p0: ``(3,)`` the point at ``q = 0`` (length unit).
        pt: ``(3,)`` its target (base frame).
        free: ``(3,)`` the values to take where one is free.

    Returns:
        Up to 4 ``(q, exact, degenerate)``, angles in ``(−π, π]``.
    """
    h, o = s.axes, s.points
    scale = s.length_scale
    out: list[Candidate] = []
    if case == "D D D":
        x, exact, flat = _linear(h[:3].T, pt - p0, free, scale)
        out.append((x, exact, flat))
    elif case == "R D D":
        n = cross(h[1], h[2])
        n = n / norm(n)
        first = sp4(n, pt - o[0], h[0], float(n @ (p0 - o[0])), -float(free[0]))
        for t1 in first.values:
            y = o[0] + rotation(h[0], t1) @ (pt - o[0])  # the target, joint 1 undone
            x, exact, flat = _linear(h[1:3].T, y - p0, free[1:], scale)
            out.append((np.array([negated(t1), x[0], x[1]]), first.exact and exact,
                        first.degenerate or flat))
    elif case == "R R D, 1 ∩ 2":
        r = meeting_point(h[0], o[0], h[1], o[1])
        u, w = h[2], p0 - r
        dist2 = float((pt - r) @ (pt - r))
        roots, ok = _quadratic(float(u @ u), 2 * float(u @ w), float(w @ w) - dist2,
                               scale * scale)
        for d in roots:
            pairs = sp2(pt - r, w + d * u, h[0], h[1], -float(free[0]))
            for t1, q2 in pairs.values:
                out.append((np.array([negated(t1), q2, d]), ok and pairs.exact,
                            pairs.degenerate))
    elif case == "R R D, 1 ∥ 2":
        k = h[0]
        d = float(k @ (pt - p0)) / float(k @ h[2])
        c = p0 + d * h[2]  # the point with the slide done, joints 1, 2 at 0
        f = o[0] + float(k @ (c - o[0])) * k  # on axis 1, level with c
        dist = norm((pt - o[0]) - float(k @ (pt - o[0])) * k)
        second = sp3(c - o[1], f - o[1], h[1], dist, float(free[1]))
        for q2 in second.values:
            x = o[1] + rotation(h[1], q2) @ (c - o[1])
            first = sp1(x - o[0], pt - o[0], h[0], float(free[0]))
            exact = second.exact and first.exact and bool(
                norm(rotation(h[0], first.values[0]) @ (x - o[0]) - (pt - o[0]))
                <= LENGTH_TOL * scale)
            out.append((np.array([first.values[0], q2, d]), exact,
                        second.degenerate or first.degenerate))
    return out
