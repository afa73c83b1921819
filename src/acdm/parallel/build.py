"""Building the closed-chain model (:mod:`acdm.parallel.model`) of a description.

The expression is cut into pieces (:func:`acdm.algebra.structure.loop_structure`); each
piece is built by the serial/tree builder (:func:`acdm.kinematics.model.build_model`)
on the part of the description it holds, the legs' base anchor poses are put after
their carrier's surface, and every open end becomes an arc (it closes a loop on a
platform, with its platform anchor) or an end effector.
"""

from __future__ import annotations

import numpy as np

from acdm.algebra.ast import Expr, Kind, Parallel, Serial, iter_nodes
from acdm.algebra.structure import LoopStructure, branch_name, leg_groups, loop_structure
from acdm.catalog.types import Pose
from acdm.description import Instance, RobotDescription
from acdm.errors import ModelError
from acdm.exact import Real
from acdm.kinematics.chain import Chain, fk
from acdm.kinematics.compiled import CompiledChain
from acdm.kinematics.model import KinematicModel, Segment, build_model
from acdm.kinematics.steps import Fixed, Step
from acdm.parallel.model import (
    BASE,
    Arc,
    ClosedChainModel,
    EndEffector,
    JointGroup,
    PieceModel,
)

__all__ = ["build_closed_model"]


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


def _with_base_poses(km: KinematicModel, poses: dict[str, Pose]) -> KinematicModel:
    """The model with each leg's base anchor pose after its carrier's surface."""
    segments = []
    for g in km.segments:
        pose = poses.get(g.instance)
        if pose is None:
            segments.append(g)
            continue
        steps = (*g.steps[:g.lead], *_pose_steps(pose), *g.steps[g.lead:])
        segments.append(Segment(g.instance, steps, g.joint, g.parent, g.lead + 1))
    return KinematicModel(tuple(segments), km.branches, km.base, km.tool, km.length_unit)


def _groups(leg: Expr, by_name: dict[str, Instance]) -> tuple[JointGroup, ...]:
    items = leg.items if isinstance(leg, Serial) else (leg,)
    out = []
    for item, names in zip(items, leg_groups(leg), strict=True):
        joints = tuple(n for n in names if by_name[n].is_joint)
        if joints:
            out.append(JointGroup(joints, "".join(by_name[n].kind.value for n in joints),
                                  nested=isinstance(item, Parallel)))
    return tuple(out)


def _scale(arcs: list[Arc]) -> float:
    """Largest distance of a joint point or leg end from its chain's start (q = 0),
    ≥ 1e-9."""
    points = [np.zeros(3)]
    for arc in arcs:
        c = arc.compiled
        if c.dof:
            points.extend(c.axis_lines(np.zeros(c.dof))[1])
        points.append(c.end(np.zeros(c.dof))[:3, 3])
        points.append(arc.anchor_matrix[:3, 3])
    size = max(float(np.linalg.norm(p)) for p in points)
    return size if size > 1e-9 else 1.0


class _Builder:
    def __init__(self, description: RobotDescription, s: LoopStructure) -> None:
        self.d = description
        self.s = s
        self.by_name = {i.name: i for i in description.instances}
        self.index = {name: j for j, name in enumerate(description.joint_names)}
        self.anchors = {a.name: a for a in description.branches}
        self.platforms = s.platforms
        codes = dict(description.attachments)
        codes.update({a.name: a.base for a in description.branches if isinstance(a.base, int)})
        self.codes = codes
        self.poses = {a.name: a.base for a in description.branches if isinstance(a.base, Pose)}
        self.leg_of: dict[str, Expr] = {}
        for cs in s.sums:
            for leg in cs.legs:
                for node in iter_nodes(leg):
                    if isinstance(node, Parallel):
                        for b in node.items:
                            self.leg_of.setdefault(branch_name(b), b)
                self.leg_of[branch_name(leg)] = leg

    def piece(self, k: int) -> PieceModel:
        piece = self.s.pieces[k]
        root = BASE if piece.root is None else self.platforms.index(piece.root)
        part = self.d.part(piece.expression, base=self.d.base if root == BASE else None,
                           tool=self.d.tool, attachments=self.codes)
        km = _with_base_poses(build_model(part), self.poses)
        qmap = tuple(self.index[g.instance] for g in km.segments if g.joint is not None)
        return PieceModel(root, km, qmap)

    def arc(self, pm: PieceModel, b: int, name: str | None, target: str) -> Arc:
        km = pm.model
        branch = km.branches[b]
        leg_name = name or branch.name
        cs = self.s.sum_of(target)
        leg = self.leg_of.get(leg_name)
        insts = [km.segments[i].instance for i in branch.segments]
        first = leg.terms()[0].name if leg is not None else None
        start = insts.index(first) if first in insts else 0
        carrier_steps = len(km.base) + sum(len(km.segments[i].steps)
                                           for i in branch.segments[:start])
        chain = km.chain(b, with_tool=False)
        joints = pm.joints(b)
        anchor_spec = self.anchors.get(leg_name)
        anchor = _platform_anchor(self.by_name[target],
                                  None if anchor_spec is None else anchor_spec.platform,
                                  self.d.units.length)
        simple = (leg is not None and leg_name in cs.leg_names and pm.root == (
            BASE if cs.piece is None else self.platforms.index(cs.piece))
            and not any(isinstance(n, Parallel) for n in iter_nodes(leg)))
        groups = _groups(leg, self.by_name) if leg is not None else ()
        actuated = set(self.d.actuated)
        return Arc(name=leg_name, end=branch.name, root=pm.root,
                  target=self.platforms.index(target), chain=chain, joints=joints,
                  actuated=tuple(self.d.joint_names[j] in actuated or not self.loop(j)
                                 for j in joints),
                  anchor=anchor, anchor_matrix=fk(Chain(anchor), []),
                  compiled=CompiledChain.of(chain), groups=groups,
                  carrier_steps=carrier_steps, simple=simple, instances=tuple(insts[start:]),
                   leg=leg)

    def loop(self, j: int) -> bool:
        return self.d.joint_names[j] in self.s.loop_terms


def build_closed_model(description: RobotDescription) -> ClosedChainModel:
    """Build the closed-chain model of a description whose expression closes loops.

    Raises:
        ModelError: the expression closes no loops.
        NotSupportedError: a closed sum followed directly by another sum.
    """
    s = loop_structure(description.expression)
    if s is None:
        raise ModelError(f"'{description.expression}' closes no kinematic loops; it is a "
                         "serial robot or a tree (use acdm.Robot)")
    b = _Builder(description, s)
    pieces = tuple(b.piece(k) for k in range(len(s.pieces)))
    arcs: list[Arc] = []
    effectors: list[EndEffector] = []
    for pm, piece in zip(pieces, s.pieces, strict=True):
        ends = {e.term: e for e in piece.ends}
        for k, branch in enumerate(pm.model.branches):
            end = ends[branch.name]
            if end.platform is None:
                effectors.append(EndEffector(branch.name, pm.root, pm.model.chain(k),
                                             pm.joints(k)))
            else:
                arcs.append(b.arc(pm, k, end.branch, end.platform))
    names = [a.end for a in arcs]
    hangs = tuple(names.index(s.hang(p).term) for p in s.platforms)
    loop = tuple(b.loop(j) for j in range(len(description.joint_names)))
    actuated = set(description.actuated)
    flags = tuple(name in actuated or not lp
                  for name, lp in zip(description.joint_names, loop, strict=True))
    kinds = tuple("R" if b.by_name[n].kind is Kind.R else "D" for n in description.joint_names)
    return ClosedChainModel(
        structure=s, pieces=pieces, platforms=s.platforms, arcs=tuple(arcs), hangs=hangs,
        end_effectors=tuple(effectors), main=s.platforms.index(s.main),
        joint_names=description.joint_names, joint_kinds=kinds, loop=loop,
        actuated_flags=flags, length_unit=description.units.length, scale=_scale(arcs))
