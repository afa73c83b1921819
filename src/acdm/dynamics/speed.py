"""Speed limits: the fastest point-to-point motion, and bounds on the tool speed.

Joint speed limits come from the module types (the paper's Table 1 gives rpm;
:class:`~acdm.kinematics.limits.JointLimit` holds rad/s, or length unit/s for D).
The catalog gives no acceleration limit; the default assumed here is that a joint
reaches its maximum speed in :data:`DEFAULT_RAMP_S` seconds.

Fastest time of a move ``Δq`` per joint (the slowest joint decides; every other joint
is slowed down to the same duration):

- quintic (``s = 10τ³ − 15τ⁴ + 6τ⁵``, peak speed ``15/8·Δq/T``): ``T = 15/8·|Δq|/v``;
  when an acceleration limit is given also ``T ≥ sqrt(10/√3·|Δq|/a)``
  (peak acceleration ``10/√3·Δq/T²``);
- trapezoidal with speed ``v`` and acceleration ``a``: ``T = |Δq|/v + v/a`` when
  ``|Δq| ≥ v²/a``, else (triangular) ``T = 2·sqrt(|Δq|/a)``.

A joint whose speed is unknown does not limit the time.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from acdm.errors import ModelError, quote
from acdm.kinematics.jacobian import jacob0
from acdm.kinematics.limits import JointLimit
from acdm.kinematics.model import KinematicModel

__all__ = ["DEFAULT_RAMP_S", "QUINTIC_PEAK_ACCEL", "QUINTIC_PEAK_SPEED", "Profile",
           "ToolSpeedBound", "accel_limits", "fastest_time", "joint_min_times",
           "speed_limits", "tool_speed_bound"]

Profile = Literal["quintic", "trapezoidal"]
PROFILES: tuple[Profile, ...] = ("quintic", "trapezoidal")

#: Default acceleration assumption: each joint reaches its maximum speed in this time, s.
DEFAULT_RAMP_S = 0.5
#: Peak speed of the quintic profile, times ``Δq / T``.
QUINTIC_PEAK_SPEED = 15 / 8
#: Peak acceleration of the quintic profile, times ``Δq / T²``.
QUINTIC_PEAK_ACCEL = 10 / math.sqrt(3)

F64 = NDArray[np.float64]


def speed_limits(limits: Sequence[JointLimit]) -> F64:
    """Maximum speed per joint (rad/s; length unit/s for D), ``inf`` where unknown."""
    return np.array([math.inf if lim.max_speed is None else lim.max_speed for lim in limits])


def accel_limits(limits: Sequence[JointLimit], accel: ArrayLike | None = None) -> F64:
    """Acceleration limit per joint (rad/s²; length unit/s² for D).

    Args:
        limits: The joint limits.
        accel: One value for every joint, or one per joint; ``None``: the maximum
            speed divided by :data:`DEFAULT_RAMP_S` (``inf`` where the speed is unknown).

    >>> from acdm.kinematics.limits import JointLimit
    >>> accel_limits([JointLimit("R1", "R", -3.0, 3.0, 2.0, None, None, True)]).tolist()
    [4.0]
    """
    if accel is None:
        return speed_limits(limits) / DEFAULT_RAMP_S
    a = np.broadcast_to(np.asarray(accel, dtype=np.float64), (len(limits),)).copy()
    if not np.all(a > 0):
        raise ModelError(f"acceleration limits must be positive, got {quote(accel)}")
    return a


def _delta(limits: Sequence[JointLimit], q0: ArrayLike, q1: ArrayLike) -> F64:
    a = np.asarray(q0, dtype=np.float64)
    b = np.asarray(q1, dtype=np.float64)
    n = len(limits)
    if a.shape != (n,) or b.shape != (n,) or not (np.all(np.isfinite(a))
                                                  and np.all(np.isfinite(b))):
        raise ModelError(f"start and goal must be {n} finite joint values each, got shapes "
                         f"{a.shape} and {b.shape}")
    delta: F64 = np.abs(b - a)
    # a subnormal move (below 2.2e-308) has too few significant bits for any timing
    # formula (its square roots underflow to 0): it does not move
    delta[delta < np.finfo(np.float64).tiny] = 0.0
    return delta


def check_profile(profile: str) -> Profile:
    """``profile`` if it is a known profile name, else a clear error."""
    if profile not in PROFILES:
        raise ModelError(f"unknown profile {quote(profile)}; valid: {', '.join(PROFILES)}")
    return profile


def joint_min_times(limits: Sequence[JointLimit], q0: ArrayLike, q1: ArrayLike,
                    profile: Profile = "quintic", accel: ArrayLike | None = None) -> F64:
    """The fastest time of each joint's own move (s); 0 for a joint that does not move
    or has no speed limit.

    >>> from acdm.kinematics.limits import JointLimit
    >>> lim = [JointLimit("R1", "R", -3.0, 3.0, 1.0, None, None, True)]
    >>> joint_min_times(lim, [0.0], [2.0]).tolist()            # 15/8 · 2 / 1
    [3.75]
    >>> joint_min_times(lim, [0.0], [2.0], "trapezoidal").tolist()  # 2/1 + 1/2
    [2.5]
    """
    check_profile(profile)
    d = _delta(limits, q0, q1)
    v = speed_limits(limits)
    out = np.zeros(len(limits))
    if profile == "quintic":
        moving = (d > 0) & np.isfinite(v)
        out[moving] = QUINTIC_PEAK_SPEED * d[moving] / v[moving]
        if accel is not None:
            a = accel_limits(limits, accel)
            out = np.maximum(out, np.sqrt(QUINTIC_PEAK_ACCEL * d / a))
        return out
    a = accel_limits(limits, accel)
    for j in range(len(limits)):
        if d[j] == 0 or not (math.isfinite(v[j]) or math.isfinite(a[j])):
            continue
        if not math.isfinite(a[j]):
            out[j] = d[j] / v[j]
        elif d[j] >= v[j] ** 2 / a[j]:
            out[j] = d[j] / v[j] + v[j] / a[j]
        else:
            out[j] = 2 * math.sqrt(d[j] / a[j])
    return out


def fastest_time(limits: Sequence[JointLimit], q0: ArrayLike, q1: ArrayLike,
                 profile: Profile = "quintic", accel: ArrayLike | None = None) -> float:
    """The fastest feasible duration (s) of a point-to-point move: the slowest joint's.

    Raises:
        ModelError: the move is not zero but no moving joint has a speed limit.

    >>> from acdm.kinematics.limits import JointLimit
    >>> lims = [JointLimit(n, "R", -3.0, 3.0, v, None, None, True)
    ...         for n, v in (("R1", 1.0), ("R2", 4.0))]
    >>> fastest_time(lims, [0.0, 0.0], [1.0, 3.0])  # R1: 15/8, R2: 15/8 · 3/4
    1.875
    """
    times = joint_min_times(limits, q0, q1, profile, accel)
    d = _delta(limits, q0, q1)
    if np.any(d > 0) and not np.any(times > 0):
        raise ModelError("no moving joint has a known speed limit; give the duration")
    return float(times.max(initial=0.0))


@dataclass(frozen=True)
class ToolSpeedBound:
    """Upper bounds on the tool's speed from the joint speed limits.

    With ``J`` the base-frame Jacobian, ``‖v‖ ≤ Σ_i ‖J_v,i‖·q̇max_i`` (triangle
    inequality; reached only when all columns line up) and likewise for ``ω``.

    Attributes:
        linear: Bound on the tool-origin speed, m/s (one per pose).
        angular: Bound on the tool's angular speed, rad/s (one per pose).
        unknown: Joints with unknown speed that move the tool (the bounds ignore them).
    """

    linear: F64
    angular: F64
    unknown: tuple[str, ...]


def tool_speed_bound(model: KinematicModel, limits: Sequence[JointLimit], q: ArrayLike,
                     end_effector: str | int | None = None) -> ToolSpeedBound:
    """Bounds on the tool speed at a pose ``(dof,)`` (floats in the arrays' single
    entry) or along a path ``(N, dof)``.

    >>> from acdm.kinematics import Fixed, Revolute
    >>> from acdm.kinematics.model import Segment, Branch
    >>> from acdm.kinematics.limits import JointLimit
    >>> m = KinematicModel((Segment("R1", (Revolute(), Fixed(xyz=(500, 0, 0))), 0, None),),
    ...                    (Branch("R1", (0,)),), (), (), "mm")
    >>> bound = tool_speed_bound(m, [JointLimit("R1", "R", -3.0, 3.0, 2.0, None, None, True)],
    ...                          [0.0])
    >>> float(bound.linear[0]), float(bound.angular[0])   # 0.5 m · 2 rad/s
    (1.0, 2.0)
    """
    from acdm.kinematics.model import length_factor

    J = jacob0(model, q, end_effector)
    if J.ndim == 2:
        J = J[None]
    v = speed_limits(limits)
    known = np.isfinite(v)
    vk = np.where(known, v, 0.0)
    metres = float(length_factor(model.length_unit, "m"))
    lin = np.linalg.norm(J[:, :3, :], axis=1) * metres  # m per unit of q
    ang = np.linalg.norm(J[:, 3:, :], axis=1)
    moving = (np.linalg.norm(J, axis=1) > 0).any(axis=0)
    unknown = tuple(lim.name for lim, k, mv in zip(limits, known, moving, strict=True)
                    if not k and mv)
    return ToolSpeedBound(lin @ vk, ang @ vk, unknown)
