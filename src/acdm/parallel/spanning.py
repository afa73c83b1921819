"""The spanning tree of a closed-chain robot: one tree of bodies plus the loops it cuts.

Every platform hangs on the end of one of its legs (its *hanging* arc,
:attr:`~acdm.parallel.model.ClosedChainModel.hangs`), placed by the inverse of that
leg's platform anchor, so that leg's loop is closed by the tree itself. The pieces
(:mod:`acdm.parallel.model`) joined that way are one
:class:`~acdm.kinematics.model.KinematicModel` whose joints index the robot's ``q``.
Each other arc is a *weld*: a loop the tree leaves open, closed when the leg's end
frame equals the anchor frame ``X_p · A_a`` on its platform (six equations).

The MJCF export (:mod:`acdm.io.mjcf_closed`) writes the tree as bodies and the welds as
``<equality><weld>`` constraints; the closed-chain dynamics
(:mod:`acdm.parallel.dynamics`) runs the tree's Newton–Euler recursion and closes the
welds with Lagrange multipliers.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import NDArray

from acdm.kinematics.chain import Chain
from acdm.kinematics.compiled import CompiledChain, compile_chain
from acdm.kinematics.model import Branch, KinematicModel, Segment
from acdm.kinematics.steps import FixedMatrix, Step
from acdm.parallel.model import BASE, ClosedChainModel

__all__ = ["SpanningTree", "Weld", "spanning_tree"]

Array = NDArray[np.float64]


def matrix_step(M: Array) -> FixedMatrix:
    """A constant step of a 4×4 float matrix."""
    return FixedMatrix(tuple(tuple(float(v) for v in row) for row in M))


@dataclass(frozen=True, eq=False)
class Weld:
    """A loop the spanning tree leaves open.

    Attributes:
        arc: Index of its arc.
        name: The leg's name.
        end: Index of the leg's last segment in the tree.
        platform: Index of its platform.
        end_chain: Base frame → the leg's end frame, through the tree.
        anchor_chain: Base frame → the anchor frame ``X_p · A_a``, through the tree.
        end_joints: Indices into ``q`` of ``end_chain``'s joints.
        anchor_joints: Indices into ``q`` of ``anchor_chain``'s joints.
    """

    arc: int
    name: str
    end: int
    platform: int
    end_chain: Chain
    anchor_chain: Chain
    end_joints: tuple[int, ...]
    anchor_joints: tuple[int, ...]


@dataclass(frozen=True, eq=False)
class SpanningTree:
    """The spanning tree (see the module docstring).

    Attributes:
        model: The tree: every segment, joints indexing the robot's ``q``; one branch per
            leaf (leg ends the tree leaves open, and end effectors), the robot's tool
            on each.
        effectors: Indices of ``model.branches`` that are end effectors.
        welds: The open loops, arc order.
        platform_frames: For each platform, the index of the segment it hangs on and the
            step from that segment's output frame to the platform frame.
        dof: Length of ``q``.
    """

    model: KinematicModel
    effectors: tuple[int, ...]
    welds: tuple[Weld, ...]
    platform_frames: tuple[tuple[int, FixedMatrix], ...]
    dof: int

    def path(self, segment: int) -> tuple[int, ...]:
        """Indices of the segments from the base to ``segment``."""
        out: list[int] = []
        node: int | None = segment
        while node is not None:
            out.append(node)
            node = self.model.segments[node].parent
        return tuple(reversed(out))

    def chain_to(self, segment: int) -> tuple[Chain, tuple[int, ...]]:
        """Base frame → ``segment``'s output frame, and the ``q`` indices of its joints."""
        steps: list[Step] = list(self.model.base)
        joints = []
        for index in self.path(segment):
            seg = self.model.segments[index]
            steps.extend(seg.steps)
            if seg.joint is not None:
                joints.append(seg.joint)
        return Chain(tuple(steps)), tuple(joints)

    def export_model(self) -> KinematicModel:
        """The tree with only the end effectors as branches (what exporters write a
        tool frame for)."""
        m = self.model
        return KinematicModel(m.segments, tuple(m.branches[b] for b in self.effectors), m.base,
                              m.tool, m.length_unit)

    @cached_property
    def compiled_welds(self) -> tuple[tuple[CompiledChain, CompiledChain], ...]:
        """Each weld's end and anchor chains compiled on the full ``q``."""
        return tuple((compile_chain(w.end_chain, w.end_joints, self.dof),
                      compile_chain(w.anchor_chain, w.anchor_joints, self.dof))
                     for w in self.welds)


def spanning_tree(model: ClosedChainModel) -> SpanningTree:
    """The spanning tree of a closed-chain model (see the module docstring)."""
    segments: list[Segment] = []
    where: dict[str, int] = {}
    frames: dict[int, tuple[int, FixedMatrix]] = {}
    base: tuple[Step, ...] = ()
    for pm in model.pieces:
        km = pm.model
        offset = len(segments)
        lead: tuple[Step, ...] = ()
        parent_of_root: int | None = None
        if pm.root == BASE:
            base = km.base
        else:
            arc = model.arcs[model.hangs[pm.root]]
            parent_of_root = where[arc.end]
            step = matrix_step(np.asarray(np.linalg.inv(arc.anchor_matrix), dtype=np.float64))
            frames[pm.root] = (parent_of_root, step)
            lead = (step, *km.base)
        for g in km.segments:
            joint = None if g.joint is None else pm.qmap[g.joint]
            if g.parent is None:
                segments.append(Segment(g.instance, (*lead, *g.steps), joint, parent_of_root,
                                        g.lead + len(lead)))
            else:
                segments.append(Segment(g.instance, g.steps, joint, g.parent + offset, g.lead))
            where[g.instance] = len(segments) - 1
    parents = {g.parent for g in segments}
    leaves = [k for k in range(len(segments)) if k not in parents]
    ee_names = {ee.name for ee in model.end_effectors}
    tool = model.pieces[0].model.tool
    tree = SpanningTree(KinematicModel(tuple(segments), (), base, tool, model.length_unit),
                        (), (), (), model.n_joints)
    branches = tuple(Branch(segments[k].instance, tree.path(k)) for k in leaves)
    effectors = tuple(b for b, br in enumerate(branches) if br.name in ee_names)
    km = KinematicModel(tuple(segments), branches, base, tool, model.length_unit)
    tree = SpanningTree(km, effectors, (), tuple(frames[p] for p in range(model.n_platforms)),
                        model.n_joints)
    welds = []
    for a, arc in enumerate(model.arcs):
        if a in model.hangs:
            continue
        end_chain, end_joints = tree.chain_to(where[arc.end])
        hang_seg, step = frames[arc.target]
        to_hang, hang_joints = tree.chain_to(hang_seg)
        anchor = Chain((*to_hang.steps, step, *arc.anchor))
        welds.append(Weld(a, arc.name, where[arc.end], arc.target, end_chain, anchor,
                          end_joints, hang_joints))
    return SpanningTree(km, effectors, tuple(welds), tree.platform_frames, model.n_joints)
