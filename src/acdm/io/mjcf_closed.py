"""MJCF (MuJoCo) export of closed chains: a spanning tree of bodies plus equality constraints.

A closed-chain robot ``B · (C1 + … + Ck) · P · S`` (:mod:`acdm.parallel.model`) is
written as:

- The prefix ``B`` and every leg ``Ci`` as chains of bodies from the base, exactly as
  the serial export writes them (:mod:`acdm.io.export_tree`, :mod:`acdm.io.mjcf_export`:
  one body per instance, metres, the module's mass and box).
- The platform ``P`` and its tail ``S`` as children of the **first** leg's last body,
  placed by the inverse of that leg's platform anchor (so leg 1's loop is closed by
  the tree itself).
- For every other leg ``i``: a site ``leg_end_<leg>`` at the leg's end frame (in its
  last body), a site ``anchor_<leg>`` at ``X · A_i`` (in the platform body), and an
  ``<equality><weld site1="leg_end_<leg>" site2="anchor_<leg>"/>`` that makes the two
  frames coincide: acdm's loop-closure equation (position and orientation), whatever
  the leg's last joint. (A ``connect`` would drop the rotation rows when the leg ends in
  a spherical joint; the weld keeps them, which is exact because the anchor frames
  coincide in every assembled configuration.)
- A site ``platform`` at the platform frame (the platform module's mount frame, the
  pose :meth:`ParallelRobot.fkine` reports).
- Motors only on the actuated joints
  (:attr:`~acdm.parallel.mechanism.ClosedChain.actuated`); passive joints are free.
- Instances without a module type have no mass; MuJoCo needs one for moving bodies,
  so such a model is written kinematics-only: ``<compiler boundmass="1e-06"
  boundinertia="1e-12">`` with a comment saying so.

The model's ``qpos0`` (every joint at 0) does not close the loops in general; set
``qpos`` to an assembled configuration (e.g. ``ParallelRobot.fkine(...).q``, written by
joint name) before simulating.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from acdm.algebra.ast import parallel, serial
from acdm.catalog.types import Pose
from acdm.errors import ModelError
from acdm.io.export_tree import ExportTree, export_tree
from acdm.io.mjcf_export import _place, mjcf_document, mjcf_text
from acdm.kinematics.chain import fk
from acdm.kinematics.limits import joint_limits
from acdm.kinematics.model import Branch, KinematicModel, Segment, build_model, length_factor
from acdm.kinematics.steps import Fixed, FixedMatrix, Step
from acdm.parallel.model import ClosedChainModel, build_closed_model

if TYPE_CHECKING:
    from acdm.description import RobotDescription

__all__ = ["closed_to_mjcf", "closed_tree", "spanning_model"]

Array = NDArray[np.float64]


def _matrix_step(M: Array) -> FixedMatrix:
    return FixedMatrix(tuple(tuple(float(v) for v in row) for row in M))


def spanning_model(desc: RobotDescription, m: ClosedChainModel) -> KinematicModel:
    """The spanning tree as one :class:`KinematicModel` (joints index the robot's ``q``):
    prefix and legs from the base, the tail hung on the first leg's end."""
    s = m.structure
    codes = dict(desc.attachments)
    codes.update({a.name: a.base for a in desc.branches if isinstance(a.base, int)})
    total = parallel(*s.legs)
    km = build_model(desc.part(serial(*s.prefix, total) if s.prefix else total,
                          base=desc.base, tool=None, attachments=codes))
    index = {name: j for j, name in enumerate(desc.joint_names)}
    anchors = {a.name: a for a in desc.branches}
    firsts = {leg.instances[0] for leg in m.legs}
    segments: list[Segment] = []
    for g in km.segments:
        anchor = anchors.get(g.instance)
        steps, lead = g.steps, g.lead
        if g.instance in firsts and anchor is not None and isinstance(anchor.base, Pose):
            pose: Step = Fixed(xyz=anchor.base.xyz, rpy=anchor.base.rpy)
            steps, lead = (*g.steps[:g.lead], pose, *g.steps[g.lead:]), g.lead + 1
        segments.append(Segment(g.instance, steps, None if g.joint is None
                                else index[g.instance], g.parent, lead))
    by_name = {g.instance: k for k, g in enumerate(segments)}
    for leg in m.legs:  # the same steps as the closed model's leg chains
        rebuilt = tuple(st for n in leg.instances for st in segments[by_name[n]].steps)
        if rebuilt != leg.chain.steps:
            raise ModelError(f"internal: leg {leg.name} does not match its spanning-tree chain")
    offset = len(segments)
    hang = by_name[m.legs[0].instances[-1]]
    inv_anchor = np.asarray(np.linalg.inv(m.legs[0].anchor_matrix), dtype=np.float64)
    lead_steps = (_matrix_step(inv_anchor), *m.tail.base)
    for g in m.tail.segments:
        joint = None if g.joint is None else m.tail_joints[g.joint]
        if g.parent is None:
            segments.append(Segment(g.instance, (*lead_steps, *g.steps), joint, hang,
                                    g.lead + len(lead_steps)))
        else:
            segments.append(Segment(g.instance, g.steps, joint, g.parent + offset, g.lead))
    branches = tuple(Branch(b.name, tuple(i + offset for i in b.segments))
                     for b in m.tail.branches)
    return KinematicModel(segments=tuple(segments), branches=branches, base=km.base,
                          tool=m.tail.tool, length_unit=km.length_unit)


def closed_tree(desc: RobotDescription, m: ClosedChainModel) -> ExportTree:
    """The spanning tree's links (SI units), see the module docstring."""
    return export_tree(desc.name, spanning_model(desc, m), desc.instances, joint_limits(desc))


def _si(M: Array, metres: float) -> Array:
    out = np.array(M, dtype=np.float64)
    out[:3, 3] *= metres
    return out


def closed_to_mjcf(desc: RobotDescription, m: ClosedChainModel | None = None) -> str:
    """A closed-chain robot as MJCF text (metres, kg, rad), loops closed by welds.

    Args:
        desc: The robot.
        m: Its closed-chain model (built from ``desc`` when not given).

    Raises:
        ModelError: the model cannot be built.

    >>> import acdm
    >>> robot = acdm.load({"name": "loop", "expression": "(R1 · L2 + R3 · L4) · L5",
    ...     "actuated": ["R1"], "branches": {"R3": {"base": {"xyz": [0, 0, 0]}}},
    ...     "modules": {"R1": {"dh": {}}, "L2": {"dh": {"a": 100}}, "R3": {"dh": {}},
    ...                 "L4": {"dh": {"a": 100}}, "L5": {"dh": {}}}})
    >>> text = closed_to_mjcf(robot.description)
    >>> '<weld name="loop_R3" site1="leg_end_R3" site2="anchor_R3" />' in text
    True
    """
    if m is None:
        m = build_closed_model(desc)
    metres = float(length_factor(m.length_unit, "m"))
    tree = closed_tree(desc, m)
    world: list[Array] = []
    for link in tree.links:
        world.append(link.origin if link.parent is None else world[link.parent] @ link.origin)
    link_of = {link.name: k for k, link in enumerate(tree.links)}
    zero = np.zeros(m.n_joints)
    C0 = m.carrier(zero)
    ends = [C0 @ fk(leg.chain, zero[list(leg.joints)]) for leg in m.legs]
    platform0 = _si(ends[0] @ np.linalg.inv(m.legs[0].anchor_matrix), metres)
    p_link = link_of[f"{m.platform}_link"]
    in_platform = np.linalg.inv(world[p_link]) @ platform0
    sites: dict[str, list[tuple[str, Array]]] = {f"{m.platform}_link": [("platform",
                                                                         in_platform)]}
    for leg, end in zip(m.legs[1:], ends[1:], strict=True):
        last = f"{leg.instances[-1]}_link"
        rel = np.linalg.inv(world[link_of[last]]) @ _si(end, metres)
        sites.setdefault(last, []).append((f"leg_end_{leg.name}", rel))
        sites[f"{m.platform}_link"].append(
            (f"anchor_{leg.name}", in_platform @ _si(leg.anchor_matrix, metres)))

    def equality(root: ET.Element) -> None:
        for body in root.iter("body"):
            for name, T in sites.get(body.get("name", ""), []):
                site = ET.Element("site", name=name, size="0.005")
                _place(site, T)
                body.insert(_site_slot(body), site)
        if len(m.legs) > 1:
            eq = ET.SubElement(root, "equality")
            for leg in m.legs[1:]:
                ET.SubElement(eq, "weld", name=f"loop_{leg.name}", site1=f"leg_end_{leg.name}",
                              site2=f"anchor_{leg.name}")

    actuated = frozenset(desc.joint_names[j] for j in m.actuated_joints)
    root = mjcf_document(tree, f"{desc.name}: {desc.expression} (closed chain)",
                         m.length_unit, actuated=actuated, massless=True,
                         extra=equality)
    return mjcf_text(root)


def _site_slot(body: ET.Element) -> int:
    """Insert sites before the child bodies (after joint, inertial, geoms, sites)."""
    for k, child in enumerate(body):
        if child.tag == "body":
            return k
    return len(body)
