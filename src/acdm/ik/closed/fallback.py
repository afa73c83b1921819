"""The numeric fallback of the task forms of ``ikine_all`` (a position, a pointing
task, joints held fixed) where no closed form applies: least squares from many
starts on the reduced chain, the union of what converged.

Written on :class:`~acdm.ik.closed.screws.ScrewChain` (not the robot's compiled IK)
because the compiled solvers know neither fixed joints nor a tool-axis task; scipy's
``least_squares`` does the iterations, with the exact Jacobian of the product of
exponentials: ``∂p/∂q_j = ω_j × (p − x_j)``, ``∂R/∂q_j = [ω_j]× R`` (R joints),
``∂p/∂q_j = ω_j`` (D joints). Every answer is flagged approximate by the caller.
"""

from __future__ import annotations

from typing import Literal, TypeAlias

import numpy as np
from numpy.typing import NDArray

from acdm.ik.closed.screws import ScrewChain, cross, rotation

__all__ = ["TaskKind", "numeric_union"]

Array = NDArray[np.float64]

TaskKind: TypeAlias = Literal["pose", "position", "pointing"]


def _fk_jacobian(s: ScrewChain, q: Array) -> tuple[Array, Array, Array]:
    """Tool pose ``T``, and the derivatives of its position ``(3, n)`` and of each
    column of its rotation ``(3, 3, n)``."""
    n = s.dof
    G = np.eye(4)
    omegas, xs = [], []
    for j in range(n):
        w = G[:3, :3] @ s.axes[j]
        x = G[:3, :3] @ s.points[j] + G[:3, 3]
        omegas.append(w)
        xs.append(x)
        step = np.eye(4)
        if s.revolute[j]:
            step[:3, :3] = rotation(s.axes[j], float(q[j]))
            step[:3, 3] = s.points[j] - step[:3, :3] @ s.points[j]
        else:
            step[:3, 3] = s.axes[j] * float(q[j])
        G = G @ step
    T = G @ s.M
    p, R = T[:3, 3], T[:3, :3]
    Jp, JR = np.zeros((3, n)), np.zeros((3, 3, n))
    for j in range(n):
        if s.revolute[j]:
            Jp[:, j] = cross(omegas[j], p - xs[j])
            for c in range(3):
                JR[:, c, j] = cross(omegas[j], R[:, c])
        else:
            Jp[:, j] = omegas[j]
    return T, Jp, JR


def numeric_union(s: ScrewChain, T: Array, kind: TaskKind, lower: Array, upper: Array,
                  starts: int, seed: int) -> list[Array]:
    """Converged least-squares solutions of ``s`` at the task of ``T`` from ``starts``
    random starts inside the ranges (±π where a range is unbounded or wider).

    Args:
        s: The chain (the joints still free).
        T: ``(4, 4)`` target (position only, or position and z axis, by ``kind``).
        kind: ``"pose"``, ``"position"`` or ``"pointing"`` (T's z axis).
        lower: ``(n,)`` lower limits; ``upper`` likewise.
        starts: How many starts.
        seed: Their seed.

    Returns:
        The solutions whose residual fell below 1e-10 (relative), unsorted, repeats kept.
    """
    from scipy.optimize import least_squares  # (imported here: 0.3–3 s, rarely needed)

    scale = s.length_scale
    pt, Rt = T[:3, 3], T[:3, :3]

    def parts(q: Array) -> tuple[Array, Array]:
        F, Jp, JR = _fk_jacobian(s, q)
        res = [(F[:3, 3] - pt) / scale]
        jac = [Jp / scale]
        if kind == "pose":
            res.append((F[:3, :3] - Rt).reshape(-1))
            jac.append(JR.reshape(9, -1))
        elif kind == "pointing":
            res.append(F[:3, 2] - Rt[:, 2])
            jac.append(JR[:, 2, :])
        return np.concatenate(res), np.vstack(jac)

    lo = np.where(np.isfinite(lower), lower, -np.inf)
    hi = np.where(np.isfinite(upper), upper, np.inf)
    draw_lo = np.maximum(lo, -np.pi)
    draw_hi = np.minimum(hi, np.pi)
    draw_hi = np.where(draw_hi > draw_lo, draw_hi, draw_lo)
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(starts):
        x0 = rng.uniform(draw_lo, draw_hi)
        r = least_squares(lambda q: parts(q)[0], x0, jac=lambda q: parts(q)[1],
                          bounds=(lo, hi), method="trf", xtol=1e-13, ftol=1e-13,
                          gtol=1e-13, max_nfev=60)
        if float(np.max(np.abs(r.fun))) <= 1e-10:
            out.append(np.asarray(r.x, dtype=np.float64))
    return out
