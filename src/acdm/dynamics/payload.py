"""Payload: reading a mass from text, and the largest payload a pose can hold.

Joint torques are linear in the payload mass ``m`` (at a fixed centre):
``τ(m) = τ₀ + m·τ₁``, with ``τ₀`` the robot's own gravity torque and ``τ₁`` the torque
per kg of payload. So the largest payload that keeps every joint within its rating is
found exactly, joint by joint: the masses with ``|τ₀ + m·τ₁| ≤ limit`` form an
interval, the answer is the end of the intersection of these intervals that contains
``m = 0`` (the payload *capacity*: every mass from 0 up to it is fine). When the robot
exceeds a rating already without payload the capacity is ``None``; when no joint's
torque depends on the payload (e.g. a payload on a vertical axis line; torques below
:data:`ZERO_PER_KG` per kg count as zero) it is ``inf``.
Joints with unknown ratings do not limit the result and are listed.
"""

from __future__ import annotations

import math
import re
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from acdm.dynamics.bodies import BodyModel
from acdm.dynamics.gravity import gravload, payload_gravload
from acdm.errors import ModelError, quote
from acdm.kinematics.limits import JointLimit

__all__ = ["ZERO_PER_KG", "MaxPayload", "capacity", "max_payload", "parse_mass"]

#: A payload torque below this (N·m or N per kg; a lever of about 1e-11 m) is rounding
#: error of a payload on a joint axis, and counts as zero.
ZERO_PER_KG = 1e-10

_MASS = re.compile(r"^\s*(\d+(?:\.\d*)?|\.\d+)(?:[eE]([+-]?\d{1,3}))?\s*(kg|g)?\s*$")


def parse_mass(text: str) -> float:
    """A mass in kg from ``"5kg"``, ``"5 kg"``, ``"500 g"`` or ``"5"`` (kg).

    Raises:
        ModelError: not a non-negative number with an optional unit ``kg`` or ``g``.

    >>> parse_mass("5kg"), parse_mass("500 g"), parse_mass("2.5"), parse_mass("1e3 g")
    (5.0, 0.5, 2.5, 1.0)
    >>> parse_mass("-1 kg")
    Traceback (most recent call last):
    ...
    acdm.errors.ModelError: payload mass '-1 kg' is not valid: write a number >= 0 with an \
optional unit kg or g, e.g. '5kg', '5 kg', '500 g' or '5' (kg)
    """
    match = _MASS.match(text) if isinstance(text, str) and len(text) <= 64 else None
    if match is None:
        raise ModelError(f"payload mass {quote(text)} is not valid: write a number >= 0 with an "
                         "optional unit kg or g, e.g. '5kg', '5 kg', '500 g' or '5' (kg)")
    value = float(match.group(1) + (f"e{match.group(2)}" if match.group(2) else ""))
    value = value / 1000 if match.group(3) == "g" else value
    if not math.isfinite(value):
        raise ModelError(f"payload mass {quote(text)} is too large")
    return value


def capacity(tau0: ArrayLike, tau1: ArrayLike,
             limits: Sequence[float | None]) -> tuple[float | None, int | None]:
    """The largest ``m ≥ 0`` with ``|τ₀ + m·τ₁| ≤ limit`` for all joints up to it.

    Returns:
        ``(mass, joint)``: the capacity (kg; ``inf`` if unbounded, ``None`` if ``m = 0``
        already fails) and the index of the limiting joint (``None`` when unbounded or
        failing at 0).

    >>> capacity([10.0, 0.0], [2.0, 1.0], [30.0, 100.0])
    (10.0, 0)
    >>> capacity([-10.0], [2.0], [30.0])  # the payload first unloads the joint
    (20.0, 0)
    """
    a = np.asarray(tau0, dtype=np.float64)
    b = np.asarray(tau1, dtype=np.float64)
    best, joint = math.inf, None
    for j, limit in enumerate(limits):
        if limit is None:
            continue
        if abs(a[j]) > limit:
            return None, None
        if abs(b[j]) <= ZERO_PER_KG:
            continue
        m = ((limit if b[j] > 0 else -limit) - a[j]) / b[j]  # where τ reaches ±limit
        if m < best:
            best, joint = float(m), j
    return best, joint


@dataclass(frozen=True)
class MaxPayload:
    """Payload capacity at a pose (or the smallest over a set of poses).

    Attributes:
        rated: Largest payload (kg) keeping every joint within its rated torque;
            ``inf`` if unbounded, ``None`` if the robot exceeds a rating unloaded.
        peak: The same against the peak torques.
        rated_joint: Name of the joint that limits :attr:`rated`.
        peak_joint: Name of the joint that limits :attr:`peak`.
        rated_pose: Index of the limiting pose (0 for a single pose).
        peak_pose: Index of the pose limiting :attr:`peak`.
        com: The payload centre used (tool frame, robot length unit).
        unknown: Joints whose ratings are unknown (they do not limit the result).
    """

    rated: float | None
    peak: float | None
    rated_joint: str | None
    peak_joint: str | None
    rated_pose: int | None
    peak_pose: int | None
    com: tuple[float, float, float]
    unknown: tuple[str, ...] = ()

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready fields (an unbounded capacity is ``null`` with ``*_unbounded``)."""
        def kg(v: float | None) -> float | None:
            return None if v is None or math.isinf(v) else v

        return {"rated_kg": kg(self.rated), "peak_kg": kg(self.peak),
                "rated_unbounded": self.rated is not None and math.isinf(self.rated),
                "peak_unbounded": self.peak is not None and math.isinf(self.peak),
                "rated_joint": self.rated_joint, "peak_joint": self.peak_joint,
                "rated_pose": self.rated_pose, "peak_pose": self.peak_pose,
                "com": list(self.com), "unknown": list(self.unknown)}


def _over_poses(tau0: NDArray[np.float64], tau1: NDArray[np.float64],
                limits: Sequence[float | None]) -> tuple[float | None, int | None, int | None]:
    best = math.inf
    joint = pose = None
    for k in range(tau0.shape[0]):
        m, j = capacity(tau0[k], tau1[k], limits)
        if m is None:
            return None, None, k
        if pose is None or m < best:
            best, joint, pose = m, j, k
    return best, joint, pose


def max_payload(bm: BodyModel, limits: Sequence[JointLimit], q: ArrayLike,
                com: Sequence[float] = (0.0, 0.0, 0.0), *,
                end_effector: str | int | None = None,
                gravity: ArrayLike | None = None) -> MaxPayload:
    """The largest payload at ``com`` (tool frame) for a pose or the worst of many.

    Args:
        bm: The body model (``robot.bodies``).
        limits: The joint limits (``robot.limits``).
        q: One pose ``(dof,)`` or a set ``(N, dof)``.
        com: Payload centre in the tool frame, robot length unit.
        end_effector: For a tree, the end effector carrying the payload.
        gravity: Gravity in the base frame, m/s².

    >>> import acdm
    >>> robot = acdm.load({"name": "arm", "expression": "R1_2 · L2",
    ...     "base": {"rpy": ["pi/2", 0, 0]},
    ...     "modules": {"R1": {"type": "Type3"}, "L2": {"type": "Link100"}}})
    >>> cap = max_payload(robot.bodies, robot.limits, [0.0])
    >>> cap.rated_joint, round(cap.rated, 1), cap.peak > cap.rated
    ('R1', 69.8, True)
    """
    if len(com) != 3:
        raise ModelError(f"payload centre must be 3 numbers (tool frame), got {quote(com)}")
    centre = (float(com[0]), float(com[1]), float(com[2]))
    qa = np.atleast_2d(np.asarray(q, dtype=np.float64))
    tau0 = np.atleast_2d(gravload(bm, qa, gravity=gravity))
    tau1 = np.atleast_2d(payload_gravload(bm, qa, centre, end_effector, gravity))
    names = [lim.name for lim in limits]
    rated, rj, rp = _over_poses(tau0, tau1, [lim.rated_effort for lim in limits])
    peak, pj, pp = _over_poses(tau0, tau1, [lim.peak_effort for lim in limits])
    unknown = tuple(lim.name for lim in limits if lim.rated_effort is None)
    return MaxPayload(rated, peak, None if rj is None else names[rj],
                      None if pj is None else names[pj], rp, pp, centre, unknown)
