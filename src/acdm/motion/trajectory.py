"""Joint-space point-to-point trajectories: quintic and trapezoidal profiles.

Both profiles are monotone between the start and the goal, so a trajectory whose end
points are inside the joint ranges stays inside them. Unless a duration is given, the
duration is the fastest feasible one (:func:`acdm.dynamics.speed.fastest_time`): the
slowest joint moves at its speed limit, every other joint is slowed to the same
duration.

- ``quintic``: ``q(t) = q₀ + Δq·(10τ³ − 15τ⁴ + 6τ⁵)``, ``τ = t/T`` (zero speed and
  acceleration at both ends; a straight line in joint space).
- ``trapezoidal``: per joint, constant acceleration ``a`` (the joint's acceleration
  limit), cruise, constant deceleration; the cruise speed is chosen so that the joint
  arrives at ``T``. A joint that cannot arrive in ``T`` at its acceleration limit (a
  duration given shorter than the fastest) gets a triangular profile with the
  acceleration it needs, which the speed and acceleration checks then report.

Samples are evenly spaced from 0 to ``T`` inclusive, at least ``rate`` per second.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from acdm.dynamics.speed import Profile, accel_limits, check_profile, fastest_time
from acdm.errors import ModelError
from acdm.kinematics.limits import JointLimit

__all__ = ["MAX_SAMPLES", "JointTrajectory", "jtraj", "quintic", "sample_times",
           "trapezoid", "unit_profile"]

F64 = NDArray[np.float64]

#: Most samples a trajectory may have (guards against a huge rate × duration).
MAX_SAMPLES = 200_000


@dataclass(frozen=True)
class JointTrajectory:
    """Sampled joint motion.

    Attributes:
        t: ``(N,)`` sample times, s.
        q: ``(N, dof)`` joint values (rad; robot length unit for D).
        qd: ``(N, dof)`` joint speeds (per s).
        qdd: ``(N, dof)`` joint accelerations (per s²).
        profile: ``"quintic"``, ``"trapezoidal"`` (or ``"cartesian/..."``).
    """

    t: F64
    q: F64
    qd: F64
    qdd: F64
    profile: str

    @property
    def duration(self) -> float:
        """The last sample time, s."""
        return float(self.t[-1])

    def __len__(self) -> int:
        return int(self.t.shape[0])


def sample_times(duration: float, rate: float) -> F64:
    """Evenly spaced times ``0 … duration`` (inclusive), spacing ≤ ``1/rate``.

    >>> sample_times(1.0, 4).tolist()
    [0.0, 0.25, 0.5, 0.75, 1.0]
    >>> sample_times(0.0, 100).tolist()
    [0.0]
    """
    if not (isinstance(rate, int | float) and math.isfinite(rate) and rate > 0):
        raise ModelError(f"sample rate must be a positive number of Hz, got {rate!r}")
    if not (math.isfinite(duration) and duration >= 0):
        raise ModelError(f"duration must be a finite number of seconds >= 0, got {duration!r}")
    if duration == 0:
        return np.zeros(1)
    count = math.ceil(duration * rate - 1e-9) + 1
    if count > MAX_SAMPLES:
        raise ModelError(f"{count} samples ({duration:g} s at {rate:g} Hz) is more than "
                         f"{MAX_SAMPLES}; lower the rate")
    return np.linspace(0.0, duration, max(count, 2))


def quintic(t: F64, duration: float) -> tuple[F64, F64, F64]:
    """The unit quintic ``s, ṡ, s̈`` at times ``t`` for duration ``T`` (s from 0 to 1).

    >>> s, sd, sdd = quintic(np.array([0.0, 0.5, 1.0]), 1.0)
    >>> s.tolist(), sd.tolist(), (sdd + 0.0).tolist()
    ([0.0, 0.5, 1.0], [0.0, 1.875, 0.0], [0.0, 0.0, 0.0])
    """
    if duration == 0:
        return np.ones_like(t), np.zeros_like(t), np.zeros_like(t)
    x = np.clip(t / duration, 0.0, 1.0)
    s = x**3 * (10 - 15 * x + 6 * x**2)
    sd = 30 * x**2 * (1 - x) ** 2 / duration
    sdd = 60 * x * (1 - x) * (1 - 2 * x) / duration / duration
    return s, sd, sdd


def trapezoid(t: F64, distance: float, duration: float, blend: float) -> tuple[F64, F64, F64]:
    """A trapezoidal move of ``distance`` (signed) in ``duration`` with acceleration
    phases of ``blend`` seconds (``0 < blend ≤ duration/2``): position offset, speed,
    acceleration at times ``t``.

    >>> x, v, a = trapezoid(np.array([0.0, 1.0, 2.0, 3.0]), 2.0, 3.0, 1.0)
    >>> x.tolist(), v.tolist(), a.tolist()
    ([0.0, 0.5, 1.5, 2.0], [0.0, 1.0, 1.0, 0.0], [1.0, 0.0, 0.0, -1.0])
    """
    if duration == 0 or distance == 0:
        return np.full_like(t, distance), np.zeros_like(t), np.zeros_like(t)
    tc = np.clip(t, 0.0, duration)
    v = distance / (duration - blend)
    a = v / blend
    up, down = tc < blend, tc > duration - blend
    x = np.where(up, a * tc**2 / 2,
                 np.where(down, distance - a * (duration - tc) ** 2 / 2,
                          a * blend**2 / 2 + v * (tc - blend)))
    speed = np.where(up, a * tc, np.where(down, a * (duration - tc), v))
    accel = np.where(up, a, np.where(down, -a, 0.0))
    return x, speed, accel


def _blend(distance: float, duration: float, accel: float) -> float:
    """Blend time of a trapezoid covering ``|distance|`` in ``duration`` with ``accel``
    (``inf``: the usual one third of the duration); ``duration/2`` when ``accel`` is
    too low to arrive in time."""
    d = abs(distance)
    if not math.isfinite(accel):
        return duration / 3
    disc = accel**2 * duration**2 - 4 * accel * d
    if disc <= 0:
        return duration / 2
    blend = 2 * d / (accel * duration + math.sqrt(disc))  # = cruise speed / accel, stably
    return min(max(blend, duration * 1e-12), duration / 2)


def unit_profile(profile: Profile, t: F64, duration: float) -> tuple[F64, F64, F64]:
    """``s, ṡ, s̈`` of a unit move (``s: 0 → 1``) in ``duration``; the trapezoid
    accelerates for a third of the duration (peak ``ṡ = 1.5/T``)."""
    check_profile(profile)
    if profile == "quintic":
        return quintic(t, duration)
    return trapezoid(t, 1.0, duration, duration / 3)


def jtraj(limits: Sequence[JointLimit], q0: ArrayLike, q1: ArrayLike, *,
          profile: Profile = "quintic", rate: float = 100.0, duration: float | None = None,
          accel: ArrayLike | None = None) -> JointTrajectory:
    """A point-to-point joint trajectory from ``q0`` to ``q1``.

    Args:
        limits: The joint limits (``robot.limits``): speeds, and accelerations by
            :func:`~acdm.dynamics.speed.accel_limits`.
        q0: Start, ``(dof,)`` (rad; robot length unit for D).
        q1: Goal, ``(dof,)``.
        profile: ``"quintic"`` or ``"trapezoidal"``.
        rate: Samples per second (at least).
        duration: Duration in s; ``None``: the fastest feasible one.
        accel: Acceleration limit(s) (per joint or one for all); ``None``: the default
            of :func:`~acdm.dynamics.speed.accel_limits`. The quintic uses it only when
            given.

    >>> from acdm.kinematics.limits import JointLimit
    >>> lim = [JointLimit("R1", "R", -3.0, 3.0, 1.0, None, None, True)]
    >>> tr = jtraj(lim, [0.0], [1.0], rate=10)
    >>> tr.duration, float(abs(tr.qd).max()) <= 1.0
    (1.875, True)
    """
    check_profile(profile)
    a = np.asarray(q0, dtype=np.float64)
    b = np.asarray(q1, dtype=np.float64)
    T = fastest_time(limits, a, b, profile, accel) if duration is None else float(duration)
    if not (math.isfinite(T) and T >= 0):
        raise ModelError(f"duration must be a finite number of seconds >= 0, got {duration!r}")
    delta = b - a
    delta[np.abs(delta) < np.finfo(np.float64).tiny] = 0.0   # subnormal: no move (speed.py)
    if T == 0 and np.any(delta != 0):
        raise ModelError("a duration of 0 s cannot move the joints; give a positive duration")
    t = sample_times(T, rate)
    if profile == "quintic":
        s, sd, sdd = quintic(t, T)
        return JointTrajectory(t, a + s[:, None] * delta, sd[:, None] * delta,
                               sdd[:, None] * delta, profile)
    acc = accel_limits(limits, accel)
    cols = [trapezoid(t, float(delta[j]), T, _blend(float(delta[j]), T, float(acc[j])))
            for j in range(len(limits))]
    q = a + np.stack([c[0] for c in cols], axis=-1)
    return JointTrajectory(t, q, np.stack([c[1] for c in cols], axis=-1),
                           np.stack([c[2] for c in cols], axis=-1), profile)
