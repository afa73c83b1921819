"""Joint ranges and cone limits of a closed chain, as forward and inverse kinematics
enforce them.

- **Ranges.** Every joint whose range is known (from its module type, or a ``range``
  in the robot file's ``modules``; :attr:`~acdm.kinematics.limits.JointLimit.range_known`)
  must lie in ``[lower, upper]`` (to 1e-9). A rotary angle is coterminal: a passive
  angle outside its range is first moved by whole turns when that lands inside
  (:meth:`Limits.wrap`). Default ranges of kinematics-only joints are not enforced.
- **Cones.** A universal or spherical joint (a ``×`` group) whose first member has a
  ``cone`` limit (:class:`~acdm.description.ConeLimit`) must keep its axis within the
  half-angle of its rest direction: with ``R(q)`` the rotation from the group's mount
  frame to its output frame, the tilt is the angle between ``R(q) R(0)ᵀ a`` and ``a``
  (``a`` the cone axis in the mount frame); spinning about ``a`` is free.

An assembly that breaks a limit is reported with the reason (``"R4 = 3.1 rad outside
[-1.571, 1.571]"``), never returned as a valid one.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from acdm.algebra.ast import Cross, iter_nodes
from acdm.description import RobotDescription
from acdm.kinematics.chain import Chain
from acdm.kinematics.compiled import CompiledChain
from acdm.kinematics.limits import joint_limits
from acdm.parallel.model import ClosedChainModel

__all__ = ["LIMIT_TOL", "Cone", "Limits", "model_limits"]

Array = NDArray[np.float64]

LIMIT_TOL = 1e-9
"""How far (rad or length unit) a value may pass a limit by rounding."""


@dataclass(frozen=True, eq=False)
class Cone:
    """The cone limit of one ``×`` group.

    Attributes:
        names: The group's joint instances.
        joints: Their indices into ``q``.
        chain: Mount frame → output frame of the group (on ``q[joints]``).
        axis: Unit cone axis in the mount frame.
        half_angle: Largest tilt, rad.
        rest: ``R(0)``, the group's rotation at all joints zero.
    """

    names: tuple[str, ...]
    joints: tuple[int, ...]
    chain: CompiledChain
    axis: Array
    half_angle: float
    rest: Array

    def tilt(self, q: Array) -> float:
        """The tilt (rad) at joint values ``q`` (full vector)."""
        R = self.chain.end(q[list(self.joints)])[:3, :3]
        moved = R @ self.rest.T @ self.axis
        return math.acos(max(-1.0, min(1.0, float(moved @ self.axis))))


@dataclass(frozen=True, eq=False)
class Limits:
    """The enforced limits of a closed chain.

    Attributes:
        names: Joint names (``q`` order).
        kinds: ``"R"`` or ``"D"`` per joint.
        lower: ``(n,)`` lower limits (``-inf`` where not enforced).
        upper: ``(n,)`` upper limits (``inf`` where not enforced).
        cones: The cone limits.
        unit: The robot's length unit (for messages).
    """

    names: tuple[str, ...]
    kinds: tuple[str, ...]
    lower: Array
    upper: Array
    cones: tuple[Cone, ...]
    unit: str

    @property
    def any(self) -> bool:
        """Whether anything is enforced."""
        return bool(self.cones) or bool(np.any(np.isfinite(self.lower) | np.isfinite(self.upper)))

    def wrap(self, q: Array, joints: tuple[int, ...]) -> Array:
        """``q`` with each rotary joint of ``joints`` outside its range moved by whole
        turns into it, where one lands inside (the nearest such value)."""
        out = np.array(q, dtype=np.float64)
        for j in joints:
            lo, hi, v = self.lower[j], self.upper[j], out[j]
            if self.kinds[j] != "R" or lo - LIMIT_TOL <= v <= hi + LIMIT_TOL:
                continue
            if not (np.isfinite(lo) and np.isfinite(hi)):
                continue
            k = math.ceil((lo - LIMIT_TOL - v) / (2 * math.pi))
            if v + 2 * math.pi * k <= hi + LIMIT_TOL:
                out[j] = v + 2 * math.pi * k
        return out

    def violations(self, q: Array, joints: tuple[int, ...] | None = None) -> tuple[str, ...]:
        """Every broken limit, in words (empty: within every limit); ``joints``: only
        those joints' ranges and the cones of groups among them."""
        out = []
        chosen = set(range(len(q)) if joints is None else joints)
        for j, (lo, hi, v) in enumerate(zip(self.lower, self.upper, q, strict=True)):
            if j not in chosen:
                continue
            if v < lo - LIMIT_TOL or v > hi + LIMIT_TOL:
                unit = "rad" if self.kinds[j] == "R" else self.unit
                out.append(f"{self.names[j]} = {v:.4g} {unit} outside [{lo:.4g}, {hi:.4g}]")
        for cone in self.cones:
            if not chosen.issuperset(cone.joints):
                continue
            tilt = cone.tilt(q)
            if tilt > cone.half_angle + LIMIT_TOL:
                out.append(f"{' × '.join(cone.names)} tilts {math.degrees(tilt):.4g}° beyond "
                           f"its cone of {math.degrees(cone.half_angle):.4g}°")
        return tuple(out)


def _cones(description: RobotDescription, model: ClosedChainModel) -> tuple[Cone, ...]:
    by_name = {i.name: i for i in description.instances}
    index = {n: j for j, n in enumerate(description.joint_names)}
    out = []
    for node in iter_nodes(description.expression):
        if not isinstance(node, Cross):
            continue
        names = tuple(t.name for t in node.terms())
        cone = by_name[names[0]].cone
        if cone is None:
            continue
        for pm in model.pieces:
            segs = {g.instance: g for g in pm.model.segments}
            if names[0] in segs:
                first = segs[names[0]]
                steps = [*first.steps[first.lead:]]
                for n in names[1:]:
                    steps.extend(segs[n].steps)
                chain = CompiledChain.of(Chain(tuple(steps)))
                break
        else:  # pragma: no cover - every instance lies in a piece
            raise AssertionError(f"{names[0]} is in no piece")
        axis = np.array([float(v) for v in cone.axis])
        out.append(Cone(names, tuple(index[n] for n in names), chain,
                        axis / np.linalg.norm(axis), float(cone.half_angle),
                        chain.end(np.zeros(chain.dof))[:3, :3].copy()))
    return tuple(out)


def model_limits(description: RobotDescription, model: ClosedChainModel) -> Limits:
    """The limits FK and IK enforce (see the module docstring)."""
    lims = joint_limits(description)
    lower = np.array([lim.lower if lim.range_known else -np.inf for lim in lims])
    upper = np.array([lim.upper if lim.range_known else np.inf for lim in lims])
    return Limits(description.joint_names, model.joint_kinds, lower, upper,
                  _cones(description, model), description.units.length)
