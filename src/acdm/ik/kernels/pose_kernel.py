"""One IK call end to end in compiled code: the checks, the solve and the final check by
forward kinematics that :func:`acdm.ik.batch.solve` does around the solver, for a single
target (:func:`acdm.ik.single.ikine_fast`).

Stages, as in :mod:`acdm.ik.batch`: the target must be a rigid transform
(:func:`acdm.ik.options.check_targets`), within the reach bound (``_beyond_reach``);
the start is ``q0`` brought into the ranges (:func:`acdm.ik.ranges.wrap`) or a draw; the solver runs
(:func:`acdm.ik.kernels.lm_kernel.solve_target`); rotary answers move by whole turns next to
the start (``_near``); success is decided on the returned ``q`` by the model's forward
kinematics (the kernel behind :meth:`acdm.robot.Robot.fkine`) and the joint limits.

``stats`` gets ``[status, converged, iterations, restarts]`` with status 0 (success),
1 (a verified failure), 2 (not a rigid transform) or 3 (beyond the reach bound); for
2 and 3 nothing else is written and the caller takes the general path, which words the
reason.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from acdm.ik.kernels.lm_kernel import CFG_SIZE, _rotation_vector, _wrap, solve_target
from acdm.kinematics.kernels.fk_kernel import fk_pose
from acdm.kinematics.kernels.jit import F1, F2, I1, U1, jit

__all__ = ["solve_pose"]

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]
UArray = NDArray[np.uint64]


@jit(None)
def _is_rigid(T: Array, tol: float) -> bool:
    for r in range(4):
        for c in range(4):
            if not math.isfinite(T[r, c]):
                return False
    for c in range(4):
        if abs(T[3, c] - (1.0 if c == 3 else 0.0)) > tol:
            return False
    for a in range(3):
        for b in range(3):
            d = T[0, a] * T[0, b] + T[1, a] * T[1, b] + T[2, a] * T[2, b]
            if abs(d - (1.0 if a == b else 0.0)) > tol:
                return False
    det = (T[0, 0] * (T[1, 1] * T[2, 2] - T[1, 2] * T[2, 1])
           - T[0, 1] * (T[1, 0] * T[2, 2] - T[1, 2] * T[2, 0])
           + T[0, 2] * (T[1, 0] * T[2, 1] - T[1, 1] * T[2, 0]))
    return bool(det > 0)


@jit(None)
def _solve(ikp: Array, lower: Array, upper: Array, weights: Array, cfg: Array,
           icfg: IntArray, words: UArray, target: Array, q0: Array, fparams: Array,
           qlo: Array, qhi: Array, qrev: Array, joints: Array, extra: Array, q_out: Array,
           res: Array, stats: IntArray) -> None:
    n = joints.shape[0]
    if not _is_rigid(target, extra[5]):
        stats[0] = 2
        return
    if weights[0] > 0 and weights[1] > 0 and weights[2] > 0:
        d0, d1, d2 = target[0, 3] - extra[2], target[1, 3] - extra[3], target[2, 3] - extra[4]
        if math.sqrt(d0 * d0 + d1 * d1 + d2 * d2) > extra[1] * (1 + 1e-9) + cfg[0]:
            stats[0] = 3
            return
    for j in range(q_out.shape[0]):
        q_out[j] = _wrap(q0[j] if icfg[4] else 0.0, qlo[j], qhi[j], qrev[j] > 0)
    start, centre = np.empty(n), np.empty(n)
    for j in range(n):
        start[j] = q_out[int(joints[j])]
        centre[j] = start[j] if icfg[4] else 0.5 * (lower[j] + upper[j])
    scale, jscale = np.empty(6), np.empty(n)
    for k in range(6):
        scale[k] = (1.0 / extra[0] if k < 3 else 1.0) * math.sqrt(weights[k])
    for j in range(n):
        jscale[j] = 1.0 if ikp[2 + j] == 0.0 else extra[0]
    qb = np.empty(n)
    solve_target(ikp, lower, upper, scale, jscale, weights, cfg, icfg, words, target, start,
                 0, qb, stats[1:])
    turn = 2 * np.pi
    for j in range(n):
        moved = qb[j] + np.rint((centre[j] - qb[j]) / turn) * turn
        if ikp[2 + j] == 0.0 and lower[j] <= moved <= upper[j]:
            qb[j] = moved
        q_out[int(joints[j])] = qb[j]
    T = np.empty((4, 4))
    fk_pose(fparams, q_out, T)
    e, M = np.empty(6), np.empty((3, 3))
    for r in range(3):
        e[r] = target[r, 3] - T[r, 3]
        for c in range(3):
            M[r, c] = target[r, 0] * T[c, 0] + target[r, 1] * T[c, 1] + target[r, 2] * T[c, 2]
    _rotation_vector(M, e)
    ep, er = 0.0, 0.0
    for k in range(3):
        ep += e[k] * e[k] if weights[k] > 0 else 0.0
        er += e[k + 3] * e[k + 3] if weights[k + 3] > 0 else 0.0
    res[0], res[1] = math.sqrt(ep), math.sqrt(er)
    inside = True
    for j in range(q_out.shape[0]):
        if not qlo[j] <= q_out[j] <= qhi[j]:
            inside = False
    stats[0] = 0 if inside and res[0] <= cfg[0] and res[1] <= cfg[1] else 1


@jit((F1, F1, F1, F1, I1, U1, F2, F1, F1))
def solve_pose(blob: Array, ikp: Array, fparams: Array, cfg: Array, icfg: IntArray,
               words: UArray, target: Array, q0: Array, out: Array) -> None:
    """Solve one target (see the module docstring); few arguments, as each costs time
    to pass.

    Args:
        blob: ``[lower (n), upper (n), qlo (dof), qhi (dof), rotary (dof), joints (n),
            length_scale, reach, origin (3), rotation tolerance]``: the branch's limits,
            the robot's limits and joint kinds (1 rotary, 0 prismatic), the branch's
            columns in the full q, and the reach bound.
        ikp: Packed parameters of the branch alone (columns 0…n−1).
        fparams: Packed parameters of the branch in the full model (FK of the full q).
        cfg: The settings of :func:`acdm.ik.kernels.lm_kernel.solve_target`
            (:data:`~acdm.ik.kernels.lm_kernel.CFG_SIZE`), then the 6 mask weights.
        icfg: As for :func:`acdm.ik.kernels.lm_kernel.solve_target` (``icfg[4]``: q0 given).
        words: The seed as 32-bit words.
        target: ``(4, 4)``.
        q0: ``(dof,)`` the full start (read when ``icfg[4]``).
        out: ``(dof + 6,)``: the answer q, then ``err_pos, err_rot`` and the four
            ``stats`` of the module docstring.
    """
    n, dof = int(ikp[0]), int(fparams[1])
    lower, upper = blob[:n], blob[n:2 * n]
    qlo, qhi = blob[2 * n:2 * n + dof], blob[2 * n + dof:2 * n + 2 * dof]
    qrev = blob[2 * n + 2 * dof:2 * n + 3 * dof]
    joints = blob[2 * n + 3 * dof:3 * n + 3 * dof]
    extra = blob[3 * n + 3 * dof:]
    weights = cfg[CFG_SIZE:CFG_SIZE + 6]
    q_out, res = out[:dof], out[dof:dof + 2]
    stats = np.zeros(4, dtype=np.int64)
    _solve(ikp, lower, upper, weights, cfg, icfg, words, target, q0, fparams, qlo, qhi,
           qrev, joints, extra, q_out, res, stats)
    for k in range(4):
        out[dof + 2 + k] = stats[k]
