"""Chains made smaller for a task: joints fixed at given values, and the joints at the
tool end that a task does not see.

- :func:`fix_joints`: the chain with some joints held at given values (IKFast's *free
  parameters*, IK-Geo's fixed joint of a 7R arm): their motions are folded into the
  axes after them and into the tool pose, so the remaining joints form an ordinary
  chain (:class:`~acdm.ik.closed.screws.ScrewChain`) with the same forward kinematics;
- :func:`idle_tail`: how many of the last joints do not move the tool point (their
  axes pass through it) or, for a pointing task, neither the point nor the tool axis;
- :func:`screws_of_kernel`: the axes of a compiled chain (``C_0 · Z_1(q_1) · C_1 ···``,
  :mod:`acdm.kinematics.kernels.layout`), the form the design search holds.

>>> from acdm.kinematics.chain import Chain
>>> from acdm.kinematics.steps import Fixed, Revolute
>>> s = screw_chain(Chain((Revolute(), Fixed(xyz=(100, 0, 0)), Revolute())))
>>> r = fix_joints(s, {0: 0.5})
>>> r.dof, bool(np.allclose(r.fk(np.array([0.2])), s.fk(np.array([0.5, 0.2]))))
(1, True)
"""

from __future__ import annotations

import itertools
from collections.abc import Mapping

import numpy as np
from numpy.typing import NDArray

from acdm.ik.closed.screws import ScrewChain, cross, norm, rotation, screw_chain
from acdm.ik.closed.structure import ANGLE_TOL, LENGTH_TOL
from acdm.kinematics.kernels.layout import KIND_R

__all__ = ["fix_joints", "idle_tail", "screw_chain", "screws_of_kernel"]

Array = NDArray[np.float64]


def _motion(h: Array, p: Array, revolute: bool, value: float) -> Array:
    """``(4, 4)`` the motion of one joint at ``value`` (about/along the line ``p + t h``)."""
    G = np.eye(4)
    if revolute:
        G[:3, :3] = rotation(h, value)
        G[:3, 3] = p - G[:3, :3] @ p
    else:
        G[:3, 3] = h * value
    return G


def fix_joints(s: ScrewChain, fixed: Mapping[int, float]) -> ScrewChain:
    """The chain of the joints not in ``fixed`` (0-based positions in ``s`` → value,
    rad or length unit), with the same pose at every value of those joints.

    Each fixed joint's motion ``G`` is moved past the joints after it:
    ``e_j ↦ G e_j G⁻¹`` (their axes turned and moved by ``G``) and ``M ↦ G M``.
    """
    axes, points, M = s.axes.copy(), s.points.copy(), s.M.copy()
    for i in sorted(fixed):
        G = _motion(axes[i], points[i], bool(s.revolute[i]), float(fixed[i]))
        axes[i + 1:] = axes[i + 1:] @ G[:3, :3].T
        points[i + 1:] = points[i + 1:] @ G[:3, :3].T + G[:3, 3]
        M = G @ M
    keep = [j for j in range(s.dof) if j not in fixed]
    return ScrewChain(axes[keep], points[keep], s.revolute[keep].copy(), M, s.length_scale)


def _through(s: ScrewChain, j: int, x: Array) -> bool:
    off = x - s.points[j]
    return norm(cross(off, s.axes[j])) <= LENGTH_TOL * s.length_scale


def idle_tail(s: ScrewChain, pointing: bool = False) -> int:
    """How many of the last joints leave the task unchanged: R joints whose axes pass
    through the tool point (``M``'s origin), and for ``pointing`` also lie along the
    tool's z axis. A joint counts only when every joint after it counts (then the point
    and axis it sees are those at ``q = 0``)."""
    p, n = s.M[:3, 3], s.M[:3, 2]
    count = 0
    for j in range(s.dof - 1, -1, -1):
        if not (s.revolute[j] and _through(s, j, p)):
            break
        if pointing and norm(cross(s.axes[j], n)) > ANGLE_TOL:
            break
        count += 1
    return count


def screws_of_kernel(consts: Array, kinds: NDArray[np.int64]) -> ScrewChain:
    """The axes at ``q = 0`` of the compiled chain ``C_0 · Z_1(q_1) · C_1 ··· Z_n(q_n) ·
    C_n`` (each ``Z`` a rotation about or a translation along its local z axis).

    >>> c = np.stack([np.eye(4)] * 3)
    >>> c[1, 0, 3] = 100.0
    >>> s = screws_of_kernel(c, np.array([0, 0]))
    >>> s.points.tolist(), s.length_scale
    ([[0.0, 0.0, 0.0], [100.0, 0.0, 0.0]], 100.0)
    """
    F = consts[0]
    axes, points = [], []
    for j in range(kinds.shape[0]):
        axes.append(F[:3, 2].copy())
        points.append(F[:3, 3].copy())
        F = F @ consts[j + 1]
    stops = [np.zeros(3), *points, F[:3, 3]]
    scale = float(sum(np.linalg.norm(b - a) for a, b in itertools.pairwise(stops)))
    return ScrewChain(np.array(axes, dtype=np.float64).reshape(-1, 3),
                      np.array(points, dtype=np.float64).reshape(-1, 3),
                      np.asarray(kinds) == KIND_R, np.array(F, dtype=np.float64),
                      scale if scale > 0 else 1.0)
