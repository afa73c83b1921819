"""Small numeric helpers on rigid motions: skew matrices, the SO(3) exponential and
logarithm, pose errors, and moving a pose by a twist.

Twists are ``[v; ω]``: ``v`` the velocity of a named point (length unit per unit
of the variable), ``ω`` the angular velocity (rad per unit), both in the axes of the
reference frame.

>>> R = exp_so3([0.0, 0.0, 0.5])
>>> bool(np.allclose(log_so3(R), [0.0, 0.0, 0.5]))
True
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["exp_so3", "log_so3", "log_so3_batch", "pose_error",
           "pose_error_batch", "retract_pose", "skew", "skew_batch"]

Array = NDArray[np.float64]


def skew(v: ArrayLike) -> Array:
    """The matrix ``[v]×`` with ``[v]× · u = v × u``.

    >>> skew([1.0, 2.0, 3.0]) @ np.array([0.0, 0.0, 1.0])
    array([ 2., -1.,  0.])
    """
    x, y, z = (float(c) for c in np.asarray(v, dtype=np.float64))
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


def exp_so3(w: ArrayLike) -> Array:
    """Rotation matrix of the rotation vector ``w`` (axis · angle, rad), Rodrigues.

    >>> bool(np.allclose(exp_so3([0, 0, np.pi / 2]) @ [1, 0, 0], [0, 1, 0]))
    True
    """
    vec = np.asarray(w, dtype=np.float64)
    theta = float(np.linalg.norm(vec))
    K = skew(vec)
    if theta < 1e-12:
        return np.eye(3) + K
    return np.eye(3) + (math.sin(theta) / theta) * K + ((1 - math.cos(theta)) / theta**2) * K @ K


def log_so3(R: ArrayLike) -> Array:
    """Rotation vector (axis · angle, angle in [0, π]) of a rotation matrix; robust
    near 0 and near π.

    >>> bool(np.allclose(log_so3(np.diag([1.0, -1.0, -1.0])), [np.pi, 0, 0]))
    True
    """
    M = np.asarray(R, dtype=np.float64)
    c = min(1.0, max(-1.0, (float(np.trace(M)) - 1.0) / 2.0))
    w: Array = 0.5 * np.array([M[2, 1] - M[1, 2], M[0, 2] - M[2, 0], M[1, 0] - M[0, 1]])
    s = float(np.linalg.norm(w))
    theta = math.atan2(s, c)
    if c > 0.0 or s > 1e-6:
        return w if s < 1e-12 else w * (theta / s)
    B = (M + np.eye(3)) / 2.0  # = a aᵀ near θ = π
    i = int(np.argmax(np.diag(B)))
    axis = B[:, i] / math.sqrt(max(B[i, i], 1e-300))
    if float(axis @ w) < 0.0:
        axis = -axis
    return axis * theta


def log_so3_batch(R: ArrayLike) -> Array:
    """:func:`log_so3` of ``(N, 3, 3)`` rotations, ``(N, 3)`` (the same cases).

    >>> Rs = np.stack([exp_so3([0.0, 0.3, 0.0]), np.diag([1.0, -1.0, -1.0])])
    >>> np.round(log_so3_batch(Rs), 12).tolist()
    [[0.0, 0.3, 0.0], [3.14159265359, 0.0, 0.0]]
    """
    M = np.asarray(R, dtype=np.float64).reshape(-1, 3, 3)
    c = np.clip((np.trace(M, axis1=1, axis2=2) - 1.0) / 2.0, -1.0, 1.0)
    w = 0.5 * np.stack([M[:, 2, 1] - M[:, 1, 2], M[:, 0, 2] - M[:, 2, 0],
                        M[:, 1, 0] - M[:, 0, 1]], axis=1)
    s = np.linalg.norm(w, axis=1)
    theta = np.arctan2(s, c)
    factor = np.where(s < 1e-12, 1.0, theta / np.where(s < 1e-12, 1.0, s))
    out: Array = w * factor[:, None]
    near = ~((c > 0.0) | (s > 1e-6))
    for k in np.nonzero(near)[0]:
        out[k] = log_so3(M[k])
    return out


def skew_batch(v: ArrayLike) -> Array:
    """:func:`skew` of ``(N, 3)`` vectors, ``(N, 3, 3)``."""
    a = np.asarray(v, dtype=np.float64).reshape(-1, 3)
    out = np.zeros((len(a), 3, 3))
    out[:, 0, 1], out[:, 0, 2], out[:, 1, 2] = -a[:, 2], a[:, 1], -a[:, 0]
    out[:, 1, 0], out[:, 2, 0], out[:, 2, 1] = a[:, 2], -a[:, 1], a[:, 0]
    return out


def pose_error_batch(T: ArrayLike, target: ArrayLike) -> Array:
    """:func:`pose_error` of ``(N, 4, 4)`` pairs, ``(N, 6)``."""
    A = np.asarray(T, dtype=np.float64)
    B = np.asarray(target, dtype=np.float64)
    rot = log_so3_batch(A[:, :3, :3] @ np.swapaxes(B[:, :3, :3], 1, 2))
    return np.concatenate([A[:, :3, 3] - B[:, :3, 3], rot], axis=1)


def pose_error(T: ArrayLike, target: ArrayLike) -> Array:
    """``[p − p*; log(R · R*ᵀ)]`` (6,): position error (length unit) and rotation
    error (rad), both in the common reference frame's axes. Zero iff ``T == target``.

    >>> pose_error(np.eye(4), np.eye(4)).tolist()
    [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
    """
    A, B = np.asarray(T, dtype=np.float64), np.asarray(target, dtype=np.float64)
    return np.concatenate([A[:3, 3] - B[:3, 3], log_so3(A[:3, :3] @ B[:3, :3].T)])


def retract_pose(X: ArrayLike, twist: ArrayLike) -> Array:
    """``X`` moved by a twist ``[v; ω]`` about its own origin, in reference axes:
    ``p ← p + v``, ``R ← exp(ω) · R``.

    >>> retract_pose(np.eye(4), [1, 0, 0, 0, 0, 0])[:3, 3].tolist()
    [1.0, 0.0, 0.0]
    """
    M = np.array(X, dtype=np.float64)
    xi = np.asarray(twist, dtype=np.float64)
    out = np.eye(4)
    out[:3, :3] = exp_so3(xi[3:]) @ M[:3, :3]
    out[:3, 3] = M[:3, 3] + xi[:3]
    return out
