"""The operations of a reconfiguration, in an order a technician can follow.

From a :class:`~acdm.reconfig.matching.Matching` the operations follow: every join of
A that is not kept is undone (*detach*), every kept join that moves is *turned*,
every module played by one of another type is *swapped*, every join of B that is not
kept is made (*attach*). They are done in that order — detaches proximal first (a
piece comes off whole, then spare modules are taken apart on the bench), then turns
and swaps, then attaches proximal first (each piece goes onto the robot) — and after
every step the robot (what stands on the base) is checked
(:func:`acdm.reconfig.check.is_robot`). When one operation would leave a robot the
algebra cannot write (a closed chain's leg hanging from its platform), the following
operations join the same step: the technician holds the loose part until the robot
is whole again.

A module of B that A lacks comes from A's leftovers when a spare one of its type is
there, else from the inventory.
"""

from __future__ import annotations

from collections.abc import Hashable
from dataclasses import dataclass, replace

from acdm.catalog.types import Catalog
from acdm.description import RobotDescription
from acdm.errors import ModelError
from acdm.reconfig.assembly import LOOP, Assembly, Join, Module
from acdm.reconfig.check import is_robot
from acdm.reconfig.costs import Costs
from acdm.reconfig.matching import Matching, surface_class
from acdm.reconfig.rebuild import term_name
from acdm.reconfig.safety import RestCheck, bench_pieces, mount, overfull, rest_check
from acdm.reconfig.words import place, turn_text

__all__ = ["Operation", "Step", "order_operations"]


@dataclass(frozen=True)
class Operation:
    """One physical operation.

    Attributes:
        kind: ``detach``, ``turn``, ``swap`` or ``attach``.
        module: The module that comes off, turns, is swapped in, or goes on.
        parent: The module it is (or was) mounted on; ``None``: the robot's base.
        cost: What it costs (:class:`~acdm.reconfig.costs.Costs`).
        text: The operation in words.
        on_robot: Done on the robot (``False``: on the bench).
        piece: Modules that come off or go on together (detach, attach).
        old: Module swapped out (swap).
        source: Where an attached module comes from: ``inventory``, ``leftovers`` or
            ``bench`` (a piece set aside by an earlier detach).
    """

    kind: str
    module: str
    parent: str | None
    cost: float
    text: str
    on_robot: bool = True
    piece: tuple[str, ...] = ()
    old: str | None = None
    source: str | None = None


@dataclass(frozen=True)
class Step:
    """Operations done together, and the state after them (checked:
    :mod:`acdm.reconfig.safety`).

    Attributes:
        operations: One operation, or several done while the technician holds a part
            (a loop opened, a module taken off its mount while another moves there).
        robot: What stands on the base after the step, or ``None`` when nothing does.
        bench: The pieces of two or more modules set aside: their modules and their
            description standing on their first module (``None``: not writable).
        rest: The self-collision check at rest (:data:`acdm.reconfig.safety.REST`) of
            the robot and of each bench piece.
    """

    operations: tuple[Operation, ...]
    robot: RobotDescription | None
    bench: tuple[tuple[tuple[str, ...], RobotDescription | None], ...] = ()
    rest: tuple[RestCheck, ...] = ()


class _State:
    """The modules on the robot and on the bench, and the joins between them."""

    def __init__(self, a: Assembly, b: Assembly) -> None:
        self.modules = {m.name: m for m in a.modules}
        self.joins = list(a.joins)
        self.tool = dict(a.tool)
        self.a, self.b = a, b
        self.catalog = _merged(a.catalog, b.catalog)

    def _reach(self, frontier: list[str]) -> set[str]:
        """Modules connected to ``frontier`` (through any join, not through the base)."""
        seen: set[str] = set()
        while frontier:
            name = frontier.pop()
            if name in seen:
                continue
            seen.add(name)
            frontier += [j.child for j in self.joins if j.parent == name]
            frontier += [j.parent for j in self.joins if j.child == name and j.parent]
        return seen

    def on_robot(self) -> set[str]:
        """The modules of the robot: those connected to the base."""
        return self._reach([j.child for j in self.joins if j.parent is None])

    def piece(self, name: str) -> tuple[str, ...]:
        """The modules connected to ``name``, in module order."""
        seen = self._reach([name])
        return tuple(m for m in self.modules if m in seen)

    def robot(self, name: str, final: bool) -> Assembly:
        names = self.on_robot()
        closed = self.b if any(j.style == LOOP for j in self.b.joins) else self.a
        return Assembly(
            name=name, modules=tuple(m for n, m in self.modules.items() if n in names),
            joins=tuple(j for j in self.joins if j.child in names),
            tool=tuple((n, c) for n, c in self.tool.items() if n in names),
            units=self.a.units, base=(self.b if final else self.a).base,
            tool_pose=(self.b if final else self.a).tool_pose,
            actuated=self.actuated, platform_home=closed.platform_home, catalog=self.catalog)

    actuated: tuple[str, ...] = ()


def _merged(a: Catalog | None, b: Catalog | None) -> Catalog | None:
    if a is None or b is None:
        return a or b
    names = set(b.names)
    return Catalog((*b.types, *(t for t in a.types if t.name not in names)))


class _Planner:
    def __init__(self, a: Assembly, b: Assembly, m: Matching, costs: Costs, *,
                 collisions: bool = True) -> None:
        self.a, self.b, self.m, self.costs = a, b, m, costs
        self.collisions = collisions
        self.state = _State(a, b)
        self.names: dict[str, str] = {}      # B name -> working name
        self.sources: dict[str, str] = {}    # working name -> inventory / leftovers
        self.renamed: dict[str, str] = {}    # module swapped out -> the one swapped in
        self._name_modules()
        self.state.actuated = tuple(dict.fromkeys(
            [*a.actuated, *(self.names[n] for n in b.actuated if n in self.names)]))

    def _name_modules(self) -> None:
        a, b = self.a, self.b
        used = {term_name(m.name)[1] for m in a.modules}
        matched_a = {p for p, _ in self.m.modules}
        spare = [m for m in a.modules if m.name not in matched_a]
        for pa, pb in self.m.modules:
            ma, mb = a.module(pa), b.module(pb)
            if ma.identity == mb.identity:
                self.names[pb] = pa
        for mb in b.modules:
            if mb.name in self.names:
                continue
            reuse = next((s for s in spare if s.identity == mb.identity), None)
            if reuse is not None:
                spare.remove(reuse)
                self.names[mb.name] = reuse.name
                self.sources[reuse.name] = "leftovers"
                continue
            kind, position = term_name(mb.name)
            if position in used:
                position = max(used) + 1
            used.add(position)
            name = f"{kind.value}{position}"
            self.names[mb.name] = name
            self.sources[name] = "inventory"

    # -- the operations, applied to the state --------------------------------------------

    def detach(self, j: Join) -> Operation:
        s = self.state
        robot = s.on_robot()
        s.joins.remove(j)
        after = s.on_robot()
        on = j.child in robot
        piece = tuple(n for n in s.modules if n in robot and n not in after) if on \
            else s.piece(j.child)
        what = " · ".join(piece) if len(piece) > 1 else j.child
        where = place(j.at, j.style, j.onto, j.parent)
        if on and not piece:
            text = f"open the loop: undo the connector of {j.child} on {where} (hold it)"
        else:
            text = (f"detach {what} from {where}" if on
                    else f"on the bench, separate {j.child} from {j.parent}")
        return Operation("detach", j.child, j.parent, self.costs.detach, text, on, piece)

    def turn(self, ja: Join, jb: Join) -> Operation:
        s = self.state
        new = Join(ja.parent, ja.child, jb.at, jb.style, jb.onto)
        s.joins[s.joins.index(ja)] = new
        child = s.modules[ja.child]
        dh = self.b.module(jb.child).dh
        on = ja.child in s.on_robot()
        text = turn_text(ja, jb, child.dh, dh, self.a.units.length)
        if child.dh != dh:
            s.modules[ja.child] = replace(child, dh=dh)
        return Operation("turn", ja.child, ja.parent, self.costs.turn,
                         text if on else f"on the bench, {text}", on)

    def swap(self, old: str, mb: Module) -> Operation:
        s = self.state
        new_name = self.names[mb.name]
        self.renamed[old] = new_name
        on = old in s.on_robot()
        s.modules = {(new_name if k == old else k): (
            replace(mb, name=new_name, dh=v.dh) if k == old else v) for k, v in s.modules.items()}
        s.joins = [Join(new_name if j.parent == old else j.parent,
                        new_name if j.child == old else j.child, j.at, j.style, j.onto)
                   for j in s.joins]
        if old in s.tool:
            s.tool[new_name] = s.tool.pop(old)
        parent = next((j.parent for j in s.joins if j.child == new_name), None)
        source = self.sources.get(new_name, "inventory")
        text = (f"swap {s.a.module(old).describe()} for {mb.type or mb.kind.value} "
                f"(now {new_name}, from the {source})")
        return Operation("swap", new_name, parent, self.costs.swap, text, on, old=old,
                         source=source)

    def attach(self, jb: Join) -> Operation:
        s = self.state
        parent = None if jb.parent is None else self.names[jb.parent]
        child = self.names[jb.child]
        mb = self.b.module(jb.child)
        source = "bench"
        if child not in s.modules:
            s.modules[child] = replace(mb, name=child)
            source = self.sources.get(child, "inventory")
            if jb.child in dict(self.b.tool):
                s.tool[child] = dict(self.b.tool)[jb.child]
        else:
            if self.sources.get(child) == "leftovers":
                source = "leftovers"
            s.modules[child] = replace(s.modules[child], dh=mb.dh)
        closing = child in s.on_robot()
        piece = () if closing else s.piece(child)
        s.joins.append(Join(parent, child, jb.at, jb.style, jb.onto))
        if closing:
            return Operation("attach", child, parent, self.costs.attach,
                             f"close the loop: join {child} to "
                             f"{place(jb.at, jb.style, jb.onto, parent)}", True, ())
        what = " · ".join(piece) if len(piece) > 1 else child
        label = f"{what} ({mb.type or mb.kind.value}, from the {source})" if source != "bench" \
            else f"{what} (set aside)"
        text = f"attach {label} to {place(jb.at, jb.style, jb.onto, parent)}"
        return Operation("attach", child, parent, self.costs.attach, text,
                         parent is None or parent in s.on_robot(), piece, source=source)

    # -- the order ------------------------------------------------------------------------

    def operations(self) -> list[tuple[str, tuple[Hashable, ...]]]:
        kept_a = {ja for ja, _, _ in self.m.kept}
        kept_b = {jb for _, jb, _ in self.m.kept}
        # a mount holds one module at a time: what leaves a mount (the base included)
        # leaves before anything arrives there
        gone = [j for j in self.a.joins if j not in kept_a]
        new = [j for j in self.b.joins if j not in kept_b]
        ops: list[tuple[str, tuple[Hashable, ...]]] = []
        ops += [("detach", (j,)) for j in gone if j.parent is not None]
        ops += [("turn", (ja, jb)) for ja, jb in self._turn_order()]
        # (a spare module swapped in elsewhere leaves the base first)
        ops += [("detach", (j,)) for j in gone if j.parent is None]
        ops += [("swap", (pa, self.b.module(pb))) for pa, pb in self.m.modules
                if self.a.module(pa).identity != self.b.module(pb).identity]
        ops += [("attach", (j,)) for j in new if j.parent is None]
        ops += [("attach", (j,)) for j in new if j.parent is not None]
        return ops

    def _turn_order(self) -> list[tuple[Join, Join]]:
        """The turns, each after the turn that frees its new mount (a cycle of turns
        that trade mounts is done in one step, the first module held)."""
        turns = [(ja, jb) for ja, jb, turned in self.m.kept if turned]
        out: list[tuple[Join, Join]] = []
        pending = list(turns)
        while pending:
            occupied = {mount(ja) for ja, _ in pending}
            ready = [t for t in pending if (t[0].parent, mount(t[1])[1]) not in occupied
                     or mount(t[0]) == (t[0].parent, mount(t[1])[1])]
            pick = ready[0] if ready else pending[0]
            out.append(pick)
            pending.remove(pick)
        return out

    def _free_turns(self, final: bool) -> None:
        """Kept joins on surfaces of one symmetry class: re-seated at no cost (the joint
        absorbs it) — first onto a surface both classes share (before a swap of the
        parent), at the end onto B's own code."""
        s = self.state
        for ja, jb, turned in self.m.kept:
            if turned or ja.at == jb.at or not isinstance(jb.at, int):
                continue
            cur = self._current(ja)
            code = jb.at
            if not final and isinstance(ja.at, int) and ja.parent is not None:
                assert jb.parent is not None
                both = surface_class(self.a, self.a.module(ja.parent), ja.at) & \
                    surface_class(self.b, self.b.module(jb.parent), jb.at)
                code = jb.at if jb.at in both else min(both)
            moved = replace(cur, at=code)
            if not final and any(mount(j) == mount(moved) for j in s.joins if j != cur):
                continue  # that surface is taken: the last step re-seats it
            s.joins[s.joins.index(cur)] = moved

    def run(self, ops: list[tuple[str, tuple[Hashable, ...]]] | None = None, *,
            complete: bool = True) -> list[Step]:
        """The steps of ``ops`` (default: :meth:`operations`, in their order); with
        ``complete=False`` the first operations of a plan only (the operations still held
        at the end are left out, and the last step is not the target robot)."""
        steps: list[Step] = []
        held: list[Operation] = []
        ops = self.operations() if ops is None else ops
        self._free_turns(final=False)
        if not ops and complete:
            self._free_turns(final=True)
        for k, (kind, args) in enumerate(ops):
            if kind == "turn":
                ja, jb = args
                assert isinstance(ja, Join) and isinstance(jb, Join)
                # joins renamed by earlier swaps are looked up by their modules
                ja = self._current(ja)
                op = self.turn(ja, jb)
            elif kind == "detach":
                assert isinstance(args[0], Join)
                op = self.detach(self._current(args[0]))
            elif kind == "swap":
                old, mb = args
                assert isinstance(old, str) and isinstance(mb, Module)
                op = self.swap(old, mb)
            else:
                assert isinstance(args[0], Join)
                op = self.attach(args[0])
            held.append(op)
            last = complete and k == len(ops) - 1
            if last:
                self.state.tool = {self.names[n]: c for n, c in self.b.tool}
                self._free_turns(final=True)
            step = self._step(tuple(held), f"{self.b.name}-step-{len(steps) + 1}", last)
            if step is not None:
                steps.append(step)
                held = []
        if held and complete:
            raise ModelError("the plan ends with a robot that is not valid; this is a bug "
                             f"(last operations: {'; '.join(o.text for o in held)})")
        return steps

    def _step(self, ops: tuple[Operation, ...], name: str, final: bool) -> Step | None:
        """The step after ``ops`` when the state is physically valid
        (:mod:`acdm.reconfig.safety`), else ``None`` (the next operation joins it)."""
        s = self.state
        if overfull(s.joins):
            return None
        assembly = s.robot(name, final)
        robot = None
        if assembly.modules:
            robot = is_robot(assembly)
            if robot is None:
                return None
        on = s.on_robot()
        bench = bench_pieces(s.modules, s.joins, on, assembly)
        rest: list[RestCheck] = []
        if self.collisions:
            if robot is not None:
                rest.append(rest_check(robot))
            for names, piece in bench:
                where = "bench: " + " · ".join(names)
                rest.append(rest_check(piece, where) if piece is not None else RestCheck(
                    where, False, reason="a piece the algebra cannot write"))
        return Step(ops, robot, tuple(bench), tuple(rest))

    def _current(self, j: Join) -> Join:
        ends = tuple(None if n is None else self.renamed.get(n, n) for n in (j.parent, j.child))
        for cur in self.state.joins:
            if (cur.parent, cur.child) == ends:
                return cur
        raise ModelError(f"join {j.parent} → {j.child} is not in the assembly")  # pragma: no cover


def order_operations(a: Assembly, b: Assembly, m: Matching, costs: Costs, *,
                     collisions: bool = True) -> tuple[list[Step], dict[str, str]]:
    """The steps that turn ``a`` into ``b`` (module docstring) and the working name of
    each module of ``b`` (``collisions``: check each state at rest)."""
    planner = _Planner(a, b, m, costs, collisions=collisions)
    return planner.run(), planner.names
