"""An assembly back to a robot description: the expression, bindings and keys that
describe it (the inverse of :func:`acdm.reconfig.assembly.assembly_of`).

Used for every intermediate assembly of a plan: it must be a robot the algebra can
write and :func:`acdm.description.describe` accepts. What the algebra cannot write
raises :class:`~acdm.errors.ExpressionError` with the reason (e.g. a leg of a closed
chain hanging from the platform, a module carrying a ``×`` group and a branch).

>>> import acdm
>>> d = acdm.load("examples/torso-two-arms.yaml").description
>>> r = describe_assembly(assembly_of(d))
>>> str(r.expression), r.attachments
('R¹ · L⁸₃ · (R²₂ · R³₂ · R⁴ + R⁵₂ · R⁶₂ · R⁷)', (('R5', 5),))
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence

from acdm.algebra.ast import Expr, Kind, Term, cross, parallel, serial
from acdm.catalog.builtin import builtin_catalog
from acdm.catalog.types import Pose
from acdm.description import Binding, BranchAnchors, RobotDescription, describe
from acdm.errors import ExpressionError
from acdm.reconfig.assembly import CROSS, LOOP, Assembly, Join, assembly_of

__all__ = ["assembly_of", "describe_assembly", "term_name"]


def term_name(name: str) -> tuple[Kind, int]:
    """Kind letter and position number of an instance name (``R12`` → R, 12)."""
    return Kind(name[0]), int(name[1:])


class _Writer:
    def __init__(self, a: Assembly) -> None:
        self.a = a
        self.kids: dict[str | None, list[Join]] = {}
        self.ups: dict[str, list[Join]] = {}
        for j in a.joins:
            self.kids.setdefault(j.parent, []).append(j)
            self.ups.setdefault(j.child, []).append(j)
        self.tool = dict(a.tool)
        self.attach: dict[str, int] = {}
        self.anchors: dict[str, BranchAnchors] = {}

    def surface(self, name: str) -> int | None:
        """The module's code ``y``: where its next module (or the tool) goes."""
        kids = [j for j in self.kids.get(name, []) if isinstance(j.at, int)]
        if not kids:
            return self.tool.get(name)
        return Counter(j.at for j in kids).most_common(1)[0][0]  # type: ignore[return-value]

    def term(self, name: str) -> Term:
        """The term of ``name``; its surface code only where it means something (not the
        type's default surface, which the expression gives when the code is left out)."""
        kind, position = term_name(name)
        code = self.surface(name)
        m = self.a.module(name)
        catalog = self.a.catalog or builtin_catalog()
        if code is not None and m.dh is None and m.type is not None \
                and m.type in catalog.names and catalog[m.type].default_surface == code:
            code = None
        return Term(kind, position, code)

    def group(self, name: str) -> tuple[Expr, str]:
        """The module (and any ``×`` group it starts); the name of the group's last."""
        members = [name]
        while True:
            kids = self.kids.get(members[-1], [])
            crossing = [j for j in kids if j.style == CROSS]
            if not crossing:
                break
            if len(kids) > 1:
                raise ExpressionError(
                    f"{members[-1]} carries a '×' group and another module; the algebra "
                    "cannot write that")
            members.append(crossing[0].child)
        return cross(*(self.term(m) for m in members)), members[-1]

    def chain(self, name: str, stop: str | None = None) -> Expr:
        """The expression of ``name`` and everything mounted beyond it."""
        head, last = self.group(name)
        if last == stop:
            return head
        kids = self.kids.get(last, [])
        if any(j.style == LOOP for j in kids):
            raise ExpressionError(f"a leg ending at {last} is open")
        if not kids:
            return head
        if len(kids) == 1:
            return serial(head, self.chain(kids[0].child, stop))
        y = self.surface(last)
        for j in kids:
            self._branch_at(j, y)
        return serial(head, parallel(*(self.chain(j.child, stop) for j in kids)))

    def _branch_at(self, j: Join, y: int | None) -> None:
        if j.at == y or j.at is None:
            return
        if isinstance(j.at, Pose):
            raise ExpressionError(f"{j.child} is on an anchor pose of {j.parent}; only "
                                  "the legs of a closed chain can be")
        self.attach[j.child] = j.at

    def closed(self, platform: str, loops: Sequence[Join]) -> Expr:
        """``prefix · (leg1 + … + legk) · platform …``."""
        firsts = []
        for j in loops:
            node = j.parent
            assert node is not None
            while True:
                ups = self.ups.get(node, [])
                if len(ups) != 1:
                    raise ExpressionError(f"the leg through {j.parent} is not a chain")
                up = ups[0]
                if up.parent is None or len(self.kids.get(up.parent, [])) > 1:
                    break
                node = up.parent
            firsts.append(up)
        carriers = {f.parent for f in firsts}
        if len(carriers) != 1 or len(self.kids.get(firsts[0].parent, [])) != len(loops):
            raise ExpressionError(f"the legs of platform {platform} do not start on one "
                                  "module that carries nothing else")
        carrier = firsts[0].parent
        legs = []
        for f, j in zip(firsts, loops, strict=True):
            assert j.parent is not None
            legs.append(self.chain(f.child, stop=j.parent))
            y = None if carrier is None else self.surface(carrier)
            base = None if f.at == y else f.at
            self.anchors[f.child] = BranchAnchors(f.child, base, j.onto)
        total: Expr = serial(parallel(*legs), self.chain(platform))
        if carrier is not None:
            root = carrier
            while (up_parent := self.ups[root][0].parent) is not None:
                root = up_parent
            total = serial(self.chain(root, stop=carrier), total)
        return total

    def expression(self) -> Expr:
        loops = [j for j in self.a.joins if j.style == LOOP]
        if loops:
            platforms = {j.child for j in loops}
            if len(platforms) != 1:
                raise ExpressionError("more than one platform; one closed sum is supported")
            platform = platforms.pop()
            if len(loops) != len(self.ups[platform]) or len(loops) < 2:
                raise ExpressionError(f"platform {platform} is held by one leg only")
            return self.closed(platform, loops)
        roots = self.kids.get(None, [])
        if not roots:
            raise ExpressionError("no module stands on the base")
        if any(len(v) > 1 for v in self.ups.values()):
            raise ExpressionError("a module is mounted on two others")
        if len(roots) == 1:
            return self.chain(roots[0].child)
        for j in roots:
            if j.at is not None:
                raise ExpressionError("branches on the base cannot have surface codes")
        return parallel(*(self.chain(j.child) for j in roots))


def describe_assembly(a: Assembly, *, path: str = "<assembly>") -> RobotDescription:
    """The checked description of assembly ``a`` (its units, base, tool and keys).

    Raises:
        ExpressionError: The algebra cannot write ``a``.
        RobotFileError: :func:`~acdm.description.describe` rejects it.
    """
    w = _Writer(a)
    expression = w.expression()
    placed = {t.name for t in expression.terms()}
    if placed != {m.name for m in a.modules}:
        missing = sorted({m.name for m in a.modules} - placed)
        raise ExpressionError(f"module(s) {', '.join(missing)} are not connected to the base")
    bindings = {}
    for m in a.modules:
        generic = term_name(m.name)[0] is Kind.N
        bindings[m.name] = Binding(type=m.type, kind=m.kind if generic and m.type is None
                                   else None, dh=m.dh)
    closed = any(j.style == LOOP for j in a.joins)
    actuated = tuple(n for n in a.actuated if n in placed) if closed else ()
    return describe(a.name, expression, bindings, a.catalog or builtin_catalog(),
                    units=a.units, base=a.base, tool=a.tool_pose, attachments=w.attach,
                    branches=w.anchors if closed else None, actuated=actuated,
                    platform_home=a.platform_home if closed else None, path=path)
