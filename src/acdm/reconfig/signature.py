"""The kinematic signature: one hash per mechanism, equal for assemblies that are the
same robot.

Two assemblies are the same mechanism when one, with some of its full-turn rotary
joints turned by constant angles, coincides with the other everywhere: the joint
axes (lines and directions, joint by joint, with their kinds, ranges and ratings),
the masses and centres of mass carried by each link, the points where modules join,
and the tool frame. Their forward kinematics then differ only by constant joint
offsets, and every check of the design search (reach, joint ranges, static torques,
workspace box, manipulability, mass, module count) gives the same answer. This is a
stronger test than "equal derived D-H tables and joint types": it also compares what
the D-H table does not hold (masses, module outlines), and it does not depend on the
table's free choices (the sign of ``x`` at intersecting axes, the last frame).

How. The frames of the chain are computed once at ``q = 0``. Then, joint by joint from
the base, each rotary joint whose range covers a full turn is turned so that the first
*feature* after it that is not on its axis (a junction point, a centre of mass, a
later joint axis, the tool frame) lies in a fixed half-plane: the one containing the
projection of the base ``x`` axis (``y`` when ``x`` is along the joint axis). This
canonical pose is the same for every member of the mechanism's class; the features
there, rounded (lengths to 1e-6 of the length unit, directions to 1e-9), are hashed.

>>> import acdm
>>> a = acdm.load({"name": "a", "expression": "R1_2 * R2_1", "modules":
...     {"R1": {"type": "Type2"}, "R2": {"type": "Type3"}}})
>>> b = acdm.load({"name": "b", "expression": "R1_3 * R2_1", "modules":
...     {"R1": {"type": "Type2"}, "R2": {"type": "Type3"}}})
>>> c = acdm.load({"name": "c", "expression": "R1_1 * R2_1", "modules":
...     {"R1": {"type": "Type2"}, "R2": {"type": "Type3"}}})
>>> sa, sb, sc = (mechanism_signature(r) for r in (a, b, c))
>>> sa == sb, sa == sc
(True, False)
"""

from __future__ import annotations

import hashlib
import math
from dataclasses import dataclass
from typing import Protocol

import numpy as np
from numpy.typing import NDArray

from acdm.catalog.symmetry import FULL_TURN
from acdm.description import RobotDescription
from acdm.dynamics.bodies import BodyModel, body_model
from acdm.errors import NotSupportedError
from acdm.kinematics.chain import fk_all
from acdm.kinematics.limits import JointLimit, joint_limits
from acdm.kinematics.model import KinematicModel, build_model

__all__ = ["FULL_TURN", "Mechanism", "canonical_q", "mechanism_signature"]

Array = NDArray[np.float64]


class Mechanism(Protocol):
    """What the signature reads: a description with its model, bodies and joint limits
    (:class:`acdm.robot.Robot` is one; a bare description is built on the fly)."""

    @property
    def description(self) -> RobotDescription:
        """The checked description."""

    @property
    def model(self) -> KinematicModel:
        """Its kinematic model."""

    @property
    def bodies(self) -> BodyModel:
        """Its rigid bodies."""

    @property
    def limits(self) -> tuple[JointLimit, ...]:
        """Its joint limits."""


@dataclass(frozen=True)
class _Built:
    description: RobotDescription
    model: KinematicModel
    bodies: BodyModel
    limits: tuple[JointLimit, ...]


def _mechanism(robot: Mechanism | RobotDescription) -> Mechanism:
    if isinstance(robot, RobotDescription):
        model = build_model(robot)
        return _Built(robot, model, body_model(robot, model), joint_limits(robot))
    return robot
_LENGTH_STEP = 1e-6
_DIRECTION_STEP = 1e-9
_VALUE_STEP = 1e-9
_ON_AXIS = 1e-9


@dataclass(frozen=True)
class _Joint:
    frame: int
    kind: str
    axis: Array   # in the frame after the joint step
    point: Array  # length unit, same frame
    full: bool


def _rotation(u: Array, angle: float) -> Array:
    """Rodrigues' rotation matrix about unit ``u``."""
    K = np.array([[0.0, -u[2], u[1]], [u[2], 0.0, -u[0]], [-u[1], u[0], 0.0]])
    R: Array = np.eye(3) + math.sin(angle) * K + (1 - math.cos(angle)) * (K @ K)
    return R


def _perp(v: Array, u: Array) -> Array:
    out: Array = np.asarray(v - float(v @ u) * u, dtype=np.float64)
    return out


@dataclass(frozen=True)
class _Feature:
    """Something carried by the links: a joint axis (rank 0), a centre of mass (1), a
    junction point (2) or the tool frame (3), on chain frame ``frame``."""

    frame: int
    rank: int
    joint: _Joint | None = None
    com: Array | None = None


class _Features:
    """The chain's frames at the current pose and the features read from them."""

    def __init__(self, robot: Mechanism) -> None:
        model = robot.model
        if not model.is_serial:
            raise NotSupportedError("the kinematic signature is defined for serial robots")
        chain = model.chain(0)
        self.frames: Array = fk_all(chain, np.zeros(chain.dof)).copy()
        bm = robot.bodies
        metres = bm.metres
        self.scale = max(1.0, float(np.abs(self.frames[:, :3, 3]).max()))
        self.joints = [
            _Joint(jp.frame, jp.kind, np.array(jp.axis), np.array(jp.point) / metres,
                   jp.kind == "R" and lim.upper - lim.lower >= FULL_TURN)
            for jp, lim in zip(bm.joints, robot.limits, strict=True)]
        self.bodies = [(b.frame, b.mass, np.array(b.com) / metres) for b in bm.bodies]
        ends, offset = [], len(model.base)
        for index in model.branches[0].segments:
            offset += len(model.segments[index].steps)
            ends.append(offset)
        self.junctions = ends

    def axis(self, j: _Joint) -> tuple[Array, Array]:
        """World direction and a world point of joint ``j``'s axis."""
        F = self.frames[j.frame]
        return F[:3, :3] @ j.axis, F[:3, :3] @ j.point + F[:3, 3]

    def ordered(self, start: int) -> list[_Feature]:
        """Features on frames ``≥ start`` in chain order."""
        items = [_Feature(j.frame, 0, joint=j) for j in self.joints if j.frame >= start]
        items += [_Feature(f, 1, com=c) for f, _, c in self.bodies if f >= start]
        items += [_Feature(f, 2) for f in self.junctions if f >= start]
        items.append(_Feature(len(self.frames) - 1, 3))
        items.sort(key=lambda t: (t.frame, t.rank))
        return items

    def direction(self, item: _Feature, u: Array, p: Array) -> Array | None:
        """The feature's direction away from the axis ``(u, p)``, or ``None`` if the
        feature is unchanged by rotations about that axis."""
        tol = _ON_AXIS * self.scale
        F = self.frames[item.frame]
        if item.joint is not None:
            w, c = self.axis(item.joint)
            d = _perp(w, u)
            if np.linalg.norm(d) > _ON_AXIS:
                return d
            off = _perp(c - p, u)
            return off if np.linalg.norm(off) > tol else None
        point = F[:3, 3] if item.com is None else F[:3, :3] @ item.com + F[:3, 3]
        off = _perp(point - p, u)
        if np.linalg.norm(off) > tol:
            return off
        if item.rank != 3:
            return None
        for column in (0, 1):  # the tool frame's orientation
            d = _perp(F[:3, column], u)
            if np.linalg.norm(d) > _ON_AXIS:
                return d
        return None  # pragma: no cover - x and y cannot both lie along u

    def canonicalise(self) -> Array:
        """Turn each full-turn rotary joint into the canonical pose (module docstring);
        return the joint values of that pose."""
        q = np.zeros(len(self.joints))
        for k, j in enumerate(self.joints):
            if not j.full:
                continue
            u, p = self.axis(j)
            u = u / np.linalg.norm(u)
            ref = _perp(np.array([1.0, 0.0, 0.0]), u)
            if np.linalg.norm(ref) < 1e-6:
                ref = _perp(np.array([0.0, 1.0, 0.0]), u)
            ref /= np.linalg.norm(ref)
            for item in self.ordered(j.frame):
                if item.joint is j:
                    continue
                d = self.direction(item, u, p)
                if d is not None:
                    d = d / np.linalg.norm(d)
                    angle = math.atan2(float(u @ np.cross(d, ref)), float(d @ ref))
                    R = _rotation(u, angle)
                    X = np.eye(4)
                    X[:3, :3], X[:3, 3] = R, p - R @ p
                    self.frames[j.frame:] = X @ self.frames[j.frame:]
                    q[k] = angle
                    break
        return q


def _q(values: Array | float, step: float) -> tuple[int, ...]:
    arr = np.atleast_1d(np.asarray(values, dtype=np.float64))
    return tuple(int(v) for v in np.rint(arr / step))


def canonical_q(robot: Mechanism | RobotDescription) -> Array:
    """The joint values of the canonical pose (module docstring): two robots with the
    same signature coincide at ``canonical_q(a) + q`` and ``canonical_q(b) + q`` for
    every ``q``."""
    return _Features(_mechanism(robot)).canonicalise()


def mechanism_signature(robot: Mechanism | RobotDescription) -> str:
    """The signature of a serial robot (hex, 32 characters); see the module docstring.

    Raises:
        NotSupportedError: The robot is not a serial chain.
    """
    robot = _mechanism(robot)
    f = _Features(robot)
    f.canonicalise()
    parts: list[object] = ["acdm-signature-1", robot.description.units.length,
                           len(robot.description.instances)]
    link_of = sorted(j.frame for j in f.joints)

    def link(frame: int) -> int:
        return sum(1 for start in link_of if start <= frame)

    for j, lim in zip(f.joints, robot.limits, strict=True):
        u, p = f.axis(j)
        u = u / np.linalg.norm(u)
        foot = p - float(p @ u) * u if j.kind == "R" else p
        limits = "full" if j.full else _q(np.array([lim.lower, lim.upper]), _VALUE_STEP)
        ratings = tuple(_q(v, 1e-6) if v is not None else None
                        for v in (lim.rated_effort, lim.peak_effort))
        parts.append((j.kind, limits, ratings, _q(u, _DIRECTION_STEP),
                      _q(foot, _LENGTH_STEP)))
    links: dict[int, list[float]] = {}
    for frame, mass, com in f.bodies:
        F = f.frames[frame]
        c = F[:3, :3] @ com + F[:3, 3]
        acc = links.setdefault(link(frame), [0.0, 0.0, 0.0, 0.0])
        acc[0] += mass
        for i in range(3):
            acc[i + 1] += mass * float(c[i])
    total = sum(m for _, m, _ in f.bodies)
    parts.append(("mass", _q(total, _VALUE_STEP)))
    for k in sorted(links):
        m, *moment = links[k]
        parts.append(("link", k, _q(m, _VALUE_STEP), _q(np.array(moment), _LENGTH_STEP)))
    for frame in f.junctions:
        parts.append(("at", link(frame), _q(f.frames[frame][:3, 3], _LENGTH_STEP)))
    tool = f.frames[-1]
    parts.append(("tool", _q(tool[:3, 3], _LENGTH_STEP), _q(tool[:3, :3].ravel(),
                                                            _DIRECTION_STEP)))
    return hashlib.blake2b(repr(parts).encode(), digest_size=16).hexdigest()
