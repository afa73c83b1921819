"""Homogeneous 4×4 transforms, written once over a :class:`~acdm.kinematics.backend.Backend`.

Angles are in rad, lengths in the robot's length unit. Every function takes
``backend=NUMPY`` (floats, or ``(N,)`` arrays giving ``(N, 4, 4)``) or ``backend=SYMPY``
(exact: ``cos(pi/2)`` is ``0``, not ``6.1e-17``). A transform ``T`` maps coordinates in
the moved frame to coordinates in the reference frame: ``p_ref = T · p_moved``.

>>> import sympy
>>> from acdm.kinematics.backend import SYMPY
>>> q = sympy.Symbol("q")
>>> mdh(sympy.pi / 2, 0, q + sympy.pi / 2, 0, backend=SYMPY)
Matrix([
[-sin(q), -cos(q),  0, 0],
[      0,       0, -1, 0],
[ cos(q), -sin(q),  0, 0],
[      0,       0,  0, 1]])
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from acdm.kinematics.backend import NUMPY, Backend

__all__ = [
    "inv_transform",
    "is_rotation",
    "mdh",
    "pose",
    "rot_axis",
    "rotx",
    "roty",
    "rotz",
    "rpy",
    "trans",
]


def _rot3(index: int, c: Any, s: Any) -> list[list[Any]]:
    """Entries of the 3×3 rotation about axis ``index`` (0 = x) with cosine ``c``, sine ``s``."""
    if index == 0:
        return [[1, 0, 0], [0, c, -s], [0, s, c]]
    if index == 1:
        return [[c, 0, s], [0, 1, 0], [-s, 0, c]]
    return [[c, -s, 0], [s, c, 0], [0, 0, 1]]


def _homogeneous(rot: list[list[Any]], shift: Sequence[Any], backend: Backend) -> Any:
    return backend.matrix([[*rot[i], shift[i]] for i in range(3)] + [[0, 0, 0, 1]])


def _elementary(index: int, angle: Any, backend: Backend) -> Any:
    b = backend
    angle = b.const(angle)
    return _homogeneous(_rot3(index, b.cos(angle), b.sin(angle)), (0, 0, 0), b)


def rotx(angle: Any, backend: Backend = NUMPY) -> Any:
    """Rotation by ``angle`` (rad) about x.

    >>> rotx(0.0)[1:3, 1:3].tolist()
    [[1.0, -0.0], [0.0, 1.0]]
    """
    return _elementary(0, angle, backend)


def roty(angle: Any, backend: Backend = NUMPY) -> Any:
    """Rotation by ``angle`` (rad) about y.

    >>> roty([0.0, 1.0]).shape
    (2, 4, 4)
    """
    return _elementary(1, angle, backend)


def rotz(angle: Any, backend: Backend = NUMPY) -> Any:
    """Rotation by ``angle`` (rad) about z.

    >>> import math
    >>> bool(np.allclose(rotz(math.pi / 2)[:2, :2], [[0, -1], [1, 0]]))
    True
    """
    return _elementary(2, angle, backend)


def trans(x: Any, y: Any, z: Any, backend: Backend = NUMPY) -> Any:
    """Translation by ``(x, y, z)`` (length unit).

    >>> trans(1, 2, 3)[:3, 3].tolist()
    [1.0, 2.0, 3.0]
    """
    return backend.matrix([[1, 0, 0, x], [0, 1, 0, y], [0, 0, 1, z], [0, 0, 0, 1]])


def rpy(roll: Any, pitch: Any, yaw: Any, backend: Backend = NUMPY) -> Any:
    """Fixed-axis roll-pitch-yaw (rad): ``Rz(yaw) · Ry(pitch) · Rx(roll)``.

    >>> bool(np.allclose(rpy(0.1, 0.2, 0.3), rotz(0.3) @ roty(0.2) @ rotx(0.1)))
    True
    """
    b = backend
    return b.matmul(b.matmul(rotz(yaw, b), roty(pitch, b)), rotx(roll, b))


def pose(xyz: Sequence[Any], rpy_angles: Sequence[Any], backend: Backend = NUMPY) -> Any:
    """``trans(*xyz) · rpy(*rpy_angles)``: a frame at ``xyz`` with orientation ``rpy``.

    >>> pose((0, 0, 1), (0, 0, 0))[:3, 3].tolist()
    [0.0, 0.0, 1.0]
    """
    x, y, z = xyz
    roll, pitch, yaw = rpy_angles
    return backend.matmul(trans(x, y, z, backend), rpy(roll, pitch, yaw, backend))


def _aligned(axis: Sequence[Any]) -> tuple[int, int] | None:
    """``(index, ±1)`` when ``axis`` is exactly ±e_index, else ``None``."""
    try:
        values = [float(v) for v in axis]
    except TypeError:  # symbolic components
        return None
    nonzero = [i for i, v in enumerate(values) if v != 0.0]
    if len(nonzero) == 1 and abs(values[nonzero[0]]) == 1.0:
        return nonzero[0], int(values[nonzero[0]])
    return None


def rot_axis(
    axis: Sequence[Any],
    angle: Any,
    backend: Backend = NUMPY,
    point: Sequence[Any] | None = None,
) -> Any:
    """Rotation by ``angle`` (rad) about the line through ``point`` with direction ``axis``.

    ``axis`` must be a unit vector (numpy re-normalises it; sympy uses it as given).
    An axis that is exactly ±x, ±y or ±z uses :func:`rotx`/:func:`roty`/:func:`rotz`,
    so symbolic entries stay exact (``0``, ``±1``, ``cos(q)``). Otherwise Rodrigues:
    ``R = c·I + s·[k]× + (1 − c)·k·kᵀ``; the translation is ``p − R·p``.

    >>> bool(np.allclose(rot_axis((0, 0, 1), 0.3), rotz(0.3)))
    True
    >>> rot_axis((1, 0, 0), 0.0, point=(0, 1, 0))[:3, 3].tolist()
    [0.0, 0.0, 0.0]
    """
    b = backend
    angle = b.const(angle)
    c, s = b.cos(angle), b.sin(angle)
    aligned = _aligned(axis)
    if aligned is not None:
        index, sign = aligned
        rot = _rot3(index, c, s if sign > 0 else -s)
    else:
        k = [b.const(v) for v in axis]
        if not b.exact:
            norm = float(np.sqrt(sum(v * v for v in k)))
            k = [v / norm for v in k]
        v = 1 - c
        kx, ky, kz = k
        rot = [
            [c + kx * kx * v, kx * ky * v - kz * s, kx * kz * v + ky * s],
            [ky * kx * v + kz * s, c + ky * ky * v, ky * kz * v - kx * s],
            [kz * kx * v - ky * s, kz * ky * v + kx * s, c + kz * kz * v],
        ]
    shift: list[Any] = [0, 0, 0]
    if point is not None:
        p = [b.const(v) for v in point]
        shift = [p[i] - (rot[i][0] * p[0] + rot[i][1] * p[1] + rot[i][2] * p[2])
                 for i in range(3)]
    return _homogeneous(rot, shift, b)


def mdh(alpha: Any, a: Any, theta: Any, d: Any, backend: Backend = NUMPY) -> Any:
    """Modified (Craig) D-H link transform, the paper's Equation (2).

    ``RotX(alpha) · TransX(a) · RotZ(theta) · TransZ(d)``, built in closed form::

        [[cθ,     -sθ,     0,   a    ],
         [sθ·cα,  cθ·cα,  -sα, -d·sα ],
         [sθ·sα,  cθ·sα,   cα,  d·cα ],
         [0,       0,      0,   1    ]]

    Args:
        alpha: ``alpha_{i-1}``, rad.
        a: ``a_{i-1}``, length unit.
        theta: ``theta_i``, rad.
        d: ``d_i``, length unit.
        backend: :data:`~acdm.kinematics.backend.NUMPY` or ``SYMPY``.

    >>> bool(np.allclose(mdh(0.2, 3.0, 0.5, 7.0),
    ...                  rotx(0.2) @ trans(3, 0, 0) @ rotz(0.5) @ trans(0, 0, 7)))
    True
    """
    b = backend
    alpha, theta = b.const(alpha), b.const(theta)
    a, d = b.const(a), b.const(d)
    ca, sa, ct, st = b.cos(alpha), b.sin(alpha), b.cos(theta), b.sin(theta)
    return b.matrix([
        [ct, -st, 0, a],
        [st * ca, ct * ca, -sa, -d * sa],
        [st * sa, ct * sa, ca, d * ca],
        [0, 0, 0, 1],
    ])


def inv_transform(T: ArrayLike) -> NDArray[np.float64]:
    """Inverse of rigid transform(s) ``(..., 4, 4)``: ``[Rᵀ, −Rᵀ·p]`` (numpy only).

    >>> T = rotz(0.4) @ trans(1, 2, 3)
    >>> bool(np.allclose(inv_transform(T) @ T, np.eye(4)))
    True
    """
    M = np.asarray(T, dtype=np.float64)
    out = np.zeros_like(M)
    rt = np.swapaxes(M[..., :3, :3], -1, -2)
    out[..., :3, :3] = rt
    out[..., :3, 3] = -np.einsum("...ij,...j->...i", rt, M[..., :3, 3])
    out[..., 3, 3] = 1.0
    return out


def is_rotation(M: ArrayLike, tol: float = 1e-12) -> bool:
    """True if every ``(..., 3, 3)`` (or the rotation part of every ``(..., 4, 4)``) is
    orthonormal with ``max |RᵀR − I| ≤ tol`` and determinant > 0 (numpy only).

    >>> is_rotation(rpy(0.1, 0.2, 0.3)), is_rotation(np.diag([1.0, 1.0, -1.0]))
    (True, False)
    """
    A = np.asarray(M, dtype=np.float64)
    R = A[..., :3, :3]
    if R.shape[-2:] != (3, 3) or not np.all(np.isfinite(R)):
        return False
    err = np.abs(np.swapaxes(R, -1, -2) @ R - np.eye(3))
    return bool(np.all(err <= tol) and np.all(np.linalg.det(R) > 0))
