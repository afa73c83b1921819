"""The kinematic model of a robot description: one transform ``A_i(q_i)`` per module
instance, arranged as a serial chain or a tree of chains.

How an expression becomes transforms (docs/model.md):

- An instance with explicit ``dh`` is one modified D-H step
  ``RotX(alpha)·TransX(a)·RotZ(theta + q)·TransZ(d)`` (``d + q`` for D); the frame
  after it is the paper's frame ``i``, on the joint axis.
- An instance bound to a catalog type is its joint (rotation about / translation
  along the type's axis, in the module frame) followed by the pose of its output
  surface ``y`` (``R^x_y``; the type's default surface when ``y`` is omitted). The
  next module's mount frame is that surface frame.
- An ``N`` instance bound to a module with several joints (a CoBRA "PowerBall") is
  one segment per joint (``part`` 1, 2, …; named ``N2.1``, ``N2.2``): each joint at
  ``q = 0`` in the module frame (a product of exponentials), the last part ending
  with the output surface.
- ``A · B``: B is mounted on A's output surface.
- ``A × B × C`` (multi-DOF joint): the group's centre is the foot, on A's joint
  axis, of A's output surface. B is mounted with the orientation of A's output
  surface and its axis through the centre; C likewise with B's surface orientation.
  All the axes meet at the centre. The group's output is the last member's output
  surface.
- ``B · (C1 + C2)`` with nothing after the sum: a tree; each branch starts on B's
  output. A sum followed by more modules closes loops (a parallel mechanism): that is
  :mod:`acdm.parallel`'s model (``acdm.load`` returns a ``ParallelRobot`` for it); this
  module reports it as not supported.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

from acdm.algebra.ast import Cross, Expr, Kind, Parallel, Serial, Term
from acdm.catalog.types import ModuleType, Pose, metres_per
from acdm.description import Instance, RobotDescription
from acdm.errors import NotSupportedError, quote
from acdm.exact import Real
from acdm.kinematics.chain import Chain
from acdm.kinematics.steps import MDH, Fixed, Prismatic, Revolute, Step

__all__ = ["Branch", "KinematicModel", "Segment", "build_model", "length_factor"]

def length_factor(from_unit: str, to_unit: str) -> Fraction:
    """Exact factor converting a length in ``from_unit`` to ``to_unit``.

    >>> length_factor("m", "mm")
    Fraction(1000, 1)
    """
    return metres_per(from_unit) / metres_per(to_unit)


@dataclass(frozen=True)
class Segment:
    """The transform ``A_i`` of one instance, as steps.

    Attributes:
        instance: Instance name (``R1``).
        steps: Steps from the frame the instance is mounted on to its output frame.
        joint: Index of its joint variable in ``q``, or ``None`` for a link.
        parent: Index of the segment it is mounted on, ``None`` for the base.
        lead: How many of the first steps take the parent's output frame to this
            module's mount frame (the carrier's surface, for the first module of a
            branch of a sum); the module frame is the frame after them.
        part: ``0`` for a module with at most one joint; ``k`` for the segment of the
            ``k``-th joint of a module with several (its output frame is the module
            frame moved by joints ``1 … k``; the last part ends on the output surface).
    """

    instance: str
    steps: tuple[Step, ...]
    joint: int | None
    parent: int | None
    lead: int = 0
    part: int = 0

    @property
    def name(self) -> str:
        """The instance name, or ``N2.1`` for part 1 of a module with several joints
        (the name of the part's joint variable)."""
        return self.instance if self.part == 0 else f"{self.instance}.{self.part}"


@dataclass(frozen=True)
class Branch:
    """One path from the base to an end effector.

    Attributes:
        name: End-effector name: the name of the path's last instance.
        segments: Indices of the segments along the path, base first.
    """

    name: str
    segments: tuple[int, ...]


@dataclass(frozen=True)
class KinematicModel:
    """Segments (one per instance, expression order), base and tool, branches."""

    segments: tuple[Segment, ...]
    branches: tuple[Branch, ...]
    base: tuple[Step, ...]
    tool: tuple[Step, ...]
    length_unit: str

    @property
    def is_serial(self) -> bool:
        """True when the model has one end effector."""
        return len(self.branches) == 1

    def branch(self, end_effector: str | int | None = None) -> Branch:
        """The branch ending in ``end_effector`` (name or index; ``None``: the only one)."""
        if end_effector is None:
            if not self.is_serial:
                names = ", ".join(b.name for b in self.branches)
                raise NotSupportedError(
                    f"this robot is a tree with end effectors {names}; name one "
                    "(end_effector=...)")
            return self.branches[0]
        if isinstance(end_effector, int):
            if not 0 <= end_effector < len(self.branches):
                raise NotSupportedError(
                    f"end effector index {end_effector} out of range 0..{len(self.branches) - 1}")
            return self.branches[end_effector]
        for b in self.branches:
            if b.name == end_effector:
                return b
        names = ", ".join(b.name for b in self.branches)
        raise NotSupportedError(f"no end effector {quote(end_effector)}; end effectors: {names}")

    def chain(self, end_effector: str | int | None = None, *, with_tool: bool = True) -> Chain:
        """The serial chain base → end effector (base transform, segments, tool)."""
        steps: list[Step] = list(self.base)
        for index in self.branch(end_effector).segments:
            steps.extend(self.segments[index].steps)
        if with_tool:
            steps.extend(self.tool)
        return Chain(tuple(steps))

    def joints(self, end_effector: str | int | None = None) -> tuple[int, ...]:
        """Indices into the full ``q`` of the joints along a branch, in chain order."""
        out = []
        for index in self.branch(end_effector).segments:
            joint = self.segments[index].joint
            if joint is not None:
                out.append(joint)
        return tuple(out)


def _pose_step(pose: Pose) -> Fixed:
    return Fixed(xyz=pose.xyz, rpy=pose.rpy)


def _dot(a: tuple[Real, ...], b: tuple[Real, ...]) -> Real:
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def _foot_on_axis(point: tuple[Real, Real, Real], mt: ModuleType) -> tuple[Real, Real, Real]:
    """Foot of the perpendicular from ``point`` onto the type's joint axis (type units)."""
    assert mt.joint is not None
    p, u = mt.joint.point, mt.joint.axis
    rel = (point[0] - p[0], point[1] - p[1], point[2] - p[2])
    t = _dot(rel, u)
    return (p[0] + t * u[0], p[1] + t * u[1], p[2] + t * u[2])


class _Builder:
    def __init__(self, description: RobotDescription) -> None:
        self.unit = description.units.length
        self.instances = {inst.name: inst for inst in description.instances}
        self.segments: list[Segment] = []
        self.leaves: list[int] = []
        self.next_joint = 0
        self.attachments = dict(description.attachments)
        self.lead: list[Step] = []  # steps the next segment starts with (a branch's mount)
        self.open_end: Instance | None = None  # instance whose output surface is pending

    def module_type(self, inst: Instance) -> ModuleType | None:
        """The instance's type with its lengths in the robot's unit."""
        mt = inst.module_type
        return None if mt is None else mt.in_length_unit(self.unit)

    def joint_steps(self, inst: Instance) -> list[Step]:
        if inst.dh is not None:
            dh = inst.dh
            joint = {Kind.R: "R", Kind.D: "D"}.get(inst.kind)
            if dh.flip and joint is not None:  # the joint about (along) −z, after the row
                down = (Real(0), Real(0), Real(-1))
                move: Step = Revolute(axis=down) if joint == "R" else Prismatic(axis=down)
                return [MDH(dh.alpha, dh.a, dh.theta, dh.d, joint=None), move]
            return [MDH(dh.alpha, dh.a, dh.theta, dh.d, joint=joint)]  # type: ignore[arg-type]
        mt = self.module_type(inst)
        assert mt is not None
        if inst.kind is Kind.L or mt.joint is None:
            return []
        if inst.kind is Kind.R:
            return [Revolute(axis=mt.joint.axis, point=mt.joint.point)]
        return [Prismatic(axis=mt.joint.axis)]

    def output_steps(self, inst: Instance, code: int | None = None) -> list[Step]:
        """Steps to the output surface: the term's own code, or ``code`` if given."""
        if inst.dh is not None:
            return []
        mt = self.module_type(inst)
        assert mt is not None
        return [_pose_step(mt.surface(inst.term.surface if code is None else code))]

    def cross_steps(self, inst: Instance, following: Instance, first: bool) -> list[Step]:
        """From ``inst``'s moving frame to the mount frame of the next × member.

        The group's centre is the foot, on the first member's axis, of that member's
        output surface; every later member is mounted with its axis through the centre,
        so all the group's axes meet there.
        """
        steps: list[Step] = []
        mt = self.module_type(inst)
        if inst.dh is None and mt is not None and mt.joint is not None:
            surface = mt.surface(inst.term.surface)
            origin = surface.xyz if first else (Real(0), Real(0), Real(0))
            steps.append(Fixed(xyz=_foot_on_axis(origin, mt), rpy=surface.rpy))
        nxt = self.module_type(following)
        if following.dh is None and nxt is not None and nxt.joint is not None:
            own = _foot_on_axis((Real(0), Real(0), Real(0)), nxt)
            if any(not v.is_zero for v in own):
                steps.append(Fixed(xyz=(-own[0], -own[1], -own[2])))
        return steps

    def add(self, inst: Instance, steps: list[Step], parent: int | None, part: int = 0) -> int:
        joint = None
        if inst.is_joint:
            joint = self.next_joint
            self.next_joint += 1
        self.segments.append(Segment(inst.name, (*self.lead, *steps), joint, parent,
                                     lead=len(self.lead), part=part))
        self.lead = []
        return len(self.segments) - 1

    def add_parts(self, inst: Instance, tail: list[Step], parent: int | None) -> int:
        """The segments of a module with several joints, one per joint; ``tail`` (the
        output surface, or nothing) ends the last."""
        mt = self.module_type(inst)
        assert mt is not None
        for k, joint in enumerate(mt.joints, start=1):
            step: Step = (Revolute(axis=joint.axis, point=joint.point)
                          if joint.kind is Kind.R else Prismatic(axis=joint.axis))
            parent = self.add(inst, [step, *(tail if k == mt.dof else [])], parent, part=k)
        assert parent is not None
        return parent

    def last_output(self, inst: Instance, open_end: bool) -> list[Step]:
        """Output steps of the last instance placed; deferred when a sum follows, so
        that each branch can mount on its own surface."""
        if open_end:
            self.open_end = inst
            return []
        return self.output_steps(inst)

    def place(self, expr: Expr, parent: int | None, open_end: bool = False) -> int | None:
        """Mount ``expr`` on segment ``parent``; return the segment its output is on
        (``None`` when it ends in a sum, whose branches are recorded as leaves).
        With ``open_end`` the last instance's output surface is left to the branches."""
        if isinstance(expr, Term):
            inst = self.instances[expr.name]
            if inst.dof > 1:
                return self.add_parts(inst, self.last_output(inst, open_end), parent)
            return self.add(inst, self.joint_steps(inst) + self.last_output(inst, open_end),
                            parent)
        if isinstance(expr, Cross):
            members = [self.instances[t.name] for t in expr.terms()]
            for k, inst in enumerate(members):
                tail = (self.last_output(inst, open_end) if k == len(members) - 1
                        else self.cross_steps(inst, members[k + 1], first=k == 0))
                parent = self.add(inst, self.joint_steps(inst) + tail, parent)
            return parent
        if isinstance(expr, Serial):
            for k, item in enumerate(expr.items):
                is_last = k == len(expr.items) - 1
                if isinstance(item, Parallel) and not is_last:
                    raise NotSupportedError(
                        f"'{item}' is followed by more modules, which closes kinematic loops "
                        "(a parallel mechanism); this serial/tree model cannot hold it: load "
                        "the robot with acdm.load(), which returns an "
                        "acdm.parallel.ParallelRobot for closed chains")
                before_sum = k == len(expr.items) - 2 and isinstance(expr.items[-1], Parallel)
                parent = self.place(item, parent, open_end=before_sum)
            return parent
        assert isinstance(expr, Parallel)
        carrier, self.open_end = self.open_end, None
        for branch in expr.items:
            first = branch.terms()[0].name
            code = self.attachments.get(first)
            if carrier is not None:
                self.lead = self.output_steps(carrier, code)
            leaf = self.place(branch, parent)
            if leaf is not None:
                self.leaves.append(leaf)
        return None


def _paths(segments: list[Segment], leaves: list[int]) -> tuple[Branch, ...]:
    branches = []
    for leaf in leaves:
        path: list[int] = []
        node: int | None = leaf
        while node is not None:
            path.append(node)
            node = segments[node].parent
        path.reverse()
        name = segments[leaf].instance
        branches.append(Branch(name=name, segments=tuple(path)))
    return tuple(branches)


def build_model(description: RobotDescription) -> KinematicModel:
    """Build the kinematic model of a checked robot description.

    Raises:
        NotSupportedError: the expression closes kinematic loops (``B·(C1 + C2)·P``).
    """
    builder = _Builder(description)
    leaf = builder.place(description.expression, None)
    if leaf is not None:
        builder.leaves.append(leaf)
    base = (_pose_step(description.base),) if description.base is not None else ()
    tool = (_pose_step(description.tool),) if description.tool is not None else ()
    return KinematicModel(segments=tuple(builder.segments),
                          branches=_paths(builder.segments, builder.leaves),
                          base=base, tool=tool, length_unit=builder.unit)
