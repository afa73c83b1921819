"""A robot as a physical assembly: modules and the connectors that join them.

The expression says which module is mounted on which; here that is spelled out as a
graph. A :class:`Module` is one physical module (its kind, its catalog type, its
explicit D-H mount if it has one). A :class:`Join` is one connector pair in use: the
child module mounted on the parent module (``parent=None``: on the robot's base) at a
place ``at`` of the parent (a surface code, an anchor pose, or ``None`` for the
parent's only output), in a style (``·`` face to face, ``×`` axes through one point,
``loop``: a leg's end on the platform of a closed sum, at ``onto`` on the platform).

How the expression maps to joins (``acdm.kinematics.model`` gives the geometry):

- ``A · B``: B on A's output surface (its code ``y``, default surface when omitted);
- ``A × B``: the same connector, style ``×``;
- ``B · (C1 + C2)``: each branch's first module on B, at its ``attach`` code (B's own
  code otherwise); a sum that starts the expression stands on the base;
- ``B · (C1 + … + Ck) · P``: the legs on B (``branches.*.base``), and the platform P on
  each leg's last module (``branches.*.platform`` is the ``onto`` of that join).

The surface code of a module that carries nothing (an end effector) only says where
the tool frame is; it is kept apart (:attr:`Assembly.tool`) because no module is
moved to change it.

>>> import acdm
>>> a = assembly_of(acdm.load("examples/torso-two-arms.yaml").description)
>>> [(j.parent, j.child, j.at) for j in a.joins][:4]
[(None, 'R1', None), ('R1', 'L8', 1), ('L8', 'R2', 3), ('R2', 'R3', 2)]
"""

from __future__ import annotations

from collections.abc import Hashable, Iterator
from dataclasses import dataclass, field

from acdm.algebra.ast import Cross, Expr, Kind, Parallel, Serial, Term
from acdm.catalog.types import Catalog, Pose
from acdm.description import DHParams, RobotDescription, Units

__all__ = ["Assembly", "Join", "Module", "assembly_of"]

#: Join styles: face to face (``·``), axes meeting at one point (``×``), leg on platform.
SERIAL, CROSS, LOOP = "·", "×", "loop"


@dataclass(frozen=True)
class Module:
    """One physical module.

    Attributes:
        name: Its instance name in the robot (``R3``).
        kind: R, D or L (resolved for ``N`` terms).
        type: Catalog type name, or ``None`` for a kinematics-only instance.
        dh: Explicit D-H parameters (how it is mounted), or ``None``.
    """

    name: str
    kind: Kind
    type: str | None
    dh: DHParams | None = None

    @property
    def identity(self) -> tuple[str, str | None]:
        """What makes two modules interchangeable: kind and type."""
        return (self.kind.value, self.type)

    def describe(self) -> str:
        """``R3 (Type2)``."""
        return f"{self.name} ({self.type or self.kind.value + ', no type'})"


@dataclass(frozen=True)
class Join:
    """One connector in use: ``child`` mounted on ``parent`` (see the module docstring).

    Attributes:
        parent: Parent module name, ``None`` for the robot's base.
        child: Child module name.
        at: Where on the parent: a surface code, an anchor :class:`Pose`, or ``None``.
        style: ``·``, ``×`` or ``loop``.
        onto: For a ``loop`` join, where on the platform (code, pose or ``None``).
    """

    parent: str | None
    child: str
    at: int | Pose | None
    style: str = SERIAL
    onto: int | Pose | None = None

    @property
    def place(self) -> tuple[Hashable, ...]:
        """Everything but the two modules: where and how they are joined."""
        return (self.at, self.style, self.onto)


@dataclass(frozen=True)
class Assembly:
    """A robot as modules and joins, plus what is not a module (units, base, tool).

    Attributes:
        name: The robot's name.
        modules: The modules, in expression order.
        joins: The joins, parents before children (expression order).
        tool: Surface code of each end module that carries the tool frame.
        units, base, tool_pose: As in the robot file.
        actuated: Actuated joints of a closed chain.
        platform_home: Nominal platform pose of a closed chain.
        catalog: The catalog the types come from.
    """

    name: str
    modules: tuple[Module, ...]
    joins: tuple[Join, ...]
    tool: tuple[tuple[str, int], ...] = ()
    units: Units = field(default_factory=Units)
    base: Pose | None = None
    tool_pose: Pose | None = None
    actuated: tuple[str, ...] = ()
    platform_home: Pose | None = None
    catalog: Catalog | None = field(default=None, compare=False, repr=False)

    def module(self, name: str) -> Module:
        """The module called ``name``."""
        for m in self.modules:
            if m.name == name:
                return m
        raise KeyError(name)

    def children(self, name: str | None) -> tuple[Join, ...]:
        """Joins whose parent is ``name`` (``None``: the base)."""
        return tuple(j for j in self.joins if j.parent == name)

    def parents(self, name: str) -> tuple[Join, ...]:
        """Joins whose child is ``name``."""
        return tuple(j for j in self.joins if j.child == name)


def _resolved(term: Term, description: RobotDescription) -> int | None:
    inst = description.instance(term.name)
    if inst.dh is not None or inst.module_type is None:
        return None
    return term.surface if term.surface is not None else inst.module_type.default_surface


class _Builder:
    """Walks an expression and records its joins."""

    def __init__(self, d: RobotDescription) -> None:
        self.d = d
        self.joins: list[Join] = []
        self.attach = dict(d.attachments)
        self.anchors = {b.name: b for b in d.branches}

    def out(self, term: Term) -> int | None:
        return _resolved(term, self.d)

    def mount(self, parents: list[Term | None], expr: Expr, *, first_of_branch: bool = False,
              style: str = SERIAL) -> list[Term]:
        """Mount ``expr`` on each of ``parents``; return the modules things go on next."""
        if isinstance(expr, Term):
            for p in parents:
                self.joins.append(self._join(p, expr, first_of_branch, style,
                                             loop=len(parents) > 1))
            return [expr]
        if isinstance(expr, Serial):
            current: list[Term | None] = list(parents)
            exits: list[Term] = []
            for k, item in enumerate(expr.items):
                exits = self.mount(current, item, first_of_branch=first_of_branch and k == 0)
                current = list(exits)
            return exits
        if isinstance(expr, Cross):
            exits = self.mount(parents, expr.items[0], first_of_branch=first_of_branch)
            for item in expr.items[1:]:
                exits = self.mount(list(exits), item, style=CROSS)
            return exits
        assert isinstance(expr, Parallel)
        ends: list[Term] = []
        for branch in expr.items:
            ends += self.mount(parents, branch, first_of_branch=True)
        return ends

    def _join(self, parent: Term | None, child: Term, first: bool, style: str, *,
              loop: bool) -> Join:
        if loop:  # the platform of a closed sum, on a leg's last module
            assert parent is not None
            leg = next((a for a in self.anchors.values() if self._leg_end(a.name) == parent),
                       None)
            return Join(parent.name, child.name, self.out(parent), LOOP,
                        leg.platform if leg is not None else None)
        at: int | Pose | None = None if parent is None else self.out(parent)
        if first and child.name in self.attach:
            at = self.attach[child.name]
        anchor = self.anchors.get(child.name) if first else None
        if anchor is not None and anchor.base is not None:
            at = anchor.base
        return Join(None if parent is None else parent.name, child.name, at, style)

    def _leg_end(self, first: str) -> Term | None:
        for node in _walk(self.d.expression):
            if isinstance(node, Parallel):
                for leg in node.items:
                    if leg.terms()[0].name == first:
                        return leg.terms()[-1]
        return None


def _walk(expr: Expr) -> Iterator[Expr]:
    stack = [expr]
    while stack:
        node = stack.pop()
        yield node
        if not isinstance(node, Term):
            stack.extend(node.items)


def assembly_of(description: RobotDescription) -> Assembly:
    """The modules and joins of a checked robot description (module docstring)."""
    b = _Builder(description)
    b.mount([None], description.expression)
    parents = {j.parent for j in b.joins}
    tool = tuple((t.name, code) for t in description.expression.terms()
                 if t.name not in parents and (code := b.out(t)) is not None)
    modules = tuple(Module(i.name, i.kind, i.module_type.name if i.module_type else None,
                           i.dh) for i in description.instances)
    return Assembly(name=description.name, modules=modules, joins=tuple(b.joins), tool=tool,
                    units=description.units, base=description.base,
                    tool_pose=description.tool, actuated=description.actuated,
                    platform_home=description.platform_home, catalog=description.catalog)
