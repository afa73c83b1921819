"""Which joint axes intersect or are parallel, and the IK-Geo family of a chain.

The relations are read from the axes at ``q = 0`` (:mod:`acdm.ik.closed.screws`); they
hold at every ``q`` for consecutive axes (a joint turns the axes after it rigidly).
Two axes are *parallel* when the sine of their angle is at most :data:`ANGLE_TOL`;
non-parallel axes *intersect* when the distance between the lines is at most
:data:`LENGTH_TOL` times the chain's length scale. A chain given by exact numbers
(fractions, and angles that are rational multiples of π, :mod:`acdm.exact`) has every
relation that the tolerances find also proved exactly with sympy
(:attr:`ChainStructure.exact`).

The families (Elias & Wen, *IK-Geo*, 2022/2024), for six R joints, first match wins:

================================== ====================================================
family                             axes (1-based, ``∥`` parallel, ``∩`` intersecting)
================================== ====================================================
spherical + two parallel           4, 5, 6 meet in one point; 2 ∥ 3
spherical + two intersecting       4, 5, 6 meet in one point; 1 ∩ 2
spherical                          4, 5, 6 meet in one point
three parallel + two intersecting  2 ∥ 3 ∥ 4; 5 ∩ 6
three parallel                     2 ∥ 3 ∥ 4
two parallel                       some consecutive pair parallel
two intersecting                   some consecutive pair intersecting
general 6R                         none of these
================================== ====================================================

A chain that matches a family only when read from the tool back (a spherical
*shoulder*, 1 ∩ 2 ∩ 3) gets that family with ``reversed=True``. ``R × R × R`` always
makes three consecutive axes meet (docs/model.md), so it is always a spherical joint.

>>> from acdm.kinematics.chain import Chain
>>> from acdm.kinematics.steps import MDH
>>> import math
>>> puma = Chain((MDH(0, 0, 0, 0), MDH(-math.pi / 2, 0, 0, 0), MDH(0, 432, 0, 150),
...               MDH(-math.pi / 2, 20, 0, 432), MDH(math.pi / 2, 0, 0, 0),
...               MDH(-math.pi / 2, 0, 0, 0)))
>>> s = chain_structure(puma)
>>> s.family, s.spherical_wrist, s.parallel, s.intersecting
('spherical + two parallel', True, ((2, 3),), ((1, 2), (4, 5), (5, 6)))
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Literal, TypeAlias

import numpy as np
from numpy.typing import NDArray

from acdm.ik.closed.screws import ScrewChain, screw_chain
from acdm.kinematics.backend import SYMPY
from acdm.kinematics.chain import Chain, step_matrices
from acdm.kinematics.steps import MDH, Prismatic, Revolute

__all__ = ["ANGLE_TOL", "FAMILIES", "LENGTH_TOL", "ChainStructure", "Family",
           "chain_structure", "family_of"]

Array = NDArray[np.float64]

ANGLE_TOL = 1e-9
"""Two axes are parallel when ``|h_i × h_j| ≤ ANGLE_TOL`` (sine of the angle)."""

LENGTH_TOL = 1e-9
"""Two lines meet when their distance is at most ``LENGTH_TOL`` × the length scale."""

Family: TypeAlias = Literal[
    "spherical + two parallel", "spherical + two intersecting", "spherical",
    "three parallel + two intersecting", "three parallel", "two parallel",
    "two intersecting", "general 6R", "not 6R"]

FAMILIES: tuple[Family, ...] = (
    "spherical + two parallel", "spherical + two intersecting", "spherical",
    "three parallel + two intersecting", "three parallel", "two parallel",
    "two intersecting", "general 6R", "not 6R")
"""Every family, closed forms first (the order in which they are tried)."""


@dataclass(frozen=True)
class ChainStructure:
    """The axis relations of a serial chain and its IK-Geo family.

    Attributes:
        kinds: ``"RRRRRR"``-like, one letter per joint (``D`` prismatic).
        parallel: Consecutive joint pairs ``(i, i + 1)`` (1-based) whose axes are parallel.
        intersecting: Consecutive pairs whose axes meet (not parallel).
        spherical_wrist: The last three axes meet in one point.
        spherical_shoulder: The first three axes meet in one point.
        family: The IK-Geo family (``"not 6R"`` unless six R joints).
        reversed: The family holds for the chain read from the tool back.
        exact: Every relation found was also proved with exact numbers (False when the
            model has floats, or for a relation sympy could not prove).
        length_scale: The length the distance tolerance is relative to (length unit).
    """

    kinds: str
    parallel: tuple[tuple[int, int], ...]
    intersecting: tuple[tuple[int, int], ...]
    spherical_wrist: bool
    spherical_shoulder: bool
    family: Family
    reversed: bool
    exact: bool
    length_scale: float

    def __str__(self) -> str:
        def pairs(ps: tuple[tuple[int, int], ...], sign: str) -> str:
            return ", ".join(f"{i} {sign} {j}" for i, j in ps) or "none"

        direction = ", read from the tool back" if self.reversed else ""
        proof = "exact" if self.exact else (
            f"to {ANGLE_TOL:g} rad and {LENGTH_TOL:g} × {self.length_scale:.6g}")
        return (f"IK family: {self.family}{direction} ({self.kinds}; parallel axes: "
                f"{pairs(self.parallel, '∥')}; intersecting: {pairs(self.intersecting, '∩')}"
                f"; spherical wrist: {'yes' if self.spherical_wrist else 'no'}; {proof})")


def _parallel(h: Array, i: int, j: int) -> bool:
    return bool(np.linalg.norm(np.cross(h[i], h[j])) <= ANGLE_TOL)


def _line_distance(s: ScrewChain, i: int, j: int) -> float:
    n = np.cross(s.axes[i], s.axes[j])
    return float(abs(np.dot(s.points[j] - s.points[i], n)) / np.linalg.norm(n))


def _meet(s: ScrewChain, i: int, j: int) -> bool:
    return (not _parallel(s.axes, i, j)
            and _line_distance(s, i, j) <= LENGTH_TOL * s.length_scale)


def _concurrent(s: ScrewChain, i: int, j: int, k: int) -> bool:
    """Axes ``i``, ``j``, ``k`` (0-based) pass through one point."""
    if not (_meet(s, i, j) and _meet(s, j, k)):
        return False
    # the point of i and j nearest each other, then its distance to line k
    hi, hj = s.axes[i], s.axes[j]
    d = s.points[j] - s.points[i]
    b = float(hi @ hj)
    t = (float(d @ hi) - b * float(d @ hj)) / (1.0 - b * b)
    c = s.points[i] + t * hi
    off = c - s.points[k]
    dist = float(np.linalg.norm(off - (off @ s.axes[k]) * s.axes[k]))
    return dist <= LENGTH_TOL * s.length_scale


def family_of(s: ScrewChain) -> Family:
    """The family of a chain read as given (not reversed); see the module table."""
    if s.dof != 6 or not bool(np.all(s.revolute)):
        return "not 6R"
    h = s.axes
    if _concurrent(s, 3, 4, 5):
        if _parallel(h, 1, 2):
            return "spherical + two parallel"
        if _meet(s, 0, 1):
            return "spherical + two intersecting"
        return "spherical"
    if _parallel(h, 1, 2) and _parallel(h, 2, 3):
        return "three parallel + two intersecting" if _meet(s, 4, 5) else "three parallel"
    if any(_parallel(h, i, i + 1) for i in range(5)):
        return "two parallel"
    if any(_meet(s, i, i + 1) for i in range(5)):
        return "two intersecting"
    return "general 6R"


def _exact_axes(chain: Chain) -> tuple[list[Any], list[Any]] | None:
    """Axes and points at ``q = 0`` as sympy vectors; ``None`` when a number is a float."""
    import sympy

    mats = step_matrices(chain, [0] * chain.dof, SYMPY)
    for M in mats:  # a float, or an angle that is not a rational multiple of π (whose
        # sine sympy leaves unevaluated): no proof is attempted (it could take minutes)
        if M.atoms(sympy.Float) or M.atoms(sympy.sin, sympy.cos):
            return None
    frames = [sympy.eye(4)]
    for M in mats:
        frames.append(frames[-1] * M)
    z, o = [], []
    for s in chain.joint_steps:
        step, F = chain.steps[s], frames[s]
        R, p = F[:3, :3], F[:3, 3]
        if isinstance(step, Revolute | Prismatic):
            axis = sympy.Matrix([SYMPY.const(v) for v in step.axis])
            z.append(R * axis)
            point = (sympy.Matrix([SYMPY.const(v) for v in step.point])
                     if isinstance(step, Revolute) else sympy.zeros(3, 1))
            o.append(p + R * point)
        else:
            assert isinstance(step, MDH)
            al = SYMPY.const(step.alpha)
            z.append(R * sympy.Matrix([0, -sympy.sin(al), sympy.cos(al)]))
            o.append(p + R * sympy.Matrix([SYMPY.const(step.a), 0, 0]))
    return z, o


def _proved(chain: Chain, s: ScrewChain, parallel: list[tuple[int, int]],
            meeting: list[tuple[int, int]], triples: list[tuple[int, int, int]]) -> bool:
    """Every relation found numerically holds with exact numbers."""
    import sympy

    exact = _exact_axes(chain)
    if exact is None:
        return False
    z, o = exact

    def zero(e: Any) -> bool:
        return bool(sympy.simplify(e) == 0)

    for i, j in parallel:
        if not all(zero(c) for c in z[i].cross(z[j])):
            return False
    for i, j in meeting:
        if not zero((o[j] - o[i]).dot(z[i].cross(z[j]))):
            return False
    for i, j, k in triples:  # k passes through the meeting point of i and j
        n = z[i].cross(z[j])
        t = (o[j] - o[i]).cross(z[j]).dot(n) / n.dot(n)
        c = o[i] + t * z[i]
        if not all(zero(v) for v in (c - o[k]).cross(z[k])):
            return False
    _ = s
    return True


def chain_structure(chain: Chain, *, exact: bool = True) -> ChainStructure:
    """The axis relations and the IK-Geo family of ``chain`` (see the module docstring).

    Args:
        chain: A serial chain (base, joints, tool).
        exact: Prove the relations with sympy when the chain's numbers are exact (a
            fraction of a second for six joints); ``False``: tolerances only.
    """
    s = screw_chain(chain)
    n = s.dof
    parallel = [(i, i + 1) for i in range(n - 1) if _parallel(s.axes, i, i + 1)]
    meeting = [(i, i + 1) for i in range(n - 1) if _meet(s, i, i + 1)]
    wrist = n >= 3 and _concurrent(s, n - 3, n - 2, n - 1)
    shoulder = n >= 3 and _concurrent(s, 0, 1, 2)
    family = family_of(s)
    reverse = False
    if family not in FAMILIES[:5] and family != "not 6R":
        back = family_of(s.reversed())
        if FAMILIES.index(back) < FAMILIES.index(family):
            family, reverse = back, True
    triples = [t for t, ok in (((n - 3, n - 2, n - 1), wrist), ((0, 1, 2), shoulder)) if ok]
    proved = exact and _proved(chain, s, parallel, meeting, triples)
    kinds = "".join("R" if r else "D" for r in s.revolute)
    return ChainStructure(kinds, tuple((i + 1, j + 1) for i, j in parallel),
                          tuple((i + 1, j + 1) for i, j in meeting), wrist, shoulder, family,
                          reverse, proved, s.length_scale)
