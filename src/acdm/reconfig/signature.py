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

__all__ = ["FULL_TURN", "ChainFeatures", "Mechanism", "canonical_q", "chain_features",
           "features_signature", "mechanism_signature"]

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
    end: int = 1 << 62  # frames [frame, end) move with it


def _rotation(u: Array, angle: float) -> Array:
    """Rodrigues' rotation matrix about unit ``u``."""
    K = np.array([[0.0, -u[2], u[1]], [u[2], 0.0, -u[0]], [-u[1], u[0], 0.0]])
    R: Array = np.eye(3) + math.sin(angle) * K + (1 - math.cos(angle)) * (K @ K)
    return R


def _norm(v: Array) -> float:
    """``np.linalg.norm`` of a 3-vector (the same number, without its overhead)."""
    return math.sqrt(float(v @ v))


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


@dataclass(frozen=True, eq=False)
class ChainFeatures:
    """What the signature reads of a serial chain, as plain numbers (length unit, rad):
    built from a robot (:func:`chain_features`) or directly by a numeric builder (the
    design search's, which skips the robot file).

    Attributes:
        unit: The length unit.
        instances: Number of module instances.
        frames: ``(F, 4, 4)`` the chain's step frames at ``q = 0`` (as
            :func:`acdm.kinematics.chain.fk_all` gives them: the start frame, then one
            frame after each step; the last is the tool frame).
        joints: Per joint: the frame after its step, ``"R"``/``"D"``, its axis and a
            point on it in that frame, and its lower and upper limit, rated and peak
            effort (``None`` when unknown).
        bodies: Per body: the frame it is attached to, its mass (kg) and its centre in
            that frame (length unit).
        junctions: The frame of each module's output (where the next module joins).
        joint_ends: For a tree flattened into one list of frames: per joint, the end
            (exclusive) of the frames it moves; ``None``: every later frame (a chain).
        tools: The tool frames (``None``: the last frame).
    """

    unit: str
    instances: int
    frames: Array
    joints: tuple[tuple[int, str, Array, Array, float, float, float | None, float | None], ...]
    bodies: tuple[tuple[int, float, Array], ...]
    junctions: tuple[int, ...]
    joint_ends: tuple[int, ...] | None = None
    tools: tuple[int, ...] | None = None


def chain_features(robot: Mechanism | RobotDescription) -> ChainFeatures:
    """The :class:`ChainFeatures` of a serial robot.

    Raises:
        NotSupportedError: The robot is not a serial chain.
    """
    robot = _mechanism(robot)
    model = robot.model
    if not model.is_serial:
        raise NotSupportedError("the kinematic signature is defined for serial robots")
    chain = model.chain(0)
    frames = fk_all(chain, np.zeros(chain.dof)).copy()
    bm = robot.bodies
    metres = bm.metres
    joints = tuple((jp.frame, jp.kind, np.array(jp.axis), np.array(jp.point) / metres,
                    float(lim.lower), float(lim.upper), lim.rated_effort, lim.peak_effort)
                   for jp, lim in zip(bm.joints, robot.limits, strict=True))
    bodies = tuple((b.frame, b.mass, np.array(b.com) / metres) for b in bm.bodies)
    ends, offset = [], len(model.base)
    for index in model.branches[0].segments:
        offset += len(model.segments[index].steps)
        ends.append(offset)
    return ChainFeatures(robot.description.units.length, len(robot.description.instances),
                         frames, joints, bodies, tuple(ends))


class _Features:
    """The chain's frames at the current pose and the features read from them."""

    def __init__(self, data: ChainFeatures) -> None:
        self.frames: Array = np.array(data.frames, dtype=np.float64)
        self.scale = max(1.0, float(np.abs(self.frames[:, :3, 3]).max()))
        ends = data.joint_ends or (len(self.frames),) * len(data.joints)
        self.joints = [_Joint(frame, kind, np.asarray(axis, dtype=np.float64),
                              np.asarray(point, dtype=np.float64),
                              kind == "R" and upper - lower >= FULL_TURN, end)
                       for (frame, kind, axis, point, lower, upper, _, _), end
                       in zip(data.joints, ends, strict=True)]
        self.tools = list(data.tools) if data.tools is not None else [len(self.frames) - 1]
        self.bodies = [(f, m, np.asarray(c, dtype=np.float64)) for f, m, c in data.bodies]
        self.junctions = list(data.junctions)
        items = [_Feature(j.frame, 0, joint=j) for j in self.joints]
        items += [_Feature(f, 1, com=c) for f, _, c in self.bodies]
        items += [_Feature(f, 2) for f in self.junctions]
        items += [_Feature(f, 3) for f in self.tools]
        items.sort(key=lambda t: (t.frame, t.rank))
        self.features = items

    def axis(self, j: _Joint) -> tuple[Array, Array]:
        """World direction and a world point of joint ``j``'s axis."""
        F = self.frames[j.frame]
        return F[:3, :3] @ j.axis, F[:3, :3] @ j.point + F[:3, 3]

    def ordered(self, start: int, end: int = 1 << 62) -> list[_Feature]:
        """Features on frames ``start ≤ frame < end`` in chain order."""
        return [item for item in self.features if start <= item.frame < end]

    def direction(self, item: _Feature, u: Array, p: Array) -> Array | None:
        """The feature's direction away from the axis ``(u, p)``, or ``None`` if the
        feature is unchanged by rotations about that axis."""
        tol = _ON_AXIS * self.scale
        F = self.frames[item.frame]
        if item.joint is not None:
            w, c = self.axis(item.joint)
            d = _perp(w, u)
            if _norm(d) > _ON_AXIS:
                return d
            off = _perp(c - p, u)
            return off if _norm(off) > tol else None
        point = F[:3, 3] if item.com is None else F[:3, :3] @ item.com + F[:3, 3]
        off = _perp(point - p, u)
        if _norm(off) > tol:
            return off
        if item.rank != 3:
            return None
        for column in (0, 1):  # the tool frame's orientation
            d = _perp(F[:3, column], u)
            if _norm(d) > _ON_AXIS:
                return d
        return None  # pragma: no cover - x and y cannot both lie along u

    def _coaxial_subtrees(self, j: _Joint, u: Array, p: Array) -> list[tuple[int, int]]:
        """In a tree: the frames of the branches below ``j`` that a later full-turn joint
        on ``j``'s own axis turns alone (their features would tie ``j``'s pose to that
        joint's angle). Empty for a chain (every joint turns every later frame)."""
        out = []
        tol = _ON_AXIS * self.scale
        for k in self.joints:
            if k is j or not k.full or not (j.frame <= k.frame and k.end < j.end):
                continue
            w, c = self.axis(k)
            if _norm(_perp(w, u)) <= _ON_AXIS * _norm(w) and _norm(_perp(c - p, u)) <= tol:
                out.append((k.frame, k.end))
        return out

    def canonicalise(self) -> Array:
        """Turn each full-turn rotary joint into the canonical pose (module docstring);
        return the joint values of that pose."""
        q = np.zeros(len(self.joints))
        for k, j in enumerate(self.joints):
            if not j.full:
                continue
            u, p = self.axis(j)
            u = u / _norm(u)
            ref = _perp(np.array([1.0, 0.0, 0.0]), u)
            if _norm(ref) < 1e-6:
                ref = _perp(np.array([0.0, 1.0, 0.0]), u)
            ref /= _norm(ref)
            free = self._coaxial_subtrees(j, u, p)
            for item in self.ordered(j.frame, j.end):
                if item.joint is j or any(a <= item.frame < b for a, b in free):
                    continue
                d = self.direction(item, u, p)
                if d is not None:
                    d = d / _norm(d)
                    cross = (d[1] * ref[2] - d[2] * ref[1], d[2] * ref[0] - d[0] * ref[2],
                             d[0] * ref[1] - d[1] * ref[0])
                    angle = math.atan2(float(u @ np.array(cross)), float(d @ ref))
                    R = _rotation(u, angle)
                    X = np.eye(4)
                    X[:3, :3], X[:3, 3] = R, p - R @ p
                    self.frames[j.frame:j.end] = X @ self.frames[j.frame:j.end]
                    q[k] = angle
                    break
        return q


def _q(values: Array | float, step: float) -> tuple[int, ...]:
    if isinstance(values, float | int):
        return (int(np.rint(values / step)),)
    arr = np.asarray(values, dtype=np.float64).ravel()
    out: list[int] = np.rint(arr / step).astype(np.int64).tolist()
    return tuple(out)


def canonical_q(robot: Mechanism | RobotDescription) -> Array:
    """The joint values of the canonical pose (module docstring): two robots with the
    same signature coincide at ``canonical_q(a) + q`` and ``canonical_q(b) + q`` for
    every ``q``."""
    return _Features(chain_features(robot)).canonicalise()


def mechanism_signature(robot: Mechanism | RobotDescription) -> str:
    """The signature of a serial robot (hex, 32 characters); see the module docstring.

    Raises:
        NotSupportedError: The robot is not a serial chain.
    """
    return features_signature(chain_features(robot))


def features_signature(data: ChainFeatures) -> str:
    """The signature of a chain given by its :class:`ChainFeatures`
    (:func:`mechanism_signature` of the robot they were read from)."""
    f = _Features(data)
    f.canonicalise()
    parts: list[object] = ["acdm-signature-1", data.unit, data.instances]
    link_of = sorted(j.frame for j in f.joints)

    def link(frame: int) -> int:
        return sum(1 for start in link_of if start <= frame)

    for j, (*_, lower, upper, rated, peak) in zip(f.joints, data.joints, strict=True):
        u, p = f.axis(j)
        u = u / np.linalg.norm(u)
        foot = p - float(p @ u) * u if j.kind == "R" else p
        limits = "full" if j.full else _q(np.array([lower, upper]), _VALUE_STEP)
        ratings = tuple(_q(v, 1e-6) if v is not None else None for v in (rated, peak))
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
    for at in f.tools:
        tool = f.frames[at]
        parts.append(("tool", _q(tool[:3, 3], _LENGTH_STEP), _q(tool[:3, :3].ravel(),
                                                                _DIRECTION_STEP)))
    return hashlib.blake2b(repr(parts).encode(), digest_size=16).hexdigest()
