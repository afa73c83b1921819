"""The rigid bodies of a robot, from the module types' mass properties.

Assumptions (docs/dynamics.md):

- Every module instance is one rigid body with its catalog
  :class:`~acdm.catalog.types.MassProperties` (mass, centre of mass in the module frame,
  inertia about the centre of mass in module axes) — unless its type gives each of its
  bodies a mass (a CoBRA module database): then every body with mass is one rigid
  body, attached after the module's joints that move it (a body fixed to the mount to
  the mount frame).
- A joint module's body moves with its joint: it is attached to the frame after the
  joint step (the Revolute/Prismatic step moves the module frame, so the catalog
  coordinates of the centre of mass stay valid there). A link's body is attached to
  its mount frame (the module frame).
- An instance with explicit D-H parameters (one modified D-H step) has no known
  placement of the module relative to its D-H frame ``i``: its mass is put at the
  origin of frame ``i`` (on joint axis ``i``), with the catalog inertia in frame-``i``
  axes.
- An instance without a module type has no mass; the ratings of its joint are
  unknown.
- A payload is a point mass at a point given in the tool frame.

Inside :mod:`acdm.dynamics` everything is SI: metres, kg, kg·m², N, N·m. Positions
given in the robot's length unit are converted once, here.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TypeAlias

import numpy as np
from numpy.typing import ArrayLike, NDArray

from acdm.description import Instance, RobotDescription
from acdm.errors import ModelError, quote
from acdm.exact import MAX_INPUT
from acdm.kinematics.model import KinematicModel, Segment, length_factor
from acdm.kinematics.shapes import segment_bodies
from acdm.kinematics.steps import MDH, Prismatic, Revolute, Step, joint_kind

__all__ = ["GRAVITY", "Body", "BodyModel", "JointPlacement", "Payload", "Payloads", "as_gravity",
           "body_model"]

#: Standard gravity in the base frame, m/s² (z up).
GRAVITY: tuple[float, float, float] = (0.0, 0.0, -9.80665)


@dataclass(frozen=True)
class Body:
    """One rigid body, attached to a frame of a branch's chain.

    Attributes:
        name: Instance name (``"payload"`` for a payload).
        mass: Mass, kg.
        com: Centre of mass in the attachment frame, m.
        inertia: 3×3 inertia about the centre of mass in the attachment frame's axes,
            kg·m² (row-major nested tuples).
        branch: Index of a branch whose chain (``model.chain(branch)``, base and tool
            included) contains the attachment frame.
        frame: Index of the attachment frame in ``fk_all`` of that chain.
        joints: Indices into the full ``q`` of the joints that move the body (the
            joints before it on its path, and its own).
    """

    name: str
    mass: float
    com: tuple[float, float, float]
    inertia: tuple[tuple[float, float, float], ...]
    branch: int
    frame: int
    joints: tuple[int, ...]


@dataclass(frozen=True)
class JointPlacement:
    """Where a joint's axis is, in terms of its branch's chain.

    Attributes:
        name: Instance name.
        kind: ``"R"`` or ``"D"``.
        branch: A branch whose chain contains the joint.
        frame: Index (in ``fk_all`` of that chain) of the frame just after the joint step.
        axis: Unit axis direction in that frame.
        point: A point of the axis in that frame, m.
        parents: Indices into the full ``q`` of the joints before this one on its path.
    """

    name: str
    kind: str
    branch: int
    frame: int
    axis: tuple[float, float, float]
    point: tuple[float, float, float]
    parents: tuple[int, ...]


@dataclass(frozen=True)
class Payload:
    """A point mass carried at the tool frame of an end effector.

    Attributes:
        mass: Mass, kg (≥ 0).
        com: Its centre in the tool frame, in the robot's length unit.
        end_effector: For a tree, the end effector carrying it (name or index).

    >>> Payload(5.0, (0, 0, 50)).mass
    5.0
    >>> Payload(-1.0)
    Traceback (most recent call last):
    ...
    acdm.errors.ModelError: payload mass must be a finite number of kg from 0 to 1e+30, got -1.0
    """

    mass: float
    com: tuple[float, float, float] = (0.0, 0.0, 0.0)
    end_effector: str | int | None = None

    def __post_init__(self) -> None:
        try:
            mass = float(self.mass)
            com = tuple(float(v) for v in self.com)
        except (TypeError, ValueError, OverflowError):
            raise ModelError(f"payload mass and centre must be numbers, got {quote(self.mass)} "
                             f"and {quote(self.com)}") from None
        if not (math.isfinite(mass) and 0 <= mass <= MAX_INPUT):
            raise ModelError(f"payload mass must be a finite number of kg from 0 to "
                             f"{MAX_INPUT:g}, got {quote(self.mass)}")
        if len(com) != 3 or not all(math.isfinite(v) and abs(v) <= MAX_INPUT for v in com):
            raise ModelError(f"payload centre must be 3 finite numbers of magnitude at most "
                             f"{MAX_INPUT:g} (tool frame), got {quote(self.com)}")
        object.__setattr__(self, "mass", mass)
        object.__setattr__(self, "com", com)


#: One payload, several (one per end effector of a tree), or none.
Payloads: TypeAlias = "Payload | Sequence[Payload] | None"


@dataclass(frozen=True)
class BodyModel:
    """Bodies and joint axes of a robot, ready for the dynamics algorithms.

    Attributes:
        model: The kinematic model.
        bodies: The module bodies (instances with a module type), expression order.
        joints: One placement per joint, in ``q`` order.
        metres: Metres per robot length unit.
    """

    model: KinematicModel
    bodies: tuple[Body, ...]
    joints: tuple[JointPlacement, ...]
    metres: float

    @property
    def dof(self) -> int:
        """Number of joints."""
        return len(self.joints)

    @property
    def si_scale(self) -> NDArray[np.float64]:
        """Per joint: factor from joint units to SI (1 for R, metres per unit for D)."""
        return np.array([1.0 if j.kind == "R" else self.metres for j in self.joints])

    def payload_body(self, payload: Payload) -> Body:
        """The payload as a body at the tool frame of its end effector."""
        branch = self.model.branch(payload.end_effector)
        index = self.model.branches.index(branch)
        frame = len(self.model.chain(index).steps)
        com = tuple(v * self.metres for v in payload.com)
        zero = ((0.0, 0.0, 0.0),) * 3
        return Body("payload", payload.mass, (com[0], com[1], com[2]), zero, index, frame,
                    self.model.joints(index))

    def with_payload(self, payload: Payloads = None) -> tuple[Body, ...]:
        """The bodies plus the payloads' (those with mass > 0); for a tree, one payload
        per end effector may be given."""
        items = () if payload is None else (
            (payload,) if isinstance(payload, Payload) else tuple(payload))
        for item in items:
            if not isinstance(item, Payload):
                raise ModelError(f"a payload must be a Payload, got {quote(item)}")
        return (*self.bodies, *(self.payload_body(p) for p in items if p.mass > 0))


def _inertia_matrix(values: tuple[float, ...]) -> tuple[tuple[float, float, float], ...]:
    ixx, iyy, izz, ixy, ixz, iyz = values
    return ((ixx, ixy, ixz), (ixy, iyy, iyz), (ixz, iyz, izz))


def _joint_axis(step: Step, metres: float) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """Axis and point (m) of a joint step, in the frame after the step (the rotation
    about / translation along the axis leaves both unchanged)."""
    if isinstance(step, Revolute):
        axis = np.array([float(v) for v in step.axis])
        point = tuple(float(v) * metres for v in step.point)
    elif isinstance(step, Prismatic):
        axis = np.array([float(v) for v in step.axis])
        point = (0.0, 0.0, 0.0)
    else:
        assert isinstance(step, MDH) and step.joint is not None
        axis, point = np.array([0.0, 0.0, 1.0]), (0.0, 0.0, 0.0)
    axis = axis / np.linalg.norm(axis)
    return tuple(float(v) for v in axis), point


def body_model(description: RobotDescription, model: KinematicModel) -> BodyModel:
    """The bodies and joint placements of a robot (see the module docstring).

    Args:
        description: The robot description (module types give the masses).
        model: Its kinematic model.

    >>> import acdm
    >>> robot = acdm.load({"name": "arm", "expression": "R1_2 · L2 · R3",
    ...     "modules": {"R1": {"type": "Type1"}, "L2": {"type": "Link100"},
    ...                 "R3": {"type": "Type3"}}})
    >>> bm = body_model(robot.description, robot.model)
    >>> [(b.name, b.mass, b.joints) for b in bm.bodies]
    [('R1', 13.0, (0,)), ('L2', 0.8, (0,)), ('R3', 5.5, (0, 1))]
    """
    metres = float(length_factor(model.length_unit, "m"))
    by_name = {inst.name: inst for inst in description.instances}
    bodies: dict[tuple[int, int], Body] = {}
    done: set[int] = set()  # segments whose bodies are placed (trees share segments)
    joints: dict[int, JointPlacement] = {}
    for b, branch in enumerate(model.branches):
        offset = len(model.base)
        path_joints: list[int] = []
        for index in branch.segments:
            seg = model.segments[index]
            inst = by_name[seg.instance]
            start = offset + seg.lead  # fk_all index of the module (mount) frame
            offset += len(seg.steps)
            moving = seg.joint is not None or inst.dh is not None
            before = tuple(path_joints)
            if seg.joint is not None and seg.joint not in joints:
                step = seg.steps[seg.lead]
                axis, point = _joint_axis(step, metres)
                joints[seg.joint] = JointPlacement(
                    seg.name, joint_kind(step) or inst.kind.value, b, start + 1,
                    (axis[0], axis[1], axis[2]), (point[0], point[1], point[2]), before)
            if seg.joint is not None:
                path_joints.append(seg.joint)
            mt = inst.module_type
            if mt is None or index in done:
                continue
            done.add(index)
            if inst.dh is None and any(body.mass is not None for body in mt.bodies):
                bodies.update(_own_bodies(inst, seg, (index, b), (start, start + 1),
                                          (before, tuple(path_joints))))
                continue
            mass = mt.mass
            if not mt.mass_known:
                raise ModelError(
                    f"{inst.name}: the mass of type {mt.name} is unknown (a kinematics-only "
                    "catalog type); give it 'mass:' (kg, and optionally 'com:' and "
                    "'inertia:') in its catalog for dynamics, torques and payloads")
            if inst.dh is not None:
                com = (0.0, 0.0, 0.0)
            else:
                f = float(length_factor(mt.length_unit, "m"))
                com = (mass.com[0] * f, mass.com[1] * f, mass.com[2] * f)
            bodies[(index, 0)] = Body(seg.instance, mass.mass_kg, com,
                                      _inertia_matrix(mass.inertia_kgm2), b,
                                      start + 1 if moving else start, tuple(path_joints))
    return BodyModel(model=model, bodies=tuple(bodies[i] for i in sorted(bodies)),
                     joints=tuple(joints[j] for j in sorted(joints)), metres=metres)


def _own_bodies(inst: Instance, seg: Segment, where: tuple[int, int], frames: tuple[int, int],
                moved_by: tuple[tuple[int, ...], tuple[int, ...]]) -> dict[tuple[int, int], Body]:
    """The massive bodies of a module that gives each body its mass (CoBRA) that the
    segment carries (:func:`acdm.kinematics.shapes.segment_bodies`)."""
    mt = inst.module_type
    assert mt is not None
    f = float(length_factor(mt.length_unit, "m"))
    index, branch = where
    order = {body.name: k for k, body in enumerate(mt.bodies, start=1)}
    out = {}
    for body, moving in segment_bodies(inst, seg):
        if body.mass is None or body.mass.mass_kg == 0:
            continue
        c = body.mass.com
        out[(index, order[body.name])] = Body(
            f"{inst.name}:{body.name}", body.mass.mass_kg, (c[0] * f, c[1] * f, c[2] * f),
            _inertia_matrix(body.mass.inertia_kgm2), branch, frames[int(moving)],
            moved_by[int(moving)])
    return out


def as_gravity(gravity: ArrayLike | None) -> NDArray[np.float64]:
    """Gravity as a float ``(3,)`` array, m/s² in the base frame (default :data:`GRAVITY`)."""
    try:
        g = np.asarray(GRAVITY if gravity is None else gravity, dtype=np.float64)
    except (TypeError, ValueError, OverflowError):
        g = np.full(1, np.nan)
    if g.shape != (3,) or not np.all(np.isfinite(g)) or np.abs(g).max() > MAX_INPUT:
        raise ModelError(f"gravity must be 3 finite numbers of magnitude at most "
                         f"{MAX_INPUT:g} (m/s², base frame), got {quote(gravity)}")
    return g
