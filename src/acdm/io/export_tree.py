"""A robot as a tree of rigid links and one-axis joints, in SI units: what URDF and
MJCF exports write.

How a module instance becomes a link (docs/interop.md, "Export"):

- Every instance is one link, named after it (``R1`` → link ``R1_link``, joint ``R1``);
  the tree's root is the link ``base_link``, the robot's base frame (the world frame
  before the robot file's ``base`` transform, which goes into the first joints).
- Names kept for an instance (robot file key ``names``, a URDF's own names on import,
  :mod:`acdm.description.names`) replace these. A first instance that is a link with a
  kept link name, at the base frame itself (no ``base`` transform), *is* the root (a
  URDF's root link: no ``base_link`` is added). Fixed frames (key ``frames``) are links
  on fixed joints after the instances'. Two links or joints of one name are refused.
- A joint instance's link frame is its moving module frame, moved to the joint
  axis: for a catalog module, the frame after the joint step translated to the axis
  point (``joint.point``; the built-in modules have it at the origin); for an explicit
  D-H instance, the paper's frame ``i`` (on joint axis ``i``). A link instance's frame
  is its module (mount) frame. The joint's origin is the transform from the parent
  link's frame to this frame at ``q = 0``; its axis is the joint axis in this frame.
- A module with several joints is one link per joint (``N2.1_link``, ``N2.2_link``,
  joints ``N2.1``, ``N2.2``).
- Mass, centre of mass and inertia come from the module type (the same bodies as
  :mod:`acdm.dynamics.bodies`: a joint module's body moves with its joint, an explicit
  D-H instance's mass sits at the origin of frame ``i``; a CoBRA module's bodies each
  on the link that carries them, several on one link combined). An instance without a
  module type has no inertial.
- Geometry: the module types' visual and collision shapes
  (:mod:`acdm.kinematics.shapes`), each on the link of the rigid body it belongs to:
  a joint module's housing (fixed to its mount) on the previous link, its moving head
  on its own link. Meshes keep their source file (:attr:`ExportShape.mesh`); the
  writers reference them relative to the exported file.
- Joint limits: range and speed from the module ratings; effort is the **peak** torque
  (force), the most the joint can give; an instance without a module type has unknown
  ratings (written as 0, with a comment).
- Each end effector gets a fixed ``tool`` link (``tool_R4`` for a tree) at its tool frame,
  except where its last instance has a kept link name and the tool frame is that
  link's frame (a URDF's ``tool0``): that link is the tool frame.
- A closed chain has no tree of links: URDF refuses it (:class:`NotSupportedError`);
  MJCF writes a spanning tree with weld constraints (:mod:`acdm.io.mjcf_closed`).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from numpy.typing import NDArray

from acdm.catalog.parts import combine_inertias
from acdm.catalog.types import matrix_to_rpy
from acdm.description import Instance, NamedFrame, PartNames
from acdm.errors import ModelError
from acdm.kinematics.limits import JointLimit
from acdm.kinematics.model import KinematicModel, Segment, length_factor
from acdm.kinematics.shapes import PlacedShape, segment_bodies, shape_model
from acdm.kinematics.steps import MDH, Prismatic, Revolute, Step, joint_kind, step_matrix
from acdm.kinematics.transforms import trans

__all__ = ["ExportLink", "ExportShape", "ExportTree", "export_tree", "matrix_to_rpy"]

ROOT = "base_link"


@dataclass(frozen=True)
class ExportShape:
    """A visual or collision shape of a link, SI units.

    Attributes:
        kind: ``"box"``, ``"cylinder"``, ``"sphere"`` or ``"mesh"``.
        dims: box sizes, ``(radius, length)``, ``(radius,)`` (m), or a mesh's scale from
            its file's numbers to metres.
        pose: The shape's frame in the link frame (4×4, m).
        role: ``"visual"`` or ``"collision"``.
        name: ``R1:head``: instance and module body.
        module_type: The module type's name (for the material).
        mesh: The mesh's source file (absolute path), meshes only.
    """

    kind: str
    dims: tuple[float, ...]
    pose: NDArray[np.float64]
    role: str
    name: str
    module_type: str
    mesh: str | None = None


@dataclass(frozen=True)
class ExportLink:
    """One link and the joint that carries it (SI units: m, rad, kg, N, N·m).

    Attributes:
        name: Link name (``R1_link``, ``tool``).
        joint: Joint name (the instance name, ``R1``; ``tool_joint`` for a tool).
        parent: Index of the parent link in :attr:`ExportTree.links`, ``None`` for the root.
        origin: Parent link frame → this link frame at ``q = 0`` (4×4, m).
        kind: ``"revolute"``, ``"prismatic"`` or ``"fixed"``.
        axis: Unit joint axis in this link's frame.
        lower, upper: Joint range (rad or m).
        velocity: Maximum speed (rad/s or m/s), 0 when unknown.
        effort: Peak torque (N·m) or force (N), 0 when unknown.
        rated: Rated torque / force, 0 when unknown.
        known: Whether the ratings come from a module type.
        mass: kg (0: no inertial).
        com: Centre of mass in the link frame, m.
        inertia: 3×3 about the centre of mass, link axes, kg·m².
        shapes: Visual and collision shapes.
        module_type: Name of the module type, "" when none.
        joint_index: Index of the joint in the robot's ``q`` (``None`` for fixed joints).
    """

    name: str
    joint: str
    parent: int | None
    origin: NDArray[np.float64]
    kind: str = "fixed"
    axis: tuple[float, float, float] = (0.0, 0.0, 1.0)
    lower: float = 0.0
    upper: float = 0.0
    velocity: float = 0.0
    effort: float = 0.0
    rated: float = 0.0
    known: bool = True
    mass: float = 0.0
    com: tuple[float, float, float] = (0.0, 0.0, 0.0)
    inertia: tuple[tuple[float, float, float], ...] = ((0.0,) * 3,) * 3
    shapes: tuple[ExportShape, ...] = ()
    module_type: str = ""
    joint_index: int | None = None


@dataclass(frozen=True)
class ExportTree:
    """The links of a robot in parent-before-child order (index 0 is the root).

    ``root_is_link``: the root is a named link of the robot (a URDF's root link, kept),
    not acdm's ``base_link``; MJCF then writes it as a body too."""

    name: str
    links: tuple[ExportLink, ...]
    tools: tuple[str, ...]
    root_is_link: bool = False


def _m(step: Step, q: float | None, metres: float) -> NDArray[np.float64]:
    M = np.array(step_matrix(step, q), dtype=np.float64)
    M[:3, 3] *= metres
    return M


def _chain(steps: tuple[Step, ...], metres: float) -> NDArray[np.float64]:
    out = np.eye(4)
    for step in steps:
        out = out @ _m(step, None, metres)
    return out


def _split(steps: tuple[Step, ...]) -> int | None:
    for k, step in enumerate(steps):
        if joint_kind(step) is not None:
            return k
    return None


def _inertia(values: tuple[float, ...]) -> tuple[tuple[float, float, float], ...]:
    ixx, iyy, izz, ixy, ixz, iyz = values
    return ((ixx, ixy, ixz), (ixy, iyy, iyz), (ixz, iyz, izz))


def _joint_frame(step: Step, metres: float) -> tuple[NDArray[np.float64], NDArray[np.float64],
                                                    tuple[float, float, float]]:
    """(frame before the joint → link frame at q=0, link frame → moving module frame, axis)."""
    if isinstance(step, Revolute):
        p = [float(v) * metres for v in step.point]
        axis = np.array([float(v) for v in step.axis])
        return trans(p[0], p[1], p[2]), trans(-p[0], -p[1], -p[2]), _unit(axis)
    if isinstance(step, Prismatic):
        return np.eye(4), np.eye(4), _unit(np.array([float(v) for v in step.axis]))
    assert isinstance(step, MDH)
    return _m(step, 0.0, metres), np.eye(4), (0.0, 0.0, 1.0)


def _unit(axis: NDArray[np.float64]) -> tuple[float, float, float]:
    axis = axis / np.linalg.norm(axis)
    return (float(axis[0]), float(axis[1]), float(axis[2]))


def export_tree(name: str, model: KinematicModel, instances: tuple[Instance, ...],
                limits: tuple[JointLimit, ...], *,
                names: Mapping[str, PartNames] | None = None,
                frames: Sequence[NamedFrame] = ()) -> ExportTree:
    """The link tree of a robot (see the module docstring).

    Args:
        name: Robot name.
        model: Its kinematic model (trees and serial chains).
        instances: Its instances (module types give masses and shapes).
        limits: Its :class:`~acdm.kinematics.limits.JointLimit` per joint, in ``q`` order.
        names: Joint and link names kept for instances (a URDF's own, see
            :mod:`acdm.description.names`); the others get the derived names.
        frames: Fixed frames, written as links on fixed joints after the instances'.

    Raises:
        ModelError: two links or two joints would get the same name.
    """
    named = dict(names or {})
    metres = float(length_factor(model.length_unit, "m"))
    by_name = {inst.name: inst for inst in instances}
    placed: dict[int, list[PlacedShape]] = {}
    for s in shape_model(instances, model).shapes:
        placed.setdefault(s.segment, []).append(s)
    links: list[ExportLink] = [ExportLink(ROOT, "", None, np.eye(4))]
    after: dict[int | None, NDArray[np.float64]] = {None: _chain(model.base, metres)}
    link_of: dict[int | None, int] = {None: 0}
    shapes: dict[int, list[ExportShape]] = {0: []}
    masses: dict[int, list[tuple[float, NDArray[np.float64], NDArray[np.float64]]]] = {0: []}
    for index, seg in enumerate(model.segments):
        inst = by_name[seg.instance]
        pending = after[seg.parent]
        k = _split(seg.steps)
        mt = inst.module_type
        if k is None:  # a link: its frame is the module frame (after the lead steps)
            cut = len(seg.steps) if inst.dh is not None else seg.lead
            origin = pending @ _chain(seg.steps[:cut], metres)
            rest, to_module, axis = seg.steps[cut:], np.eye(4), (0.0, 0.0, 1.0)
            mount = to_module
        else:
            into, to_module, axis = _joint_frame(seg.steps[k], metres)
            mount = pending @ _chain(seg.steps[:k], metres)
            origin = mount @ into
            rest = seg.steps[k + 1:]
        after[index] = to_module @ _chain(rest, metres)
        kind = "fixed" if k is None else (
            "revolute" if joint_kind(seg.steps[k]) == "R" else "prismatic")
        part = named.get(seg.instance, PartNames())
        link = ExportLink(part.link or f"{seg.name}_link", part.joint or seg.name,
                          link_of[seg.parent], origin, kind, axis,
                          module_type="" if mt is None else mt.name)
        if seg.joint is not None:
            lim = limits[seg.joint]
            scale = 1.0 if kind == "revolute" else metres
            link = replace(link, lower=lim.lower * scale, upper=lim.upper * scale,
                           velocity=(lim.max_speed or 0.0) * scale,
                           effort=lim.peak_effort or 0.0, rated=lim.rated_effort or 0.0,
                           known=lim.known, joint_index=seg.joint)
        if index == 0 and _is_root(seg, k, part, origin):
            links[0] = replace(links[0], name=link.name, module_type=link.module_type)
            me = link_of[index] = 0  # the robot's base frame is this named link
        else:
            links.append(link)
            me = link_of[index] = len(links) - 1
            shapes[me], masses[me] = [], []
        parent = link_of[seg.parent]
        fixed_to = (me, to_module) if k is None else (parent, mount)
        for s in placed.get(index, []):
            target, T = (me, to_module) if s.moving or k is None else fixed_to
            shapes[target].append(_shape(s, T, metres))
        for item, target in _masses(inst, seg, to_module, fixed_to, me):
            masses[target].append(item)
    for i, link in enumerate(links):
        links[i] = replace(link, shapes=tuple(shapes.get(i, ())), **_inertial(masses.get(i, [])))
    last_of = {seg.instance: index for index, seg in enumerate(model.segments)}
    for frame in frames:
        pose = frame.pose.as_matrix()
        pose[:3, 3] *= metres
        parent = link_of[last_of[frame.parent]] if frame.parent in last_of else next(
            i for i, link in enumerate(links) if link.name == frame.parent)
        links.append(ExportLink(frame.name, frame.joint, parent, pose))
    tools = []
    tool = _chain(model.tool, metres)
    for branch in model.branches:
        last = branch.segments[-1]
        end = after[last] @ tool
        if named.get(model.segments[last].instance, PartNames()).link and np.array_equal(
                end, np.eye(4)):
            continue  # the end effector is a named link (a URDF's tool0): no tool link
        tool_name = "tool" if model.is_serial else f"tool_{branch.name}"
        links.append(ExportLink(tool_name, f"{tool_name}_joint", link_of[last], end))
        tools.append(tool_name)
    _unique(links)
    return ExportTree(name=name, links=tuple(links), tools=tuple(tools),
                      root_is_link=link_of.get(0) == 0)


def _is_root(seg: Segment, k: int | None, part: PartNames, origin: NDArray[np.float64]) -> bool:
    """Whether the first segment is the tree's root link itself: a named link at the
    robot's base frame (a URDF's root link), not a link on a fixed joint below it."""
    return (seg.parent is None and k is None and part.link is not None
            and np.array_equal(origin, np.eye(4)))


def _unique(links: list[ExportLink]) -> None:
    """Refuse two links or two joints of one name (kept names can meet derived ones)."""
    for what, values in (("link", [link.name for link in links]),
                         ("joint", [link.joint for link in links[1:]])):
        seen: set[str] = set()
        for value in values:
            if value in seen:
                raise ModelError(
                    f"two {what}s of the export would be called {value!r}: a name kept for "
                    "one instance (robot file key 'names' or 'frames') is the name of "
                    f"another {what}; rename one of them")
            seen.add(value)


def _shape(s: PlacedShape, T: NDArray[np.float64], metres: float) -> ExportShape:
    """A placed shape in SI, posed in the link frame (``T``: link frame → attachment)."""
    pose = np.array(s.shape.matrix(), dtype=np.float64)
    pose[:3, 3] *= metres
    return ExportShape(s.shape.kind, tuple(v * metres for v in s.shape.dims), T @ pose,
                       s.role, s.name, s.module_type, s.shape.mesh)


Mass = tuple[float, NDArray[np.float64], NDArray[np.float64]]


def _masses(inst: Instance, seg: Segment, to_module: NDArray[np.float64],
            fixed_to: tuple[int, NDArray[np.float64]], me: int) -> list[tuple[Mass, int]]:
    """The masses a segment puts on links: ``((mass, com, inertia), link index)``, in the
    links' frames (m, kg·m²)."""
    mt = inst.module_type
    if mt is None:
        return []
    f = float(length_factor(mt.length_unit, "m"))
    own = [(b, moving) for b, moving in segment_bodies(inst, seg)
           if b.mass is not None and b.mass.mass_kg > 0]
    if inst.dh is not None or not any(b.mass is not None for b in mt.bodies):
        if seg.part > 1:
            return []
        com = (np.zeros(3) if inst.dh is not None
               else to_module[:3, :3] @ (np.array(mt.mass.com) * f) + to_module[:3, 3])
        return [((mt.mass.mass_kg, com, np.array(_inertia(mt.mass.inertia_kgm2))), me)]
    out = []
    for body, moving in own:
        assert body.mass is not None
        target, T = (me, to_module) if moving else fixed_to
        R = T[:3, :3]
        com = R @ (np.array(body.mass.com) * f) + T[:3, 3]
        inertia = R @ np.array(_inertia(body.mass.inertia_kgm2)) @ R.T
        out.append(((body.mass.mass_kg, com, inertia), target))
    return out


def _inertial(items: list[Mass]) -> dict[str, Any]:
    """Mass, centre of mass and inertia of a link from what is on it."""
    if not items:
        return {}
    if len(items) == 1:  # as it is (no arithmetic: the numbers of the module type)
        mass, com, inertia = items[0]
    else:
        mass, com, inertia = combine_inertias(items)
    I = np.asarray(inertia, dtype=np.float64)  # noqa: E741 - the usual name
    return dict(mass=float(mass), com=(float(com[0]), float(com[1]), float(com[2])),
                inertia=tuple(tuple(float(v) for v in row) for row in I))
