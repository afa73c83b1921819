"""``acdm.reconfiguration(a, b)``: the cheapest build plan from robot A to robot B.

>>> import acdm
>>> plan = acdm.reconfiguration("examples/paper-6dof.yaml", "examples/paper-6dof-formula1.yaml")
>>> plan.cost, plan.same_mechanism
(0.0, True)
>>> plan = acdm.reconfiguration("examples/arm-6dof.yaml", "examples/spherical-wrist-6dof.yaml")
>>> plan.cost, [op.kind for op in plan.operations]
(2.0, ['turn', 'turn'])
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, Protocol

from acdm.description import RobotDescription
from acdm.errors import NotSupportedError
from acdm.reconfig.assembly import Assembly, assembly_of
from acdm.reconfig.costs import OPERATIONS, Costs
from acdm.reconfig.matching import match
from acdm.reconfig.plan import Operation, Step
from acdm.reconfig.reorder import plan_steps
from acdm.reconfig.safety import REST

__all__ = ["Reconfiguration", "RobotLike", "reconfiguration", "robot_description"]


class _HasDescription(Protocol):
    @property
    def description(self) -> RobotDescription:
        """The checked description."""


#: What :func:`reconfiguration` takes: a robot (``acdm.load``) or a description (files,
#: YAML text and mappings are read by :func:`acdm.reconfiguration`, a layer up).
RobotLike = _HasDescription | RobotDescription


def robot_description(robot: RobotLike) -> RobotDescription:
    """The description of ``robot``."""
    if isinstance(robot, RobotDescription):
        return robot
    return robot.description


@dataclass(frozen=True)
class Reconfiguration:
    """A build plan from robot ``source`` to robot ``target``.

    Attributes:
        source, target: The two robots.
        steps: The steps, in order; the robot after each is a checked description.
        cost: Total cost (sum over the operations).
        costs: The costs used.
        same_mechanism: The two robots are the same mechanism (no step).
        reason: Why they are, or ``""``.
        notes: What differs without moving a module (tool surface, base pose, …).
        names: Name of each module of ``target`` in the plan (spare modules get new
            names when theirs are taken).
    """

    source: RobotDescription
    target: RobotDescription
    steps: tuple[Step, ...]
    cost: float
    costs: Costs
    same_mechanism: bool = False
    reason: str = ""
    notes: tuple[str, ...] = ()
    names: Mapping[str, str] = field(default_factory=dict)

    @property
    def operations(self) -> tuple[Operation, ...]:
        """Every operation, in order."""
        return tuple(op for s in self.steps for op in s.operations)

    def counts(self) -> dict[str, int]:
        """How many operations of each kind."""
        return {k: sum(1 for op in self.operations if op.kind == k) for k in OPERATIONS}

    def to_data(self) -> dict[str, Any]:
        """The plan as JSON-ready data."""
        return {
            "from": {"name": self.source.name, "expression": str(self.source.expression)},
            "to": {"name": self.target.name, "expression": str(self.target.expression)},
            "cost": self.cost, "operations": self.counts(),
            "costs": {k: getattr(self.costs, k) for k in OPERATIONS},
            "same_mechanism": self.same_mechanism, "reason": self.reason,
            "notes": list(self.notes), "names": dict(self.names),
            "rest_pose": REST,
            "steps": [{"step": k,
                       "robot": None if s.robot is None else str(s.robot.expression),
                       "bench": [{"modules": list(names),
                                  "expression": None if d is None else str(d.expression)}
                                 for names, d in s.bench],
                       "rest": [{"where": r.where, "checked": r.checked,
                                 "colliding": [list(p) for p in r.pairs], "reason": r.reason}
                                for r in s.rest],
                       "operations": [{"kind": op.kind, "module": op.module,
                                       "parent": op.parent, "cost": op.cost,
                                       "on_robot": op.on_robot, "piece": list(op.piece),
                                       "old": op.old, "source": op.source, "text": op.text}
                                      for op in s.operations]}
                      for k, s in enumerate(self.steps, start=1)],
        }

    def text(self) -> str:
        """The plan in words: one numbered action a line, the robot (and the bench) after
        each step, and what collides at rest (:data:`acdm.reconfig.safety.REST`)."""
        head = (f"{self.source.name}: {self.source.expression}\n"
                f"  → {self.target.name}: {self.target.expression}")
        if not self.steps:
            lines = [head, f"no operation: {self.reason or 'the same assembly'}"]
        else:
            counts = ", ".join(f"{n} {k}" for k, n in self.counts().items() if n)
            lines = [head, f"{len(self.operations)} operations ({counts}), cost {self.cost:g}"]
            k = 0
            for s in self.steps:
                if len(s.operations) > 1:
                    lines.append(f"    actions {k + 1}–{k + len(s.operations)} in one go, "
                                 "holding the loose part until the last is done:")
                for op in s.operations:
                    k += 1
                    lines.append(f"{k:2d}. {op.text}")
                robot = "nothing on the base" if s.robot is None else str(s.robot.expression)
                lines.append(f"    robot: {robot}")
                if s.bench:
                    lines.append("    bench: " + "; ".join(
                        " · ".join(names) if d is None else str(d.expression)
                        for names, d in s.bench))
                lines += [f"    at rest ({REST}) {r.where}: "
                          + ", ".join(f"{a} – {b}" for a, b in r.pairs) + " collide"
                          for r in s.rest if r.colliding]
        lines += [f"note: {n}" for n in self.notes]
        return "\n".join(lines)


def _same_signature(a: RobotDescription, b: RobotDescription) -> bool:
    from acdm.algebra.structure import closes_loops
    from acdm.reconfig.signature import mechanism_signature

    if closes_loops(a.expression) or closes_loops(b.expression):
        return False
    try:
        return mechanism_signature(a) == mechanism_signature(b)
    except NotSupportedError:  # trees: the signature is defined for serial chains
        return False


def _notes(a: Assembly, b: Assembly, names: Mapping[str, str]) -> tuple[str, ...]:
    out = []
    tool_a = dict(a.tool)
    for name, code in b.tool:
        mine = names.get(name, name)
        if tool_a.get(mine) not in (None, code):
            out.append(f"the tool frame moves to surface {code} of {mine} (was "
                       f"{tool_a[mine]}); no module moves for that")
    if a.base != b.base:
        out.append("the robot's base pose differs: set the robot on its new base pose")
    if a.tool_pose != b.tool_pose:
        out.append("the tool pose (tool offset) differs: change the tool")
    if a.units != b.units:
        out.append(f"the robots are described in different units ({a.units.length} and "
                   f"{b.units.length}); explicit D-H values are compared as written")
    return tuple(out)


def reconfiguration(a: RobotLike, b: RobotLike, *, costs: Costs | Mapping[str, float] | None
                    = None, collisions: bool = True,
                    inventory: Mapping[str, int] | None = None) -> Reconfiguration:
    """The cheapest plan that turns robot ``a`` into robot ``b`` (docs/reconfiguration.md).

    Args:
        a: The robot assembled now (a robot or a description; :func:`acdm.reconfiguration`
            also takes robot files, YAML text and mappings).
        b: The robot wanted.
        costs: Cost of each operation (:class:`~acdm.reconfig.costs.Costs` or a mapping
            such as ``{"swap": 3}``; defaults detach 1, attach 1, turn 1, swap 2).
        collisions: Check the robot and every bench piece after each step for
            self-collision at rest (:data:`acdm.reconfig.safety.REST`), and when one
            collides, do the same operations in an order whose states do not, if there
            is one (:mod:`acdm.reconfig.reorder`; a note says so); ``False`` leaves
            :attr:`Step.rest` empty (the cost does not depend on it).
        inventory: How many modules of each type (a type name, or the kind letter of a
            module without a type) there are besides A's own; ``{}``: A's modules only;
            ``None`` (default): an unlimited stock.

    Returns:
        The plan; every intermediate robot is checked.

    Raises:
        ModelError: A bad cost, or an inventory that lacks modules B needs.
    """
    c = costs if isinstance(costs, Costs) else Costs.of(costs)
    da, db = robot_description(a), robot_description(b)
    aa, ab = assembly_of(da), assembly_of(db)
    m = match(aa, ab, c, inventory)
    if m.cost > 0 and _same_signature(da, db):
        return Reconfiguration(da, db, (), 0.0, c, True,
                               "the same mechanism (equal kinematic signatures: the joint "
                               "axes, masses, junctions and tool coincide up to joint offsets)")
    steps, names, order_notes = plan_steps(aa, ab, m, c, collisions=collisions)
    cost = float(sum(op.cost for s in steps for op in s.operations))
    same = cost == 0 or _same_signature(da, db)
    reason = "the same assembly up to the algebra (instance names, default and symmetric " \
        "surface codes)" if cost == 0 else ""
    return Reconfiguration(da, db, tuple(steps), cost, c, same, reason,
                           (*order_notes, *_notes(aa, ab, names)), names)
