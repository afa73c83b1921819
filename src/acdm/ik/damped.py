"""The damped least-squares step, the math every Levenberg–Marquardt loop of acdm shares:
serial inverse kinematics (:mod:`acdm.ik.lm`, and its compiled twin in
:mod:`acdm.ik.kernels.lm_kernel`) and the loop-closure and pose equations of closed
chains (:mod:`acdm.ik.newton`).

For a Jacobian ``J`` (``m × n``), an error ``e`` and a damping ``λ > 0`` the step is
``dx = (JᵀJ + λI)⁻¹ Jᵀe``, solved in the smaller of the two spaces: in joint space when
``n ≤ m``, else as ``Jᵀ(JJᵀ + λI)⁻¹e`` (the same vector; redundant robots and
underdetermined loop systems). ``λ > 0`` makes both systems positive definite; a
singular one (``λ = 0`` on a rank-deficient ``J``) falls back to least squares.

>>> J = np.array([[[1.0, 0.0], [0.0, 2.0]]])
>>> damped_solve(J, np.array([[1.0, 2.0]]), np.array([0.0])).tolist()
[[1.0, 1.0]]
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

__all__ = ["damped_solve"]

Array = NDArray[np.float64]


def damped_solve(J: Array, e: Array, lam: Array) -> Array:
    """``(JᵀJ + λI)⁻¹ Jᵀe`` for a batch.

    Args:
        J: ``(M, m, n)`` Jacobians.
        e: ``(M, m)`` errors.
        lam: ``(M,)`` dampings (≥ 0).

    Returns:
        ``(M, n)`` steps.
    """
    m, n = J.shape[-2], J.shape[-1]
    Jt = np.swapaxes(J, 1, 2)
    if n <= m:
        H = Jt @ J + lam[:, None, None] * np.eye(n)
        rhs = Jt @ e[:, :, None]
        try:
            out: Array = np.linalg.solve(H, rhs)[:, :, 0].astype(np.float64)
        except np.linalg.LinAlgError:
            out = np.stack([np.linalg.lstsq(h, r, rcond=None)[0][:, 0]
                            for h, r in zip(H, rhs, strict=True)])
        return out
    A = J @ Jt + lam[:, None, None] * np.eye(m)
    try:
        y = np.linalg.solve(A, e[:, :, None])
    except np.linalg.LinAlgError:
        y = np.stack([np.linalg.lstsq(a, r[:, None], rcond=None)[0]
                      for a, r in zip(A, e, strict=True)])
    task: Array = (Jt @ y)[:, :, 0]
    return task
