"""A serial chain as joint axes at ``q = 0``: the product-of-exponentials form.

``T(q) = exp(ξ_1 q_1) ··· exp(ξ_n q_n) · M``: joint ``i`` turns (R) about, or slides (D)
along, the line through ``points[i]`` with unit direction ``axes[i]``, both in the base
frame at ``q = 0``; ``M`` is the tool pose at ``q = 0``. This is the form the
subproblem solvers and IK-Geo read; it is derived once from a chain's frames.

>>> from acdm.kinematics.steps import Fixed, Revolute
>>> from acdm.kinematics.chain import Chain
>>> s = screw_chain(Chain((Revolute(), Fixed(xyz=(100, 0, 0)), Revolute(axis=(0, 1, 0)))))
>>> s.axes.tolist(), s.points[1].tolist(), s.length_scale
([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0]], [100.0, 0.0, 0.0], 100.0)
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from acdm.kinematics.chain import Chain, fk_all
from acdm.kinematics.jacobian import chain_axes

__all__ = ["ScrewChain", "cross", "norm", "rotation", "screw_chain"]

Array = NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class ScrewChain:
    """Joint axes of a serial chain at ``q = 0``, base frame.

    Attributes:
        axes: ``(n, 3)`` unit directions.
        points: ``(n, 3)`` a point on each axis (length unit).
        revolute: ``(n,)`` True for R, False for D.
        M: ``(4, 4)`` tool pose at ``q = 0``.
        length_scale: Sum of the distances base → point 1 → … → point n → tool
            (length unit); 1.0 when that is 0. Distances are compared relative to it.
    """

    axes: Array
    points: Array
    revolute: NDArray[np.bool_]
    M: Array
    length_scale: float

    @property
    def dof(self) -> int:
        """Number of joints."""
        return int(self.axes.shape[0])

    def reversed(self) -> ScrewChain:
        """The chain read from the tool back to the base: its pose at ``q'`` is
        ``T(q)⁻¹`` for ``q' = −q[::-1]`` (axes and points in the tool frame at ``q = 0``).

        >>> from acdm.kinematics.steps import Fixed, Revolute
        >>> s = screw_chain(Chain((Revolute(), Fixed(xyz=(1, 0, 0)), Revolute())))
        >>> r = s.reversed()
        >>> back = r.fk(np.array([-0.2, -0.1]))
        >>> bool(np.allclose(back, np.linalg.inv(s.fk(np.array([0.1, 0.2])))))
        True
        """
        Rt = self.M[:3, :3].T
        pt = -Rt @ self.M[:3, 3]
        Minv = np.eye(4)
        Minv[:3, :3], Minv[:3, 3] = Rt, pt
        axes = (Rt @ self.axes[::-1].T).T
        points = (Rt @ self.points[::-1].T).T + pt
        return ScrewChain(axes, points, self.revolute[::-1].copy(), Minv, self.length_scale)

    def fk(self, q: Array) -> Array:
        """``(4, 4)`` tool pose at ``q`` (the product of exponentials; a check of the
        form, not the robot's FK path)."""
        return self.placed(q)[2]

    def placed(self, q: Array) -> tuple[Array, Array, Array]:
        """The chain at ``q`` by the product of exponentials: the joints' world axes
        ``(n, 3)``, a point on each ``(n, 3)`` and the ``(4, 4)`` tool pose."""
        T = np.eye(4)
        axes, points = np.empty_like(self.axes), np.empty_like(self.points)
        for i, (h, p, r, v) in enumerate(zip(self.axes, self.points, self.revolute, q,
                                             strict=True)):
            axes[i] = T[:3, :3] @ h
            points[i] = T[:3, :3] @ p + T[:3, 3]
            G = np.eye(4)
            if r:
                G[:3, :3] = rotation(h, float(v))
                G[:3, 3] = p - G[:3, :3] @ p
            else:
                G[:3, 3] = h * v
            T = T @ G
        tool: Array = T @ self.M
        return axes, points, tool


def cross(a: Array, b: Array) -> Array:
    """``a × b`` of two ``(3,)`` vectors (several times faster than ``np.cross`` on
    one pair, which the subproblems call in their inner loops).

    >>> cross(np.array([1.0, 0, 0]), np.array([0.0, 1, 0])).tolist()
    [0.0, 0.0, 1.0]
    """
    a0, a1, a2 = a
    b0, b1, b2 = b
    return np.array([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0])


def norm(a: Array) -> float:
    """Euclidean length of a ``(3,)`` vector (``math.hypot``: no overflow, no
    underflow of the squares).

    >>> norm(np.array([3.0, 4.0, 0.0]))
    5.0
    """
    return math.hypot(float(a[0]), float(a[1]), float(a[2]))


def rotation(k: Array, theta: float) -> Array:
    """``(3, 3)`` rotation by ``theta`` (rad) about the unit vector ``k`` (Rodrigues).

    >>> rotation(np.array([0.0, 0.0, 1.0]), np.pi / 2).round(12).tolist()[0]
    [0.0, -1.0, 0.0]
    """
    c, s = math.cos(theta), math.sin(theta)
    x, y, z = float(k[0]), float(k[1]), float(k[2])
    C = 1.0 - c
    return np.array([[c + x * x * C, x * y * C - z * s, x * z * C + y * s],
                     [y * x * C + z * s, c + y * y * C, y * z * C - x * s],
                     [z * x * C - y * s, z * y * C + x * s, c + z * z * C]])


def screw_chain(chain: Chain) -> ScrewChain:
    """The axes of ``chain`` at ``q = 0`` (see :class:`ScrewChain`).

    A D joint's point is the frame origin before it (any point of the line serves).
    """
    frames = fk_all(chain, np.zeros(chain.dof))
    z, o = chain_axes(chain, frames)
    M = np.array(frames[-1], dtype=np.float64)
    stops = [np.zeros(3), *o, M[:3, 3]]
    scale = float(sum(np.linalg.norm(b - a) for a, b in itertools.pairwise(stops)))
    revolute = np.array([k == "R" for k in chain.kinds], dtype=bool)
    return ScrewChain(np.array(z, dtype=np.float64), np.array(o, dtype=np.float64), revolute,
                      M, scale if scale > 0 else 1.0)
