"""Compiled geometric Jacobians (base-frame axes) over a chain's packed parameters.

Arguments and return value as in :mod:`acdm.kinematics.kernels.fk_kernel`. Joint ``j`` fills the
column of ``J`` that is its column in ``q`` (so a tree's joints off the branch give zero
columns). Rows are ``v`` (tool-origin velocity, length unit) then ``ω``:
``[z × (p_e − o); z]`` for an R joint and ``[z; 0]`` for a D joint, with ``z`` and ``o``
the z axis and origin of the frame just before the joint.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from acdm.kinematics.kernels.fk_kernel import compose, q_ok, rows_ok, turn
from acdm.kinematics.kernels.jit import BOOL, F1, F2, F3, jit, jit_callee
from acdm.kinematics.kernels.trig import cos_sin

__all__ = ["fk_jacobian", "jac_batch", "jac_one"]

Array = NDArray[np.float64]


@jit_callee
def fk_jacobian(params: Array, q: Array, T: Array, J: Array) -> None:
    """Pose ``T`` ``(4, 4)`` and Jacobian ``J`` ``(6, dof)`` at ``q`` ``(dof,)``."""
    n = int(params[0])
    o = 2 + 2 * n
    if n < J.shape[1]:  # joints off the branch: zero columns
        J[:, :] = 0.0
    r00, r01, r02, px = params[o], params[o + 1], params[o + 2], params[o + 3]
    r10, r11, r12, py = params[o + 4], params[o + 5], params[o + 6], params[o + 7]
    r20, r21, r22, pz = params[o + 8], params[o + 9], params[o + 10], params[o + 11]
    for j in range(n + 1):
        if j > 0:
            r00, r01, r02, px, r10, r11, r12, py, r20, r21, r22, pz = compose(
                r00, r01, r02, px, r10, r11, r12, py, r20, r21, r22, pz,
                params[o + 16 * j: o + 16 * j + 12])
        if j < n:
            k = int(params[2 + n + j])
            # Park the axis and its point in the column; finished once p_e is known.
            J[0, k], J[1, k], J[2, k] = px, py, pz
            J[3, k], J[4, k], J[5, k] = r02, r12, r22
            v = q[k]
            if params[2 + j] == 0.0:
                cs, sn = cos_sin(v)
                r00, r01, r10, r11, r20, r21 = turn(r00, r01, r10, r11, r20, r21, cs, sn)
            else:
                px += v * r02
                py += v * r12
                pz += v * r22
    for j in range(n):
        k = int(params[2 + n + j])
        zx, zy, zz = J[3, k], J[4, k], J[5, k]
        if params[2 + j] == 0.0:
            dx, dy, dz = px - J[0, k], py - J[1, k], pz - J[2, k]
            J[0, k] = zy * dz - zz * dy
            J[1, k] = zz * dx - zx * dz
            J[2, k] = zx * dy - zy * dx
        else:
            J[0, k], J[1, k], J[2, k] = zx, zy, zz
            J[3, k], J[4, k], J[5, k] = 0.0, 0.0, 0.0
    T[0, 0], T[0, 1], T[0, 2], T[0, 3] = r00, r01, r02, px
    T[1, 0], T[1, 1], T[1, 2], T[1, 3] = r10, r11, r12, py
    T[2, 0], T[2, 1], T[2, 2], T[2, 3] = r20, r21, r22, pz
    T[3, 0], T[3, 1], T[3, 2], T[3, 3] = 0.0, 0.0, 0.0, 1.0


@jit(BOOL(F1, F1, F1, F2))
def jac_one(params: Array, bounds: Array, q: Array, J: Array) -> bool:
    """One Jacobian: ``q`` ``(dof,)`` → ``J`` ``(6, dof)``."""
    if not q_ok(params, bounds, q):
        return False
    T = np.empty((4, 4))
    fk_jacobian(params, q, T, J)
    return True


@jit(BOOL(F1, F1, F2, F3))
def jac_batch(params: Array, bounds: Array, q: Array, J: Array) -> bool:
    """A batch on one core: ``q`` ``(N, dof)`` → ``J`` ``(N, 6, dof)``."""
    if not rows_ok(params, bounds, q):
        return False
    T = np.empty((4, 4))
    for i in range(q.shape[0]):
        fk_jacobian(params, q[i], T, J[i])
    return True
