"""Cartesian straight-line motion: tool position along a line, orientation by slerp,
joint values by inverse kinematics sample by sample.

The path is ``p(s) = p₀ + s·(p₁ − p₀)``, ``R(s) = slerp(R₀, R₁, s)``, with ``s(t)`` a
unit quintic or trapezoidal profile (:func:`acdm.motion.trajectory.unit_profile`).
Each sample's IK starts from the previous sample's solution (the first from the
given seed), so the joints follow one continuous branch. The first sample whose IK
fails ends the trajectory: the samples before it are kept and the failure is
reported with its index, time and reason.

Timing: unless a duration is given, a coarse pass (:data:`COARSE_SAMPLES` samples of
``s``) estimates ``dq/ds`` along the path, and the duration is set so that the
fastest joint just reaches its speed limit (``q̇ = dq/ds · ṡ``, and ``ṡ`` scales as
``1/T``); the sampled trajectory is then checked and, where its peak speed ratio is
above 1 or below :data:`RETIME_LOW`, rescaled and solved again (at most
:data:`MAX_RETIMES` times). Joint speeds and accelerations of a Cartesian trajectory
are finite differences (second order) of the IK samples in time. The IK runs without
random restarts, so that a failure is not papered over by a jump to another branch.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray
from tqdm import tqdm

from acdm.dynamics.speed import Profile, check_profile, speed_limits
from acdm.errors import ModelError
from acdm.kinematics.limits import JointLimit
from acdm.kinematics.transforms import is_rotation
from acdm.motion.trajectory import JointTrajectory, sample_times, unit_profile

__all__ = ["COARSE_SAMPLES", "MAX_RETIMES", "CartesianPath", "IKOutcome", "ctraj",
           "interpolate_poses", "matrix_to_quaternion", "quaternion_to_matrix", "slerp"]

F64 = NDArray[np.float64]

#: Samples of the coarse pass that estimates the duration.
COARSE_SAMPLES = 41
#: Times the duration may be rescaled after checking the sampled speeds.
MAX_RETIMES = 3
#: The sampled peak speed ratio aimed at when rescaling, and the lowest accepted.
RETIME_TARGET = 0.999
RETIME_LOW = 0.95


class IKOutcome(Protocol):
    """What an IK solve returns (:class:`acdm.ik.result.IKResult` fits)."""

    @property
    def q(self) -> F64: ...

    @property
    def success(self) -> bool: ...

    @property
    def reason(self) -> str: ...


IKSolve = Callable[[F64, F64], IKOutcome]
"""``solve(T, q_seed) -> outcome``: IK of one 4×4 target from a seed."""


def matrix_to_quaternion(R: ArrayLike) -> F64:
    """Unit quaternion ``(w, x, y, z)`` (``w ≥ 0``) of rotation(s) ``(..., 3, 3)``.

    >>> matrix_to_quaternion(np.eye(3)).tolist()
    [1.0, 0.0, 0.0, 0.0]
    """
    M = np.asarray(R, dtype=np.float64)[..., :3, :3]
    m00, m11, m22 = M[..., 0, 0], M[..., 1, 1], M[..., 2, 2]
    cands = np.stack([
        np.stack([1 + m00 + m11 + m22, M[..., 2, 1] - M[..., 1, 2],
                  M[..., 0, 2] - M[..., 2, 0], M[..., 1, 0] - M[..., 0, 1]], -1),
        np.stack([M[..., 2, 1] - M[..., 1, 2], 1 + m00 - m11 - m22,
                  M[..., 0, 1] + M[..., 1, 0], M[..., 0, 2] + M[..., 2, 0]], -1),
        np.stack([M[..., 0, 2] - M[..., 2, 0], M[..., 0, 1] + M[..., 1, 0],
                  1 - m00 + m11 - m22, M[..., 1, 2] + M[..., 2, 1]], -1),
        np.stack([M[..., 1, 0] - M[..., 0, 1], M[..., 0, 2] + M[..., 2, 0],
                  M[..., 1, 2] + M[..., 2, 1], 1 - m00 - m11 + m22], -1),
    ], -2)  # row k: 4·q·q_k; the largest diagonal entry is the best conditioned
    diag = np.stack([1 + m00 + m11 + m22, 1 + m00 - m11 - m22, 1 - m00 + m11 - m22,
                     1 - m00 - m11 + m22], -1)
    best = np.argmax(diag, axis=-1)
    q = np.take_along_axis(cands, best[..., None, None], axis=-2)[..., 0, :]
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    out: F64 = np.where(q[..., :1] < 0, -q, q)
    return out


def quaternion_to_matrix(q: ArrayLike) -> F64:
    """Rotation matrices ``(..., 3, 3)`` of quaternions ``(..., 4)`` ``(w, x, y, z)``.

    >>> R = quaternion_to_matrix([0.0, 0.0, 0.0, 1.0])   # half a turn about z
    >>> np.round(R, 12).tolist()
    [[-1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, 1.0]]
    """
    a = np.asarray(q, dtype=np.float64)
    a = a / np.linalg.norm(a, axis=-1, keepdims=True)
    w, x, y, z = a[..., 0], a[..., 1], a[..., 2], a[..., 3]
    rows = [[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]]
    return np.stack([np.stack(r, -1) for r in rows], -2)


def slerp(R0: ArrayLike, R1: ArrayLike, s: ArrayLike) -> F64:
    """Rotations from ``R0`` (``s = 0``) to ``R1`` (``s = 1``) at constant angular
    speed about a fixed axis (the shorter way): ``(len(s), 3, 3)``.

    >>> from acdm.kinematics.transforms import rotz
    >>> R = slerp(np.eye(3), rotz(1.0)[:3, :3], [0.5])
    >>> bool(np.allclose(R[0], rotz(0.5)[:3, :3]))
    True
    """
    q0, q1 = matrix_to_quaternion(R0), matrix_to_quaternion(R1)
    dot = float(np.dot(q0, q1))
    if dot < 0:
        q1, dot = -q1, -dot
    ss = np.asarray(s, dtype=np.float64)[:, None]
    angle = math.acos(min(1.0, dot))
    if angle < 1e-12:
        q = (1 - ss) * q0 + ss * q1
    else:
        q = (np.sin((1 - ss) * angle) * q0 + np.sin(ss * angle) * q1) / math.sin(angle)
    return quaternion_to_matrix(q)


def _check_pose(T: ArrayLike, what: str) -> F64:
    M = np.asarray(T, dtype=np.float64)
    if M.shape != (4, 4) or not np.all(np.isfinite(M)) or not is_rotation(M, tol=1e-6):
        raise ModelError(f"{what} must be a 4×4 rigid transform (orthonormal rotation, "
                         f"finite), got shape {M.shape}")
    return M


def interpolate_poses(T0: ArrayLike, T1: ArrayLike, s: ArrayLike) -> F64:
    """Poses along the straight line: position linear in ``s``, orientation slerp.

    >>> from acdm.kinematics.transforms import trans
    >>> P = interpolate_poses(np.eye(4), trans(10, 0, 0), [0.0, 0.5, 1.0])
    >>> P[:, 0, 3].tolist()
    [0.0, 5.0, 10.0]
    """
    A, B = _check_pose(T0, "start pose"), _check_pose(T1, "goal pose")
    ss = np.asarray(s, dtype=np.float64)
    out = np.zeros((ss.shape[0], 4, 4))
    out[:, :3, :3] = slerp(A[:3, :3], B[:3, :3], ss)
    out[:, :3, 3] = A[:3, 3] + ss[:, None] * (B[:3, 3] - A[:3, 3])
    out[:, 3, 3] = 1.0
    return out


@dataclass(frozen=True)
class CartesianPath:
    """A solved straight-line motion.

    Attributes:
        trajectory: The joint trajectory of the solved samples (all of them when
            :attr:`failed_at` is ``None``).
        targets: ``(N, 4, 4)`` target tool poses of *all* samples (robot length unit).
        times: ``(N,)`` times of all samples, s.
        failed_at: Index of the first sample whose IK failed, or ``None``.
        reason: Why it failed (the IK's reason), ``""`` when it did not.
    """

    trajectory: JointTrajectory
    targets: F64
    times: F64
    failed_at: int | None
    reason: str

    @property
    def failed_time(self) -> float | None:
        """Time (s) of the first failing sample, ``None`` when every sample was solved."""
        return None if self.failed_at is None else float(self.times[self.failed_at])

    @property
    def ok(self) -> bool:
        """True when every sample was solved."""
        return self.failed_at is None


def _solve(solve: IKSolve, targets: F64, seed: F64, bar: bool,
           desc: str) -> tuple[list[F64], int | None, str]:
    qs: list[F64] = []
    q = seed
    for k in tqdm(range(targets.shape[0]), desc=desc, disable=not bar, leave=False,
                  unit="sample"):
        result = solve(targets[k], q)
        if not result.success:
            return qs, k, result.reason
        q = np.asarray(result.q, dtype=np.float64)
        qs.append(q)
    return qs, None, ""


def _estimate_duration(limits: Sequence[JointLimit], qs: list[F64], s: F64,
                       profile: Profile) -> float:
    """The duration at which the fastest joint just reaches its limit, from ``dq/ds``
    of the coarse samples along the profile's ``ṡ`` (speeds scale as ``1/T``)."""
    if len(qs) < 2:
        return 0.0
    q = np.array(qs)
    mid = (s[1:len(qs)] + s[:len(qs) - 1]) / 2
    dqds = np.abs(np.diff(q, axis=0)) / np.diff(s[:len(qs)])[:, None]
    tt = np.linspace(0.0, 1.0, 10 * COARSE_SAMPLES)
    su, sdu, _ = unit_profile(profile, tt, 1.0)
    v = speed_limits(limits)
    worst = 0.0
    for j in range(q.shape[1]):
        if np.isfinite(v[j]):
            rate = np.interp(su, mid, dqds[:, j]) * sdu / v[j]
            worst = max(worst, float(rate.max()))
    return worst


def ctraj(solve: IKSolve, limits: Sequence[JointLimit], T0: ArrayLike, T1: ArrayLike,
          seed: ArrayLike, *, profile: Profile = "quintic", rate: float = 100.0,
          duration: float | None = None, progress: bool = False) -> CartesianPath:
    """A straight-line tool motion from pose ``T0`` to ``T1``, solved by IK.

    Args:
        solve: IK of one target from a seed (e.g. ``lambda T, q: robot.ikine(T, q0=q)``).
        limits: The joint limits (speeds for the timing).
        T0: Start pose (4×4, base frame, robot length unit).
        T1: Goal pose.
        seed: Joint values to start the first IK from (e.g. the start configuration).
        profile: Profile of the path parameter: ``"quintic"`` or ``"trapezoidal"``.
        rate: Samples per second (at least).
        duration: Duration in s; ``None``: estimated from the joint speed limits.
        progress: Show a progress bar (stderr).
    """
    check_profile(profile)
    A, B = _check_pose(T0, "start pose"), _check_pose(T1, "goal pose")
    q_seed = np.asarray(seed, dtype=np.float64)
    if q_seed.shape != (len(limits),):
        raise ModelError(f"the IK seed needs {len(limits)} joint values, got {q_seed.shape}")
    T = duration
    if T is None:
        s_coarse = np.linspace(0.0, 1.0, COARSE_SAMPLES)
        qs, _, _ = _solve(solve, interpolate_poses(A, B, s_coarse), q_seed, progress,
                          "timing")
        T = _estimate_duration(limits, qs, s_coarse, profile)
        if T == 0 and not np.allclose(A, B, rtol=0, atol=1e-12):
            T = 1.0  # no speed limits known: one second
    for attempt in range(MAX_RETIMES + 1):
        t = sample_times(T, rate)
        s, _, _ = unit_profile(profile, t, T)
        targets = interpolate_poses(A, B, s)
        qs, failed, reason = _solve(solve, targets, q_seed, progress, "IK")
        traj = _differentiate(t[:len(qs)], qs, len(limits), profile)
        if duration is not None or failed is not None or attempt == MAX_RETIMES:
            break
        v = speed_limits(limits)
        ratio = float(np.where(np.isfinite(v), np.abs(traj.qd) / v, 0.0).max(initial=0.0))
        if RETIME_LOW <= ratio <= 1.0 or ratio == 0:
            break
        T = T * ratio / RETIME_TARGET
    return CartesianPath(traj, targets, t, failed, reason)


def _differentiate(t: F64, qs: list[F64], dof: int, profile: str) -> JointTrajectory:
    q = np.array(qs, dtype=np.float64).reshape(len(qs), dof)
    qd: F64 = np.zeros_like(q)
    qdd: F64 = np.zeros_like(q)
    if len(qs) >= 3:
        qd = np.asarray(np.gradient(q, t, axis=0, edge_order=2), dtype=np.float64)
        qdd = np.asarray(np.gradient(qd, t, axis=0, edge_order=2), dtype=np.float64)
    elif len(qs) == 2:
        qd = np.repeat((q[1:] - q[:1]) / (t[1] - t[0]), 2, axis=0)
    return JointTrajectory(t, q, qd, qdd, f"cartesian/{profile}")
