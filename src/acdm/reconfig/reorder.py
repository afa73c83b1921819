"""Build plans whose states are free at rest when an order of the same operations is.

:func:`acdm.reconfig.plan.order_operations` puts the operations in one fixed order
(detaches, turns, swaps, attaches). An intermediate robot or bench piece of that order
may collide at rest (:data:`acdm.reconfig.safety.REST`) where another order of the
*same* operations — the same cost — does not: two turns done the other way round, the
fold of the first one then never meets the second. :func:`plan_steps` keeps the fixed
order when none of its states collides at rest; otherwise it searches the orders of the
same operations, depth first with the fixed order's preferences (so the plan found is
the fixed one wherever it can be), for one whose every state before the target robot
is free at rest and that holds no more operations in one go than the fixed order. The
search is bounded (:data:`BUDGET` partial orders and :data:`SECONDS` of time: a rest
check takes some 65 ms); the plan says in a note what it reordered, that no order of
the operations avoids the collision (every order was tried), or that none found within
the bound does (the search stopped there); the collisions are then reported as before.
The target robot's own collisions cannot be avoided by an order and do not count.

The next cheapest plan (other operations, a higher cost) is not searched.
"""

from __future__ import annotations

import time
from collections.abc import Hashable

from acdm.description import RobotDescription
from acdm.errors import AcdmError
from acdm.reconfig.assembly import Assembly
from acdm.reconfig.costs import Costs
from acdm.reconfig.matching import Matching
from acdm.reconfig.plan import Step, _Planner
from acdm.reconfig.safety import REST, RestCheck, rest_check

__all__ = ["BUDGET", "SECONDS", "plan_steps"]

#: The most partial orders the search tries before it keeps the fixed order.
BUDGET = 300

#: The longest the search runs (s, wall clock) before it keeps the fixed order.
SECONDS = 10.0

Op = tuple[str, tuple[Hashable, ...]]


def _held(steps: list[Step]) -> int:
    """Operations done while holding a part (beyond the first of each step)."""
    return sum(len(s.operations) - 1 for s in steps)


def _colliding(steps: list[Step]) -> list[tuple[int, RestCheck]]:
    """The states that collide at rest, before the last step (the target robot)."""
    return [(k, r) for k, s in enumerate(steps[:-1], start=1) for r in s.rest if r.colliding]


class _Search:
    """Depth-first search over orders of the fixed operations (module docstring)."""

    def __init__(self, a: Assembly, b: Assembly, m: Matching, costs: Costs,
                 ops: list[Op], held_limit: int) -> None:
        self.a, self.b, self.m, self.costs = a, b, m, costs
        self.ops, self.held_limit = ops, held_limit
        self.tried = 0
        self.deadline = time.monotonic() + SECONDS
        #: Why the search stopped short of every order: ``"tries"``, ``"time"`` or
        #: ``None`` (it did not: an order was found, or none exists).
        self.stopped: str | None = None
        self.cache: dict[str, bool] = {}

    def _free(self, d: RobotDescription | None, where: str) -> bool:
        """Whether ``d`` (a robot or bench piece) is free at rest (memoised by content)."""
        if d is None:
            return True
        key = repr(d)
        if key not in self.cache:
            self.cache[key] = not rest_check(d, where).colliding
        return self.cache[key]

    def _prefix(self, order: list[int]) -> tuple[bool, bool] | None:
        """(the state after ``order`` is free at rest or held, the operations are all
        placed in steps); ``None`` when the operations cannot be done in this order."""
        planner = _Planner(self.a, self.b, self.m, self.costs, collisions=False)
        complete = len(order) == len(self.ops)
        try:
            steps = planner.run([self.ops[i] for i in order], complete=complete)
        except AcdmError:
            return None
        if _held(steps) > self.held_limit:
            return None
        done = sum(len(s.operations) for s in steps)
        if done < len(order) or complete:  # holding a part (not a state), or the target
            return True, done == len(order)
        last = steps[-1]
        free = self._free(last.robot, "robot") and all(
            self._free(d, "bench") for _, d in last.bench)
        return free, True

    def find(self, order: list[int]) -> list[int] | None:
        """A complete order extending ``order`` whose states are free at rest."""
        if len(order) == len(self.ops):
            return order
        for i in range(len(self.ops)):
            if i in order:
                continue
            if self.tried >= BUDGET:
                self.stopped = "tries"
                return None
            if time.monotonic() >= self.deadline:
                self.stopped = "time"
                return None
            self.tried += 1
            result = self._prefix([*order, i])
            if result is None or not result[0]:
                continue
            found = self.find([*order, i])
            if found is not None:
                return found
        return None


def plan_steps(a: Assembly, b: Assembly, m: Matching, costs: Costs, *,
               collisions: bool = True) -> tuple[list[Step], dict[str, str], tuple[str, ...]]:
    """The steps from ``a`` to ``b``, their module names (as
    :func:`~acdm.reconfig.plan.order_operations`) and notes on the order (module
    docstring); ``collisions=False``: the fixed order, unchecked."""
    planner = _Planner(a, b, m, costs, collisions=collisions)
    ops = planner.operations()
    steps = planner.run(ops)
    hits = _colliding(steps) if collisions else []
    if not hits:
        return steps, planner.names, ()
    k, first = hits[0]
    what = (f"step {k} ({first.where}: " + ", ".join(f"{x} – {y}" for x, y in first.pairs)
            + f" collide at rest, {REST})")
    search = _Search(a, b, m, costs, ops, _held(steps))
    order = search.find([])
    if order is None or order == list(range(len(ops))):
        bound = {"tries": f"within {BUDGET} tries", "time": f"within {SECONDS:g} s"}
        why = ("no order of these operations avoids it (all were tried)"
               if search.stopped is None else
               f"no order of the same operations {bound[search.stopped]} avoids it (the "
               f"search stopped there; {search.tried} orders tried)")
        return steps, planner.names, (f"in this order {what}; {why}",)
    better = _Planner(a, b, m, costs, collisions=True)
    new_steps = better.run([ops[i] for i in order])
    if _colliding(new_steps):  # pragma: no cover - the search checked every state
        return steps, planner.names, ()
    return new_steps, better.names, (
        f"the operations are reordered so that no robot or bench piece collides at rest "
        f"(in the first order, {what}); the cost is the same",)
