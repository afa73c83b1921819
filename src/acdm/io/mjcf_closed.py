"""MJCF (MuJoCo) export of closed chains: a spanning tree of bodies plus equality constraints.

A closed-chain robot (:mod:`acdm.parallel.model`: any number of closed sums, in
series, nested in legs or in tree branches) is written as:

- Its spanning tree (:mod:`acdm.parallel.spanning`): every piece as chains of bodies,
  exactly as the serial export writes them (:mod:`acdm.io.export_tree`,
  :mod:`acdm.io.mjcf_export`: one body per instance, metres, the module's mass and
  box), each platform and what follows it a child of its hanging leg's last body,
  placed by the inverse of that leg's platform anchor (so that leg's loop is closed by
  the tree itself).
- For every other leg end (a *weld*): a site ``leg_end_<leg>`` at the leg's end frame
  (in its last body), a site ``anchor_<leg>`` at ``X_p · A_a`` (in its platform's body),
  and an ``<equality><weld site1="leg_end_<leg>" site2="anchor_<leg>"/>`` that makes the
  two frames coincide: acdm's loop-closure equation (position and orientation),
  whatever the leg's last joint. (A ``connect`` would drop the rotation rows when the
  leg ends in a spherical joint; the weld keeps them, which is exact because the
  anchor frames coincide in every assembled configuration.)
- A site ``platform`` at the main platform's frame (the pose
  :meth:`ParallelRobot.fkine` reports) and, with several platforms, a site
  ``platform_<name>`` at each.
- Motors only on the actuated joints
  (:attr:`~acdm.parallel.mechanism.ClosedChain.actuated`); passive joints are free.
- Instances without a module type have no mass; MuJoCo needs one for moving bodies,
  so such a model is written kinematics-only: ``<compiler boundmass="1e-06"
  boundinertia="1e-12">`` with a comment saying so.

The model's ``qpos0`` (every joint at 0) does not close the loops in general; the robot's
export (:meth:`ParallelRobot.to_mjcf`) writes its reference assembly as the keyframe
``assembled``, where every weld holds: start a simulation there
(``mujoco.mj_resetDataKeyframe(model, data, 0)``).
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from acdm.io.export_tree import ExportTree, export_tree
from acdm.io.mjcf_export import _place, mjcf_document, mjcf_text
from acdm.kinematics.chain import fk
from acdm.kinematics.limits import joint_limits
from acdm.kinematics.model import length_factor
from acdm.parallel.build import build_closed_model
from acdm.parallel.model import ClosedChainModel
from acdm.parallel.spanning import SpanningTree, spanning_tree

if TYPE_CHECKING:
    from acdm.description import RobotDescription

__all__ = ["closed_to_mjcf", "closed_tree"]

Array = NDArray[np.float64]


def closed_tree(desc: RobotDescription, m: ClosedChainModel) -> tuple[ExportTree, SpanningTree]:
    """The spanning tree's links (SI units) and the tree itself, see the module
    docstring."""
    tree = spanning_tree(m)
    return export_tree(desc.name, tree.export_model(), desc.instances,
                       joint_limits(desc)), tree


def _si(M: Array, metres: float) -> Array:
    out = np.array(M, dtype=np.float64)
    out[:3, 3] *= metres
    return out


def closed_to_mjcf(desc: RobotDescription, m: ClosedChainModel | None = None,
                   assembled: ArrayLike | None = None) -> str:
    """A closed-chain robot as MJCF text (metres, kg, rad), loops closed by welds.

    Args:
        desc: The robot.
        m: Its closed-chain model (built from ``desc`` when not given).
        assembled: An assembled full joint vector (rad / robot length unit, in
            ``desc.joint_names`` order; default: the reference assembly,
            :meth:`acdm.parallel.mechanism.ClosedChain.home`), written as the keyframe
            ``assembled`` (in metres): MuJoCo starts there with every weld satisfied
            (``mj_resetDataKeyframe(model, data, 0)``); ``qpos0`` need not close the
            loops, and stepping from it makes the welds pull the bodies together at once.
            No keyframe (a comment says why) when the reference does not assemble.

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
    links, tree = closed_tree(desc, m)
    world: list[Array] = []
    for link in links.links:
        world.append(link.origin if link.parent is None else world[link.parent] @ link.origin)
    link_of = {link.name: k for k, link in enumerate(links.links)}
    zero = np.zeros(m.n_joints)
    segments = tree.model.segments

    def at_zero(chain_joints: tuple[object, tuple[int, ...]]) -> Array:
        chain, joints = chain_joints
        return _si(fk(chain, zero[list(joints)]), metres)  # type: ignore[arg-type]

    def in_body(instance: str, T: Array) -> tuple[str, Array]:
        body = f"{instance}_link"
        return body, np.linalg.inv(world[link_of[body]]) @ T

    sites: dict[str, list[tuple[str, Array]]] = {}
    platform0 = []
    for p, (seg, step) in enumerate(tree.platform_frames):
        frame = at_zero(tree.chain_to(seg)) @ _si(np.array(step.matrix, dtype=np.float64),
                                                   metres)
        platform0.append(frame)
        names = ["platform"] if p == m.main else []
        if m.n_platforms > 1:
            names.append(f"platform_{m.platforms[p]}")
        for name in names:
            body, rel = in_body(m.platforms[p], frame)
            sites.setdefault(body, []).append((name, rel))
    for w in tree.welds:
        arc = m.arcs[w.arc]
        body, rel = in_body(segments[w.end].instance, at_zero((w.end_chain, w.end_joints)))
        sites.setdefault(body, []).append((f"leg_end_{w.name}", rel))
        body, rel = in_body(m.platforms[w.platform],
                            platform0[w.platform] @ _si(arc.anchor_matrix, metres))
        sites.setdefault(body, []).append((f"anchor_{w.name}", rel))

    def equality(root: ET.Element) -> None:
        for body in root.iter("body"):
            for name, T in sites.get(body.get("name", ""), []):
                site = ET.Element("site", name=name, size="0.005")
                _place(site, T)
                body.insert(_site_slot(body), site)
        if tree.welds:
            eq = ET.SubElement(root, "equality")
            for w in tree.welds:
                ET.SubElement(eq, "weld", name=f"loop_{w.name}", site1=f"leg_end_{w.name}",
                              site2=f"anchor_{w.name}")

    actuated = frozenset(desc.joint_names[j] for j in m.actuated_joints)
    root = mjcf_document(links, f"{desc.name}: {desc.expression} (closed chain)",
                         m.length_unit, actuated=actuated, massless=True,
                         extra=equality)
    if assembled is None:
        from acdm.parallel.mechanism import ClosedChain

        home = ClosedChain(desc).home()
        assembled = home.q if home.success else None
    if assembled is None:
        root.append(ET.Comment(" no keyframe: the reference configuration does not "
                               "assemble "))
    else:
        _keyframe(root, desc, np.asarray(assembled, dtype=np.float64), metres)
    return mjcf_text(root)


def _keyframe(root: ET.Element, desc: RobotDescription, q: Array, metres: float) -> None:
    """``<keyframe><key name="assembled" qpos=...>``: ``q`` (full, acdm's joint order and
    units) in MuJoCo's ``qpos`` order, which is the joints' order in the document (bodies
    depth first), prismatic values in metres."""
    kinds = {lim.name: lim.kind for lim in joint_limits(desc)}
    value = dict(zip(desc.joint_names, q, strict=True))
    qpos = [value[n] * (metres if kinds[n] == "D" else 1.0)
            for n in (j.get("name", "") for j in root.iter("joint"))]
    keyframe = ET.Element("keyframe")
    ET.SubElement(keyframe, "key", name="assembled", qpos=" ".join(f"{v:.17g}" for v in qpos))
    # MuJoCo reads <keyframe> after <actuator> as well as before it; keep it last
    root.append(keyframe)


def _site_slot(body: ET.Element) -> int:
    """Insert sites before the child bodies (after joint, inertial, geoms, sites)."""
    for k, child in enumerate(body):
        if child.tag == "body":
            return k
    return len(body)
