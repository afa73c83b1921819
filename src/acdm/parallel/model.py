"""The closed-chain model of ``B · (C1 + … + Ck) · P · S``.

Built from the same steps as serial and tree robots (:mod:`acdm.kinematics.model`),
so a leg's modules mean exactly what they mean in a serial chain:

- The prefix ``B`` and the legs are built as the tree ``B · (C1 + … + Ck)``: each
  leg is mounted on ``B``'s output surface, or on the surface its ``branches.<leg>.base``
  code (or ``attach``) names; a base *pose* is applied after that surface. The leg
  chain runs from the carrier frame (``B``'s moving frame, or the robot's base frame
  when the sum starts the expression) to the leg's end frame: the output frame of
  its last module.
- The platform ``P`` is a free body with pose ``X`` in the carrier frame (its mount
  frame). Leg ``i`` closes its loop when its end frame equals ``X · A_i``, ``A_i`` the
  platform anchor (identity, a pose, or a surface of ``P`` faced by the leg).
- The tail ``P · S`` (the platform module and what is mounted on it, serial or a
  tree) is an ordinary :class:`~acdm.kinematics.model.KinematicModel` whose base is
  the platform frame; the robot file's ``tool`` ends it.

The robot's joint vector ``q`` holds every R and D instance in expression order
(``RobotDescription.joint_names``): prefix, legs and tail. Actuated joints are the
ones the file lists plus every joint outside the legs; the rest are passive.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from acdm.algebra.ast import Kind, parallel, serial
from acdm.algebra.structure import ClosedStructure, closed_structure, leg_groups
from acdm.catalog.types import Pose
from acdm.description import Instance, RobotDescription
from acdm.errors import ModelError
from acdm.exact import Real
from acdm.kinematics.chain import Chain, fk
from acdm.kinematics.compiled import CompiledChain
from acdm.kinematics.model import KinematicModel, build_model
from acdm.kinematics.steps import Fixed, Step

__all__ = ["ClosedChainModel", "JointGroup", "Leg", "build_closed_model"]

Array = NDArray[np.float64]

_LABELS = {"R": "R", "D": "P", "RR": "U", "RRR": "S", "RD": "C", "DR": "C"}


@dataclass(frozen=True)
class JointGroup:
    """One joint of a leg as the algebra writes it: a term or a ``×`` group.

    Attributes:
        names: Its joint instances (``("R1", "R2")`` for ``R1 × R2``).
        kinds: Their kinds, ``"RR"``.
    """

    names: tuple[str, ...]
    kinds: str

    @property
    def dof(self) -> int:
        """Degrees of freedom of the joint (one per instance)."""
        return len(self.names)

    @property
    def label(self) -> str:
        """Conventional name: R, P (prismatic, the paper's D), U, S, C, or the kinds."""
        return _LABELS.get(self.kinds, "×".join(self.kinds))


@dataclass(frozen=True, eq=False)
class Leg:
    """One leg (branch) of the closed sum.

    Attributes:
        name: Its first instance.
        instances: Its instances, in order.
        chain: Steps from the carrier frame to the leg's end frame.
        joints: Indices into the robot's ``q`` of the leg's joints, in chain order.
        actuated: For each of those joints, whether it is actuated.
        anchor: Steps from the platform frame to where the leg's end frame must be.
        groups: The leg's joints as written (terms and × groups), for mobility.
        ends: For each instance, the number of chain steps up to its output frame.
        compiled: The chain compiled for fast evaluation.
        anchor_matrix: The platform anchor ``A_i`` as a 4×4 float matrix.
    """

    name: str
    instances: tuple[str, ...]
    chain: Chain
    joints: tuple[int, ...]
    actuated: tuple[bool, ...]
    anchor: tuple[Step, ...]
    groups: tuple[JointGroup, ...]
    ends: tuple[int, ...]
    compiled: CompiledChain
    anchor_matrix: Array


@dataclass(frozen=True, eq=False)
class ClosedChainModel:
    """Prefix, legs, platform and tail of a closed-chain robot.

    Attributes:
        structure: How the expression splits (prefix, legs, tail).
        prefix: Chain from the robot's base frame (its ``base`` pose included) to the
            carrier frame.
        prefix_joints: Indices into ``q`` of the prefix joints, in chain order.
        prefix_ends: For each prefix instance, chain steps up to its frame.
        legs: The legs, in canonical order.
        platform: Name of the platform instance.
        tail: The model from the platform frame on (tool included).
        tail_joints: Indices into ``q`` of the tail model's joints, in its order.
        joint_names: Names of every joint (the order of ``q``).
        joint_kinds: ``"R"`` or ``"D"`` for each.
        length_unit: The robot's length unit.
        scale: Characteristic length of the mechanism (length unit), used to weigh
            position against rotation errors.
    """

    structure: ClosedStructure
    prefix: Chain
    prefix_joints: tuple[int, ...]
    prefix_ends: tuple[int, ...]
    legs: tuple[Leg, ...]
    platform: str
    tail: KinematicModel
    tail_joints: tuple[int, ...]
    joint_names: tuple[str, ...]
    joint_kinds: tuple[str, ...]
    length_unit: str
    scale: float

    @property
    def n_joints(self) -> int:
        """Length of the full joint vector ``q``."""
        return len(self.joint_names)

    @property
    def leg_joints(self) -> tuple[int, ...]:
        """Indices of every leg joint, leg by leg."""
        return tuple(j for leg in self.legs for j in leg.joints)

    @property
    def actuated_joints(self) -> tuple[int, ...]:
        """Indices of the actuated joints, ascending (the order of ``q_actuated``)."""
        passive = set(self.passive_joints)
        return tuple(j for j in range(self.n_joints) if j not in passive)

    @property
    def passive_joints(self) -> tuple[int, ...]:
        """Indices of the passive joints, ascending."""
        return tuple(sorted(j for leg in self.legs
                            for j, a in zip(leg.joints, leg.actuated, strict=True) if not a))

    @property
    def has_actuation(self) -> bool:
        """Whether any leg joint is declared actuated."""
        return any(any(leg.actuated) for leg in self.legs)

    def wrap_near(self, q: Array, near: Array, joints: tuple[int, ...]) -> Array:
        """``q`` with the rotary ``joints`` moved by whole turns to lie within π of ``near``
        (prismatic values are never wrapped)."""
        out = np.array(q, dtype=np.float64)
        for j in joints:
            if self.joint_kinds[j] == "R":
                out[j] = near[j] + math.remainder(out[j] - near[j], 2 * math.pi)
        return out

    def carrier(self, q: Array) -> Array:
        """The carrier frame in the base frame for joint values ``q`` (full vector)."""
        return fk(self.prefix, q[list(self.prefix_joints)])


def _pose_steps(pose: Pose) -> tuple[Step, ...]:
    return (Fixed(xyz=pose.xyz, rpy=pose.rpy),)


def _platform_anchor(platform: Instance, end: Pose | int | None, unit: str) -> tuple[Step, ...]:
    if end is None:
        return ()
    if isinstance(end, Pose):
        return _pose_steps(end)
    assert platform.module_type is not None  # checked by acdm.description.closed_chain
    surface = platform.module_type.in_length_unit(unit).surface(end)
    facing = Fixed(rpy=(Real(pi=1), Real(0), Real(0)))  # z against the surface's z
    return (*_pose_steps(surface), facing)


def _scale(legs: tuple[Leg, ...], prefix: Chain) -> float:
    """Largest distance of a joint point or leg end from the carrier (q = 0), ≥ 1e-9."""
    from acdm.kinematics.chain import fk_all
    from acdm.kinematics.jacobian import chain_axes

    points = [np.zeros(3)]
    for leg in legs:
        frames = fk_all(leg.chain, np.zeros(leg.chain.dof))
        points.append(frames[-1][:3, 3])
        if leg.chain.dof:
            points.extend(chain_axes(leg.chain, frames)[1])
        points.append(leg.anchor_matrix[:3, 3])
    size = max(float(np.linalg.norm(p)) for p in points)
    return size if size > 1e-9 else 1.0


def build_closed_model(description: RobotDescription) -> ClosedChainModel:
    """Build the closed-chain model of a description whose expression closes loops.

    Raises:
        ModelError: the expression closes no loops.
        NotSupportedError: loops this version cannot model (see
            :func:`~acdm.algebra.structure.closed_structure`).
    """
    s = closed_structure(description.expression)
    if s is None:
        raise ModelError(f"'{description.expression}' closes no kinematic loops; it is a "
                         "serial robot or a tree (use acdm.Robot)")
    unit = description.units.length
    by_name = {i.name: i for i in description.instances}
    index = {name: j for j, name in enumerate(description.joint_names)}
    anchors = {a.name: a for a in description.branches}
    actuated = set(description.actuated)
    codes = dict(description.attachments)
    codes.update({a.name: a.base for a in description.branches if isinstance(a.base, int)})
    total = parallel(*s.legs)
    tree = description.part(serial(*s.prefix, total) if s.prefix else total,
                base=description.base, tool=None, attachments=codes)
    km = build_model(tree)
    prefix_names = {t.name for item in s.prefix for t in item.terms()}
    prefix_segments = [g for g in km.segments if g.instance in prefix_names]
    steps: list[Step] = list(km.base)
    prefix_ends = []
    for g in prefix_segments:
        steps.extend(g.steps)
        prefix_ends.append(len(steps))
    prefix = Chain(tuple(steps))
    legs = []
    for leg_expr in s.legs:
        names = tuple(t.name for t in leg_expr.terms())
        anchor = anchors.get(names[0])
        leg_steps: list[Step] = []
        ends = []
        for g in (g for g in km.segments if g.instance in names):
            if g.instance == names[0] and anchor is not None and isinstance(anchor.base, Pose):
                leg_steps.extend((*g.steps[:g.lead], *_pose_steps(anchor.base), *g.steps[g.lead:]))
            else:
                leg_steps.extend(g.steps)
            ends.append(len(leg_steps))
        joints = tuple(index[n] for n in names if by_name[n].is_joint)
        groups = tuple(JointGroup(tuple(n for n in grp if by_name[n].is_joint),
                                  "".join(by_name[n].kind.value for n in grp
                                          if by_name[n].is_joint))
                       for grp in leg_groups(leg_expr))
        chain = Chain(tuple(leg_steps))
        anchor_steps = _platform_anchor(by_name[s.platform.name],
                                        None if anchor is None else anchor.platform, unit)
        legs.append(Leg(
            name=names[0], instances=names, chain=chain, joints=joints,
            actuated=tuple(description.joint_names[j] in actuated for j in joints),
            anchor=anchor_steps, groups=tuple(g for g in groups if g.names), ends=tuple(ends),
            compiled=CompiledChain.of(chain), anchor_matrix=fk(Chain(anchor_steps), [])))
    tail_desc = description.part(serial(*s.tail), base=None, tool=description.tool,
                     attachments=dict(description.attachments))
    tail = build_model(tail_desc)
    legs_t = tuple(legs)
    kinds = tuple("R" if by_name[n].kind is Kind.R else "D" for n in description.joint_names)
    return ClosedChainModel(
        structure=s, prefix=prefix,
        prefix_joints=tuple(index[g.instance] for g in prefix_segments if g.joint is not None),
        prefix_ends=tuple(prefix_ends), legs=legs_t, platform=s.platform.name, tail=tail,
        tail_joints=tuple(index[n] for n in tail_desc.joint_names),
        joint_names=description.joint_names, joint_kinds=kinds, length_unit=unit,
        scale=_scale(legs_t, prefix))

