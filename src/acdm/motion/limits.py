"""Joint limits of a motion (range, speed, acceleration, torque) and the check of a
sampled motion against them, sample by sample.

A ratio is what a sample uses of its limit: ``|q̇| / q̇max``, ``|q̈| / q̈max``,
``|τ| / τmax`` and, for the range, ``|q − mid| / half-range`` (1 on a range end). A
motion is within its limits when every ratio is at most ``1 + RTOL``.

>>> lim = MotionLimits.of([-1.0], [1.0], velocity=[2.0], acceleration=[4.0])
>>> check = check_motion(lim, [[0.5]], [[1.0]], [[-8.0]])
>>> check.worst, check.kind, check.ok
(2.0, 'ddq', False)
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from acdm.dynamics.ratings import effort_limits
from acdm.dynamics.speed import accel_limits, speed_limits
from acdm.errors import ModelError
from acdm.kinematics.limits import JointLimit

__all__ = ["RTOL", "LimitCheck", "MotionLimits", "check_motion"]

F64 = NDArray[np.float64]

#: Rounding allowed past a limit (relative).
RTOL = 1e-9
KINDS: tuple[str, ...] = ("q", "dq", "ddq", "tau")


def _positive(values: ArrayLike | None, dof: int, what: str) -> F64:
    if values is None:
        return np.full(dof, math.inf)
    arr = np.broadcast_to(np.asarray(values, dtype=np.float64), (dof,)).copy()
    if not np.all(arr > 0) or np.any(np.isnan(arr)):
        raise ModelError(f"{what} limits must be positive (inf where unknown), got "
                         f"{arr.tolist()}")
    return arr


@dataclass(frozen=True, eq=False)
class MotionLimits:
    """What every sample of a motion must keep to, per joint (``inf`` where unknown).

    Attributes:
        lower: ``(dof,)`` lowest joint values (rad; robot length unit for D joints).
        upper: ``(dof,)`` highest joint values.
        velocity: ``(dof,)`` largest ``|q̇|`` (rad/s; unit/s).
        acceleration: ``(dof,)`` largest ``|q̈|`` (rad/s²; unit/s²).
        torque: ``(dof,)`` largest ``|τ|`` (N·m; N for D joints).
    """

    lower: F64
    upper: F64
    velocity: F64
    acceleration: F64
    torque: F64

    @property
    def dof(self) -> int:
        """Number of joints."""
        return int(self.lower.shape[0])

    @classmethod
    def of(cls, lower: ArrayLike, upper: ArrayLike, *, velocity: ArrayLike | None = None,
           acceleration: ArrayLike | None = None,
           torque: ArrayLike | None = None) -> MotionLimits:
        """Limits from arrays (one value for all joints, or one per joint; ``None``:
        unknown, ``inf``).

        Raises:
            ModelError: Shapes that do not match, a range with ``lower ≥ upper``, a
                limit that is not positive.
        """
        lo = np.asarray(lower, dtype=np.float64).ravel()
        hi = np.asarray(upper, dtype=np.float64).ravel()
        if lo.shape != hi.shape or lo.size == 0 or not np.all(lo < hi) or not (
                np.all(np.isfinite(lo)) and np.all(np.isfinite(hi))):
            raise ModelError(f"joint ranges must be finite with lower < upper, got lower "
                             f"{lo.tolist()} and upper {hi.tolist()}")
        n = lo.size
        return cls(lo, hi, _positive(velocity, n, "velocity"),
                   _positive(acceleration, n, "acceleration"), _positive(torque, n, "torque"))

    @classmethod
    def from_joint_limits(cls, limits: Sequence[JointLimit], *,
                          acceleration: ArrayLike | None = None,
                          effort: Literal["peak", "rated"] = "peak") -> MotionLimits:
        """Limits of a robot's joints (``robot.limits``): ranges, speeds, the ``effort``
        torques (``inf`` where unknown) and ``acceleration`` (default: each joint reaches
        its top speed in :data:`acdm.dynamics.speed.DEFAULT_RAMP_S`)."""
        torque = np.nan_to_num(effort_limits(limits, effort), nan=math.inf)
        return cls.of([lim.lower for lim in limits], [lim.upper for lim in limits],
                      velocity=speed_limits(limits),
                      acceleration=accel_limits(limits, acceleration), torque=torque)

    def scaled(self, velocity: float = 1.0, acceleration: float = 1.0,
               torque: float = 1.0) -> MotionLimits:
        """The same ranges with the other limits multiplied by the factors given."""
        return MotionLimits(self.lower, self.upper, self.velocity * velocity,
                            self.acceleration * acceleration, self.torque * torque)


@dataclass(frozen=True)
class LimitCheck:
    """The largest ratio of each kind over every sample and joint (0 for a kind not
    checked), and where the largest of all is.

    Attributes:
        ratios: ``{"q": …, "dq": …, "ddq": …, "tau": …}``.
        kind: The kind of the largest ratio.
        sample: Its sample index.
        joint: Its joint index.
    """

    ratios: dict[str, float]
    kind: str
    sample: int
    joint: int

    @property
    def worst(self) -> float:
        """The largest ratio of all."""
        return self.ratios[self.kind]

    @property
    def ok(self) -> bool:
        """Every sample is within every limit (to :data:`RTOL`)."""
        return self.worst <= 1 + RTOL


def _ratios(values: F64, limit: F64) -> F64:
    with np.errstate(divide="ignore", invalid="ignore"):
        out: F64 = np.where(np.isfinite(limit), np.abs(values) / limit, 0.0)
    return out


def check_motion(limits: MotionLimits, q: ArrayLike, dq: ArrayLike, ddq: ArrayLike,
                 tau: ArrayLike | None = None) -> LimitCheck:
    """Check ``(N, dof)`` samples against ``limits`` (``tau=None``: torques unchecked)."""
    arrays = [np.atleast_2d(np.asarray(a, dtype=np.float64)) for a in (q, dq, ddq)]
    mid, half = (limits.upper + limits.lower) / 2, (limits.upper - limits.lower) / 2
    per_kind = {"q": np.abs(arrays[0] - mid) / half,
                "dq": _ratios(arrays[1], limits.velocity),
                "ddq": _ratios(arrays[2], limits.acceleration)}
    if tau is not None:
        per_kind["tau"] = _ratios(np.atleast_2d(np.asarray(tau, dtype=np.float64)),
                                  limits.torque)
    ratios = {k: 0.0 for k in KINDS}
    best = ("q", 0, 0)
    for kind, r in per_kind.items():
        if r.shape != arrays[0].shape:
            raise ModelError(f"{kind} must have the shape of q {arrays[0].shape}, got "
                             f"{r.shape}")
        if r.size == 0:
            continue
        i, j = np.unravel_index(int(np.argmax(r)), r.shape)
        ratios[kind] = float(r[i, j])
        if ratios[kind] > ratios[best[0]]:
            best = (kind, int(i), int(j))
    return LimitCheck(ratios, *best)
