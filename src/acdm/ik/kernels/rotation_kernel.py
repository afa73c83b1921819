"""The rotation vector of a 3×3 rotation, compiled (shared by the solver kernels and the
closed forms' check by forward kinematics)."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from acdm.ik.kernels.linked import jit_helper

__all__ = ["rotation_vector_into"]

Array = NDArray[np.float64]


@jit_helper
def rotation_vector_into(M: Array, out: Array) -> None:
    """``out[3:6]`` = rotation vector of the 3×3 ``M``
    (:func:`acdm.ik.error.rotation_vector`)."""
    a0, a1, a2 = M[2, 1] - M[1, 2], M[0, 2] - M[2, 0], M[1, 0] - M[0, 1]
    s2 = math.sqrt(a0 * a0 + a1 * a1 + a2 * a2)
    c2 = M[0, 0] + M[1, 1] + M[2, 2] - 1.0
    theta = math.atan2(s2, c2)
    factor = theta / s2 if s2 > 1e-300 else 0.5
    out[3], out[4], out[5] = a0 * factor, a1 * factor, a2 * factor
    if c2 < -1.0:  # θ > 2π/3: the axis from the symmetric part
        cf = min(max(c2 / 2.0, -1.0), 1.0)
        i = 0
        best = M[0, 0] - cf
        for k in range(1, 3):
            if M[k, k] - cf > best:
                best, i = M[k, k] - cf, k
        col0 = 0.5 * (M[0, i] + M[i, 0]) - (cf if i == 0 else 0.0)
        col1 = 0.5 * (M[1, i] + M[i, 1]) - (cf if i == 1 else 0.0)
        col2 = 0.5 * (M[2, i] + M[i, 2]) - (cf if i == 2 else 0.0)
        norm = math.sqrt(col0 * col0 + col1 * col1 + col2 * col2)
        k0, k1, k2 = col0 / norm, col1 / norm, col2 / norm
        sign = -1.0 if k0 * a0 + k1 * a1 + k2 * a2 < 0 else 1.0
        out[3], out[4], out[5] = k0 * sign * theta, k1 * sign * theta, k2 * sign * theta
