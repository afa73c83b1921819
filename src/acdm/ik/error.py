"""Pose errors for inverse kinematics (batched, base-frame axes).

The error of a pose ``T`` against a target ``T*`` is the 6-vector
``e = [p* − p; ω]`` with ``ω`` the rotation vector (axis × angle, rad) of
``R*·Rᵀ``: the twist, in base-frame axes, that moves ``T`` onto ``T*`` to first
order, so that ``J·dq ≈ e`` with :func:`~acdm.kinematics.jacobian.jacob0`.

>>> from acdm.kinematics import rotz, trans
>>> pose_error(np.eye(4)[None], (trans(1, 2, 3) @ rotz(0.5))[None]).round(12).tolist()
[[1.0, 2.0, 3.0, 0.0, 0.0, 0.5]]
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

__all__ = ["masked_errors", "pose_error", "rotation_vector"]

Array = NDArray[np.float64]


def rotation_vector(R: Array) -> Array:
    """Axis-angle vectors ``θ·k`` (``|θ| ≤ π``) of rotations ``(N, 3, 3)`` (or the
    rotation parts of ``(N, 4, 4)``) → ``(N, 3)``.

    Accurate at every angle: ``θ = atan2(|a|, tr R − 1)`` with ``a`` twice the
    skew part's vector; near ``π`` the axis comes from the symmetric part.

    >>> from acdm.kinematics import rot_axis
    >>> k = np.array([1.0, 2.0, 2.0]) / 3
    >>> [rotation_vector(rot_axis(k, t)[None])[0].round(12).tolist() for t in (1e-9, np.pi)]
    [[3.33e-10, 6.67e-10, 6.67e-10], [1.047197551197, 2.094395102393, 2.094395102393]]
    """
    R = R[:, :3, :3]
    a = np.stack([R[:, 2, 1] - R[:, 1, 2], R[:, 0, 2] - R[:, 2, 0], R[:, 1, 0] - R[:, 0, 1]],
                 axis=-1)
    s2 = np.linalg.norm(a, axis=-1)  # 2 sin θ
    c2 = np.trace(R, axis1=1, axis2=2) - 1.0  # 2 cos θ
    theta = np.arctan2(s2, c2)
    with np.errstate(divide="ignore", invalid="ignore"):
        factor = np.where(s2 > 1e-300, theta / s2, 0.5)
    out = a * factor[:, None]
    far = c2 < -1.0  # θ > 2π/3: take the axis from the symmetric part
    if np.any(far):
        Rf, af, cf = R[far], a[far], np.clip(c2[far] / 2.0, -1.0, 1.0)
        B = 0.5 * (Rf + np.swapaxes(Rf, 1, 2)) - cf[:, None, None] * np.eye(3)
        i = np.argmax(np.diagonal(B, axis1=1, axis2=2), axis=1)
        col = B[np.arange(len(i)), :, i]
        k = col / np.linalg.norm(col, axis=-1, keepdims=True)
        sign = np.where(np.einsum("ij,ij->i", k, af) < 0, -1.0, 1.0)
        out[far] = k * (sign * theta[far])[:, None]
    return out


def pose_error(T: Array, target: Array) -> Array:
    """``(N, 6)`` errors ``[p* − p; rotation vector of R*·Rᵀ]`` (length unit; rad)."""
    e = np.empty((T.shape[0], 6))
    e[:, :3] = target[:, :3, 3] - T[:, :3, 3]
    e[:, 3:] = rotation_vector(target[:, :3, :3] @ np.swapaxes(T[:, :3, :3], 1, 2))
    return e


def masked_errors(e: Array, weights: Array) -> tuple[Array, Array]:
    """Position and rotation error norms over the axes with a nonzero weight.

    >>> masked_errors(np.array([[3.0, 4.0, 1.0, 0.1, 0.0, 0.0]]),
    ...               np.array([1, 1, 0, 1, 1, 1.0]))
    (array([5.]), array([0.1]))
    """
    used = weights > 0
    return (np.linalg.norm(e[:, :3] * used[:3], axis=-1),
            np.linalg.norm(e[:, 3:] * used[3:], axis=-1))
