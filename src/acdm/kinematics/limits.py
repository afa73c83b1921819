"""Joint limits from the module types, in the robot's units, and the check of joint
values against their ranges (``check_limits=`` of ``fkine`` and friends).

>>> limits = (JointLimit("R1", "R", -3.0, 3.0, None, None, None, True),)
>>> try:
...     check_ranges(RangeCheck.of(limits, "mm"), [100.0], "error")
... except JointLimitError as error:
...     print(error)
joint values outside the modules' ranges: R1 = 100 rad (range -3 to 3 rad); pass \
check_limits="ignore" to compute anyway
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from functools import cached_property
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from acdm.algebra.ast import Kind
from acdm.description import RobotDescription
from acdm.errors import JointLimitError, JointLimitWarning, ModelError, quote
from acdm.exact import MAX_INPUT
from acdm.kinematics.model import length_factor

__all__ = ["CHECK_LIMITS", "DEFAULT_RANGE_R", "CheckLimits", "JointLimit", "RangeCheck",
           "RangeGate", "check_ranges", "joint_limits"]

#: What ``check_limits=`` does with joint values outside a module's range: ``"warn"``
#: (the library's default: compute, and warn once per call with a
#: :class:`~acdm.errors.JointLimitWarning`), ``"error"`` (raise
#: :class:`~acdm.errors.JointLimitError`) or ``"ignore"``.
CheckLimits = Literal["warn", "error", "ignore"]
CHECK_LIMITS: tuple[str, ...] = ("warn", "error", "ignore")
#: Rounding allowed past a range end (relative to the range's size, at least 1e-9).
_SLACK = 1e-9
_SHOWN = 3

#: Range assumed for a rotary joint whose module type is unknown (kinematics-only
#: instance), rad: one full turn either way, the built-in modules' range.
DEFAULT_RANGE_R = (-2 * math.pi, 2 * math.pi)
#: Range assumed for a displacement joint with unknown type, in metres (converted).
DEFAULT_RANGE_D_M = (0.0, 1.0)


@dataclass(frozen=True)
class JointLimit:
    """Limits of one joint.

    Attributes:
        name: Instance name.
        kind: ``"R"`` or ``"D"``.
        lower: Lowest value (rad for R, robot length unit for D).
        upper: Highest value.
        max_speed: Highest speed (rad/s or length unit/s), ``None`` when unknown.
        rated_effort: Rated torque (N·m) or force (N), ``None`` when unknown.
        peak_effort: Peak torque (N·m) or force (N), ``None`` when unknown.
        known: False when the instance has no module type and defaults were used.
        range_known: The range comes from the module type or the robot file (not a
            default): closed-chain FK and IK enforce it on passive joints.
    """

    name: str
    kind: str
    lower: float
    upper: float
    max_speed: float | None
    rated_effort: float | None
    peak_effort: float | None
    known: bool
    range_known: bool = False


def joint_limits(description: RobotDescription) -> tuple[JointLimit, ...]:
    """The limits of every joint, in joint order."""
    out = []
    unit = description.units.length
    for inst in description.instances:
        if not inst.is_joint:
            continue
        mt = inst.module_type
        given = None if inst.range is None else (float(inst.range[0]), float(inst.range[1]))
        if mt is None or not mt.joints:
            if inst.kind is Kind.R:
                lo, hi = DEFAULT_RANGE_R
            else:
                f = float(length_factor("m", unit))
                lo, hi = DEFAULT_RANGE_D_M[0] * f, DEFAULT_RANGE_D_M[1] * f
            lo, hi = given or (lo, hi)
            out.append(JointLimit(inst.name, inst.kind.value, lo, hi, None, None, None, False,
                                  given is not None))
            continue
        joints = mt.in_length_unit(unit).joints
        for name, j in zip(inst.joint_names, joints, strict=True):
            assert j.kind is not None
            # a robot file's 'range' replaces the type's (single-joint modules only)
            lo, hi = given if given is not None else (float(j.lower), float(j.upper))
            out.append(JointLimit(name, j.kind.value, lo, hi, j.max_speed, j.rated_effort,
                                  j.peak_effort, True, True))
    return tuple(out)


@dataclass(frozen=True)
class RangeCheck:
    """The joint ranges of a robot, ready to check joint vectors against.

    A joint whose module type is unknown (a kinematics-only instance) has an assumed
    range and is not checked against it; every joint value is checked against
    :data:`acdm.exact.MAX_INPUT` in every mode: with the inputs bounded, every result
    (poses, Jacobians, torques) is a finite number, so no result needs checking.

    Attributes:
        limits: The joint limits, in joint order.
        unit: The robot's length unit (for the message about D joints).
        lower, upper: The ranges with a little slack for rounding
            (``±MAX_INPUT`` where the range is unknown).
        bound_lower, bound_upper: ``±MAX_INPUT`` for every joint (what
            ``check_limits="ignore"`` checks).
    """

    limits: tuple[JointLimit, ...]
    unit: str
    lower: tuple[float, ...]
    upper: tuple[float, ...]
    bound_lower: tuple[float, ...]
    bound_upper: tuple[float, ...]

    @classmethod
    def of(cls, limits: tuple[JointLimit, ...], unit: str) -> RangeCheck:
        """The check of ``limits`` (from :func:`joint_limits`)."""
        lower, upper = [], []
        for lim in limits:
            slack = _SLACK * max(1.0, lim.upper - lim.lower)
            lower.append(max(lim.lower - slack, -MAX_INPUT) if lim.known else -MAX_INPUT)
            upper.append(min(lim.upper + slack, MAX_INPUT) if lim.known else MAX_INPUT)
        n = len(limits)
        return cls(limits, unit, tuple(lower), tuple(upper), (-MAX_INPUT,) * n,
                   (MAX_INPUT,) * n)

    def gate(self, mode: CheckLimits) -> RangeGate:
        """The check for ``mode`` in the form the kinematics kernels take.

        Raises:
            ModelError: An unknown ``mode``.
        """
        found = self.gates.get(mode)
        if found is None:
            check_ranges(self, (), mode)  # raises the error that names the modes
            raise AssertionError(f"internal: no range gate for {quote(mode)}")
        return found

    @cached_property
    def gates(self) -> dict[str, RangeGate]:
        """One :class:`RangeGate` per mode of :data:`CHECK_LIMITS` (made once)."""
        both = np.array(self.lower + self.upper)
        free = np.array(self.bound_lower + self.bound_upper)
        return {"warn": RangeGate(self, "warn", both), "error": RangeGate(self, "error", both),
                "ignore": RangeGate(self, "ignore", free)}


@dataclass(frozen=True, eq=False)
class RangeGate:
    """A :class:`RangeCheck` in one mode, as the compiled kernels check it.

    The kernels compare every joint value with ``bounds`` as they read it (a comparison
    a joint, instead of a Python loop before the call); only when one is outside does
    :meth:`report` run, to warn or raise as :func:`check_ranges` does.

    Attributes:
        check: The robot's ranges.
        mode: What to do with a value outside its range (:data:`CheckLimits`).
        bounds: ``(2·dof,)`` the lowest values of the joints, then the highest (the
            ranges with their slack, or ``±MAX_INPUT`` with ``"ignore"``).
    """

    check: RangeCheck
    mode: CheckLimits
    bounds: NDArray[np.float64]

    def report(self, q: ArrayLike) -> None:
        """Warn or raise for ``q`` as :func:`check_ranges` in this mode (called from
        the kinematics, four frames below the user's call)."""
        check_ranges(self.check, q, self.mode, stacklevel=6)

def _describe(check: RangeCheck, q: np.ndarray, mask: np.ndarray) -> str:
    """Which joints are out of range, by how much, and (for a batch) how often."""
    flat_mask = mask.reshape(-1, mask.shape[-1])
    rows = np.nonzero(flat_mask.any(axis=1))[0]
    flat = q.reshape(-1, q.shape[-1])
    first = flat[rows[0]]
    bad = np.nonzero(flat_mask[rows[0]])[0]
    parts = []
    for j in bad[:_SHOWN]:
        lim = check.limits[j]
        unit = "rad" if lim.kind == "R" else check.unit
        parts.append(f"{lim.name} = {first[j]:.6g} {unit} (range {lim.lower:.6g} to "
                     f"{lim.upper:.6g} {unit})")
    text = ", ".join(parts)
    if len(bad) > _SHOWN:
        text += f" and {len(bad) - _SHOWN} more joints"
    if q.ndim > 1:
        text += f" in {len(rows)} of {flat.shape[0]} joint vectors (first: row {rows[0]})"
    return text


def check_ranges(check: RangeCheck, q: ArrayLike, mode: CheckLimits, *,
                 stacklevel: int = 3) -> None:
    """Compare ``q`` with the ranges: warn once, raise, or nothing (``mode``); and refuse,
    in every mode, a value above :data:`acdm.exact.MAX_INPUT` in magnitude.

    Args:
        check: The robot's :class:`RangeCheck`.
        q: Joint values ``(dof,)`` or ``(N, dof)`` (rad for R, length unit for D).
            Anything else (a wrong shape, text) is left to the computation to report.
        mode: See :data:`CheckLimits`.
        stacklevel: Of the warning (3: the caller of the function calling this one).

    Raises:
        JointLimitError: With ``mode="error"``, when a value is outside its range.
        ModelError: A value above ``MAX_INPUT``, or an unknown ``mode``.
    """
    if mode == "warn" or mode == "error":
        lower, upper = check.lower, check.upper
    elif mode == "ignore":
        lower, upper = check.bound_lower, check.bound_upper
    else:
        raise ModelError(f"check_limits must be one of {', '.join(map(repr, CHECK_LIMITS))}, "
                         f"got {quote(mode)}")
    if type(q) is np.ndarray and q.ndim == 1:  # the common case: a short loop, no arrays
        values = q.tolist()
        if len(values) == len(lower):
            for v, lo, hi in zip(values, lower, upper):  # noqa: B905 - lengths checked
                if not lo <= v <= hi:
                    break
            else:
                return
    try:
        arr = np.asarray(q, dtype=np.float64)
    except OverflowError:
        raise ModelError("joint values must be finite numbers; one is too large for a float "
                         f"(at most {MAX_INPUT:g} in magnitude is accepted)") from None
    except (TypeError, ValueError):
        return  # text, ragged lists: the computation reports them
    if arr.ndim not in (1, 2) or arr.shape[-1] != len(lower) or not np.isfinite(arr).all():
        return  # the computation reports a wrong shape or a value that is not finite
    mask = (arr < np.asarray(lower)) | (arr > np.asarray(upper))
    if not bool(mask.any()):
        return
    huge = np.abs(arr) > MAX_INPUT
    if bool(huge.any()):
        raise ModelError("joint values too large: " + _describe(check, arr, huge)
                         + f"; acdm takes joint values up to {MAX_INPUT:.0e} in magnitude")
    if mode == "ignore":
        return
    message = "joint values outside the modules' ranges: " + _describe(check, arr, mask)
    if mode == "error":
        raise JointLimitError(message + '; pass check_limits="ignore" to compute anyway')
    warnings.warn(JointLimitWarning(message, '; the result is computed anyway '
                                    '(check_limits="error" refuses, "ignore" is silent)'),
                  stacklevel=stacklevel)
