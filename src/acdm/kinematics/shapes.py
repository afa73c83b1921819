"""Where every shape of a robot is: the module types' visual and collision shapes
attached to the frames of the kinematic model.

- A shape of a module body after the module's joint ``k`` is attached to the frame
  just after that joint's step (the module frame moved by its joints: the catalog
  pose stays valid there); a shape of a body fixed to the mount to the module's mount
  frame. A link's shapes are in its module frame.
- An instance with explicit D-H parameters has no known module placement (the paper
  gives none). Its type's shapes are placed with the module's joint axis on D-H axis
  ``z_i`` and its output face on the origin of frame ``i``: the moving part at
  ``TransZ(−H)`` in frame ``i`` (``H`` the envelope height), the housing at the same
  place in frame ``i`` at ``q = 0`` (fixed to frame ``i − 1``). **This is an
  assumption** (``docs/module-sets.md``).
- Each shape belongs to a rigid **link**: the last joint that moves it (its index in
  ``q``), or ``-1`` for what is fixed to the base. Links form a tree
  (:attr:`ShapeModel.parent`).

Lengths are in the robot's length unit, poses relative to the attachment frame.

>>> import acdm
>>> robot = acdm.load({"name": "r", "expression": "R1 · L2",
...     "modules": {"R1": {"type": "Type3"}, "L2": {"type": "Link100"}}})
>>> sm = shape_model(robot.description, robot.model)
>>> [(s.instance, s.body, s.link) for s in sm.shapes if s.role == "collision"]
[('R1', 'housing', -1), ('R1', 'head', 0), ('L2', 'link', 0)]
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from acdm.catalog.parts import ModuleBody, Shape
from acdm.description import Instance, RobotDescription
from acdm.kinematics.chain import fk_all
from acdm.kinematics.model import KinematicModel, Segment
from acdm.kinematics.steps import step_matrix
from acdm.kinematics.transforms import trans

__all__ = ["PlacedShape", "ShapeModel", "segment_bodies", "shape_model"]

Array = NDArray[np.float64]


@dataclass(frozen=True)
class PlacedShape:
    """One shape of a robot.

    Attributes:
        shape: The shape; sizes in the robot's length unit, ``shape.pose`` relative to
            the attachment frame.
        role: ``"visual"`` or ``"collision"``.
        instance: The instance it belongs to (``R1``).
        module_type: Its module type's name.
        body: The module body it belongs to (``housing``, ``head``, a CoBRA body ID).
        link: The rigid link: the index in ``q`` of the last joint that moves it, ``-1``
            for the base.
        segment: The segment whose frame it is attached to.
        moving: Attached to the frame just after the segment's joint step (``True``) or
            to the segment's mount frame (``False``).
        branch: A branch (end effector) whose chain holds the attachment frame (``-1``
            for a segment on no branch: a closed chain's leg in its spanning tree).
        frame: Index of the attachment frame in ``fk_all`` of that branch's chain
            (``model.chain(branch)``), ``-1`` likewise.
    """

    shape: Shape
    role: Literal["visual", "collision"]
    instance: str
    module_type: str
    body: str
    link: int
    segment: int
    moving: bool
    branch: int
    frame: int

    @property
    def name(self) -> str:
        """``R1:head``: instance and body."""
        return f"{self.instance}:{self.body}"


@dataclass(frozen=True)
class ShapeModel:
    """The shapes of a robot and the tree of its rigid links.

    Attributes:
        shapes: Visual and collision shapes, expression order.
        parent: For each joint (in ``q`` order), the joint before it on its path
            (``-1``: the base); the links' tree.
        length_unit: The robot's length unit.
    """

    shapes: tuple[PlacedShape, ...]
    parent: tuple[int, ...]
    length_unit: str

    def collision(self) -> tuple[PlacedShape, ...]:
        """The collision shapes."""
        return tuple(s for s in self.shapes if s.role == "collision")

    def visual(self) -> tuple[PlacedShape, ...]:
        """The visual shapes."""
        return tuple(s for s in self.shapes if s.role == "visual")

    def joints_between(self, a: int, b: int) -> int:
        """How many joints lie between links ``a`` and ``b`` (0 for the same link).

        >>> ShapeModel((), (-1, 0, 1), "mm").joints_between(-1, 2)
        3
        """
        def path(link: int) -> list[int]:
            out = []
            while link != -1:
                out.append(link)
                link = self.parent[link]
            return out

        pa, pb = path(a), path(b)
        common = len(set(pa) & set(pb))
        return len(pa) + len(pb) - 2 * common

    def world_poses(self, model: KinematicModel, q: ArrayLike,
                    shapes: tuple[PlacedShape, ...] | None = None) -> Array:
        """Poses of ``shapes`` (default: all) in the base frame at ``q``: ``(S, 4, 4)``
        or ``(N, S, 4, 4)`` (numpy reference; the collision checks use compiled
        kernels)."""
        items = self.shapes if shapes is None else shapes
        arr = np.asarray(q, dtype=np.float64)
        out = np.empty((*arr.shape[:-1], len(items), 4, 4))
        frames = {b: fk_all(model.chain(b), arr[..., list(model.joints(b))])
                  for b in {s.branch for s in items}}
        for k, s in enumerate(items):
            out[..., k, :, :] = frames[s.branch][..., s.frame, :, :] @ s.shape.matrix()
        return out


def _placement(inst: Instance, moving: bool, height: float) -> Array:
    """Attachment-frame pose of the module frame of a dh instance (see the docstring)."""
    assert inst.dh is not None
    down: Array = np.asarray(trans(0.0, 0.0, -height), dtype=np.float64)
    if moving or not inst.is_joint:
        return down
    from acdm.kinematics.steps import MDH

    dh = inst.dh
    joint = {"R": "R", "D": "D"}.get(inst.kind.value)
    step = MDH(dh.alpha, dh.a, dh.theta, dh.d, joint=joint)  # type: ignore[arg-type]
    at_zero: Array = np.asarray(step_matrix(step, 0.0), dtype=np.float64)
    out: Array = at_zero @ down
    return out


def segment_bodies(inst: Instance, seg: Segment) -> tuple[tuple[ModuleBody, bool], ...]:
    """The module bodies a segment carries, each with ``moving``: attached to the frame
    after the segment's joint step (else to its mount frame). A module with several
    joints spreads its bodies over its parts: part ``k`` carries the bodies after joint
    ``k``, the first part also those fixed to the mount. For a dh link the frame after
    its D-H step is its frame (``moving`` True)."""
    mt = inst.module_type
    if mt is None:
        return ()
    out = []
    for body in mt.bodies:
        if seg.part > 0 and not (body.joint == seg.part or (body.joint == 0 and seg.part == 1)):
            continue
        if inst.dh is not None:
            out.append((body, body.joint > 0 or not inst.is_joint))
        else:
            out.append((body, body.joint > 0 and seg.joint is not None))
    return tuple(out)


def shape_model(description: RobotDescription | Sequence[Instance],
                model: KinematicModel) -> ShapeModel:
    """The shapes of a robot (its description, or its instances), attached to its
    model's frames (module docstring)."""
    unit = model.length_unit
    instances = (description.instances if isinstance(description, RobotDescription)
                 else description)
    by_name = {inst.name: inst for inst in instances}
    # Where each segment's mount frame is in some branch's chain (a segment on no branch,
    # as a closed chain's legs in its spanning tree, gets branch and frame -1).
    where: dict[int, tuple[int, int]] = {}
    for b, branch in enumerate(model.branches):
        offset = len(model.base)
        for index in branch.segments:
            where.setdefault(index, (b, offset + model.segments[index].lead))
            offset += len(model.segments[index].steps)
    parent: dict[int, int] = {}
    shapes: list[PlacedShape] = []
    for index, seg in enumerate(model.segments):
        before, up = -1, seg.parent  # the last joint before this segment on its path
        while up is not None and before == -1:
            joint = model.segments[up].joint
            before = -1 if joint is None else joint
            up = model.segments[up].parent
        if seg.joint is not None:
            parent[seg.joint] = before
        inst = by_name[seg.instance]
        if inst.module_type is None:
            continue
        b, start = where.get(index, (-1, -1))
        mt = inst.module_type.in_length_unit(unit)
        scaled = {body.name: body for body in mt.bodies}
        for original, moving in segment_bodies(inst, seg):
            body = scaled[original.name]
            base = None if inst.dh is None else _placement(inst, moving, mt.envelope[2])
            frame = -1 if start < 0 else start + 1 if moving else start
            link = seg.joint if moving and seg.joint is not None else before
            for role, items in (("visual", body.visual), ("collision", body.collision)):
                for shape in items:
                    placed = shape if base is None else shape.moved(base)
                    shapes.append(PlacedShape(placed, role, inst.name, mt.name,  # type: ignore[arg-type]
                                              body.name, link, index, moving, b, frame))
    dof = 1 + max(parent, default=-1)
    return ShapeModel(_unique(shapes), tuple(parent.get(j, -1) for j in range(dof)), unit)


def _unique(shapes: list[PlacedShape]) -> tuple[PlacedShape, ...]:
    """Number the shapes of a body that has several of one role (``R2:J2_proximal#2``),
    so that every shape's name is unique within its role."""
    count: dict[tuple[str, str], int] = {}
    for s in shapes:
        count[(s.role, s.name)] = count.get((s.role, s.name), 0) + 1
    seen: dict[tuple[str, str], int] = {}
    out = []
    for s in shapes:
        key = (s.role, s.name)
        if count[key] > 1:
            seen[key] = seen.get(key, 0) + 1
            s = replace(s, body=f"{s.body}#{seen[key]}")
        out.append(s)
    return tuple(out)
