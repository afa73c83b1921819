"""The separating-axis test of two oriented boxes (Gottschalk's OBB test, as in Ericson,
*Real-Time Collision Detection*, 4.4.1), compiled; used on the shapes' bounding boxes
(:mod:`acdm.collision.kernel`) and on the boxes of convex parts
(:mod:`acdm.collision.gjk`).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from acdm.kinematics.kernels.jit import jit_numba_inline

__all__ = ["EPS", "separated"]

Array = NDArray[np.float64]
#: Added to every |rotation entry| of the OBB test (Ericson's epsilon).
EPS = 1e-9


@jit_numba_inline
def separated(W: Array, a: int, b: int, dx: float, dy: float, dz: float, A0: float,
               A1: float, A2: float, eb0: float, eb1: float, eb2: float, margin: float,
               eps: float) -> bool:
    """The separating-axis test of two boxes (half sizes ``A`` and ``eb``, axes the
    rotations of shapes ``a`` and ``b`` in ``W``, centres ``d`` apart): True when one of
    the 15 axes shows a gap larger than ``margin``. With ``eps > 0`` (Ericson's guard
    against near-parallel edges) a True is certain; with ``eps = 0`` and no axis
    separating, the boxes certainly intersect."""
    # R_ij = A_i · B_j (columns of the two rotations), Q_ij = |R_ij| + eps; t = d in A.
    a0, a1, a2, a4, a5, a6, a8, a9, a10 = (W[a, 0], W[a, 1], W[a, 2], W[a, 4], W[a, 5],
                                           W[a, 6], W[a, 8], W[a, 9], W[a, 10])
    b0, b1, b2, b4, b5, b6, b8, b9, b10 = (W[b, 0], W[b, 1], W[b, 2], W[b, 4], W[b, 5],
                                           W[b, 6], W[b, 8], W[b, 9], W[b, 10])
    R00, R01, R02 = a0 * b0 + a4 * b4 + a8 * b8, a0 * b1 + a4 * b5 + a8 * b9, \
        a0 * b2 + a4 * b6 + a8 * b10
    R10, R11, R12 = a1 * b0 + a5 * b4 + a9 * b8, a1 * b1 + a5 * b5 + a9 * b9, \
        a1 * b2 + a5 * b6 + a9 * b10
    R20, R21, R22 = a2 * b0 + a6 * b4 + a10 * b8, a2 * b1 + a6 * b5 + a10 * b9, \
        a2 * b2 + a6 * b6 + a10 * b10
    Q00, Q01, Q02 = abs(R00) + eps, abs(R01) + eps, abs(R02) + eps
    Q10, Q11, Q12 = abs(R10) + eps, abs(R11) + eps, abs(R12) + eps
    Q20, Q21, Q22 = abs(R20) + eps, abs(R21) + eps, abs(R22) + eps
    t0 = a0 * dx + a4 * dy + a8 * dz
    t1 = a1 * dx + a5 * dy + a9 * dz
    t2 = a2 * dx + a6 * dy + a10 * dz
    # A's axes, then B's.
    if abs(t0) > A0 + eb0 * Q00 + eb1 * Q01 + eb2 * Q02 + margin:
        return True
    if abs(t1) > A1 + eb0 * Q10 + eb1 * Q11 + eb2 * Q12 + margin:
        return True
    if abs(t2) > A2 + eb0 * Q20 + eb1 * Q21 + eb2 * Q22 + margin:
        return True
    if abs(t0 * R00 + t1 * R10 + t2 * R20) > A0 * Q00 + A1 * Q10 + A2 * Q20 + eb0 + margin:
        return True
    if abs(t0 * R01 + t1 * R11 + t2 * R21) > A0 * Q01 + A1 * Q11 + A2 * Q21 + eb1 + margin:
        return True
    if abs(t0 * R02 + t1 * R12 + t2 * R22) > A0 * Q02 + A1 * Q12 + A2 * Q22 + eb2 + margin:
        return True
    # The nine edge-edge axes A_i × B_j (not unit: a gap along them is at least as
    # large in space, so a separation found here is real).
    if abs(t2 * R10 - t1 * R20) > A1 * Q20 + A2 * Q10 + eb1 * Q02 + eb2 * Q01 + margin:
        return True
    if abs(t2 * R11 - t1 * R21) > A1 * Q21 + A2 * Q11 + eb0 * Q02 + eb2 * Q00 + margin:
        return True
    if abs(t2 * R12 - t1 * R22) > A1 * Q22 + A2 * Q12 + eb0 * Q01 + eb1 * Q00 + margin:
        return True
    if abs(t0 * R20 - t2 * R00) > A0 * Q20 + A2 * Q00 + eb1 * Q12 + eb2 * Q11 + margin:
        return True
    if abs(t0 * R21 - t2 * R01) > A0 * Q21 + A2 * Q01 + eb0 * Q12 + eb2 * Q10 + margin:
        return True
    if abs(t0 * R22 - t2 * R02) > A0 * Q22 + A2 * Q02 + eb0 * Q11 + eb1 * Q10 + margin:
        return True
    if abs(t1 * R00 - t0 * R10) > A0 * Q10 + A1 * Q00 + eb1 * Q22 + eb2 * Q21 + margin:
        return True
    if abs(t1 * R01 - t0 * R11) > A0 * Q11 + A1 * Q01 + eb0 * Q22 + eb2 * Q20 + margin:
        return True
    return bool(abs(t1 * R02 - t0 * R12) > A0 * Q12 + A1 * Q02 + eb0 * Q21 + eb1 * Q20
                + margin)
