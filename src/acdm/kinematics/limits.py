"""Joint limits from the module types, in the robot's units."""

from __future__ import annotations

import math
from dataclasses import dataclass

from acdm.algebra.ast import Kind
from acdm.description import RobotDescription
from acdm.kinematics.model import length_factor

__all__ = ["DEFAULT_RANGE_R", "JointLimit", "joint_limits"]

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
