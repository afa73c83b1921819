"""The evaluation of serial candidates in batches, on numeric chains.

The same checks, in the same order and with the same IK as
:func:`acdm.design.evaluate.evaluate` (which builds a robot per candidate and is kept
as the reference), on :class:`~acdm.design.numeric.NumericChain` objects: a batch of
candidates is solved at the task's targets in one compiled call
(:func:`acdm.design.kernels.solve_chains`, the IK of :mod:`acdm.ik` with the draws
numbered as :meth:`acdm.robot.Robot.ikine_batch` numbers them), then every check is an
array operation. The one difference: a candidate's targets are solved in task order
and the first that cannot be reached ends its evaluation (the robot path solves them
all), so a rejection names the first unreachable target only.

Checks that need the robot itself — collisions (``collision_free``), motions along
paths, ``changes`` — build it (:func:`acdm.design.evaluate.build_robot`) for the
candidates that got that far only.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from acdm.design.branches import RETRY_STAGES, chain_solutions
from acdm.design.enumerate import Candidate
from acdm.design.kernels import IKBatch, solve_chains
from acdm.design.numeric import NumericChain, numeric_kit
from acdm.design.ratings import known_margin, worst_known
from acdm.design.reach import beyond_reach, may_be_beyond, point_text
from acdm.design.stacked import Stack, shape_key
from acdm.dynamics.bodies import as_gravity
from acdm.ik.batch import no_solution
from acdm.ik.options import make_options
from acdm.kinematics.kernels.numpy_kernels import fk_jacobian_batch
from acdm.kinematics.singularity import manipulability

__all__ = ["Checks", "evaluate_chains", "task_batch"]

Array = NDArray[np.float64]
_TOL = 1e-9


_BATCHES: dict[str, IKBatch] = {}


def task_batch(problem: Any) -> IKBatch:
    """The IK settings of a problem's targets (cached per problem in this process)."""
    key = problem.digest
    hit = _BATCHES.get(key)
    if hit is None:
        task = problem.task
        hit = IKBatch(np.stack([t.pose for t in task.targets]),
                      np.array([t.mask for t in task.targets], dtype=np.float64),
                      np.array([[t.tol_position, t.tol_rotation] for t in task.targets]),
                      task.ik.restarts, task.ik.max_iterations)
        if len(_BATCHES) > 16:
            _BATCHES.pop(next(iter(_BATCHES)))
        _BATCHES[key] = hit
    return hit


@dataclass
class Checks:
    """Optional checks of a solution that need more than the chain (``None``: not asked).

    Attributes:
        at_target: ``(candidate, chain, target index, q) → reason or ""`` (collisions).
        feasible: ``(candidate, chain, Q) → (stage, reason, extra fields)``, run on a
            candidate that passed every target (motions, ``changes``); an empty stage
            keeps it feasible.
    """

    at_target: Callable[[Candidate, NumericChain, int, Array], str] | None = None
    feasible: Callable[[Candidate, NumericChain, Array],
                       tuple[str, str, dict[str, Any]]] | None = None


class _State:
    """One candidate's progress through the attempts."""

    def __init__(self, candidate: Candidate, chain: NumericChain, n: int) -> None:
        self.candidate, self.chain = candidate, chain
        self.solution: dict[int, Array] = {}
        self.ratio: dict[int, Array] = {}
        self.why: dict[int, tuple[str, str]] = {}
        self.settled: set[int] = set()  # every solution tried (acdm.design.branches)
        self.n = n
        self.done = False

    def pending(self) -> list[int]:
        """Targets to solve (again); none once one cannot be reached at all."""
        if any(stage in ("reach", "ik") for stage, _ in self.why.values()):
            return []
        return [i for i in range(self.n) if i not in self.solution and i not in self.settled]


def evaluate_chains(problem: Any, candidates: Sequence[Candidate],
                    checks: Checks | None = None) -> list[dict[str, Any]]:
    """Evaluate serial candidates (module docstring); one dict per candidate with the
    fields of :class:`acdm.design.evaluate.Evaluation` (without ``seconds``)."""
    inv, task = problem.inventory, problem.task
    kit = numeric_kit(inv)
    assert kit is not None
    checks = checks or Checks()
    batch = task_batch(problem)
    n = len(task.targets)
    states = []
    out: list[dict[str, Any] | None] = [None] * len(candidates)
    chains = [kit.chain(c) for c in candidates]
    marked = may_be_beyond(chains, problem)
    for k, (c, chain) in enumerate(zip(candidates, chains, strict=True)):
        st = _State(c, chain, n)
        if marked[k]:
            st.why.update(beyond_reach(chain, problem))
        if st.why:  # a target out of reach: nothing to solve
            out[k] = _record(problem, st, checks)
            continue
        states.append((k, st))
    ctx = _Context(problem, batch)
    for attempt in range(task.ik.attempts):
        active = [(k, st) for k, st in states if st.pending()]
        if not active:
            break
        todo = np.zeros((len(active), n), dtype=np.int64)
        draws = np.zeros((len(active), n), dtype=np.int64)
        for row, (_, st) in enumerate(active):
            pending = st.pending()
            todo[row, pending] = 1
            draws[row, pending] = _draw_index(task, pending)
        q, stats, errors = solve_chains(
            batch, [(st.chain.params, st.chain.lower, st.chain.upper, st.chain.kinds == 0,
                     st.chain.length_scale) for _, st in active], todo,
            task.ik.seed + attempt, stop=attempt == 0, index=draws, table=attempt == 0)
        solved = [(st, i, x) for row, (_, st) in enumerate(active)
                  for i, x in _reached(ctx, st, q[row], stats[row], errors[row], todo[row])]
        _statics(ctx, solved, checks)
        if task.ik.every_solution:
            _other_solutions(ctx, [st for _, st in active], q, checks)
    for k, st in states:
        out[k] = _record(problem, st, checks)
    return [o if o is not None else {} for o in out]


class _Context:
    """What the checks read of the task, made once per batch."""

    def __init__(self, problem: Any, batch: IKBatch) -> None:
        task = problem.task
        self.problem, self.task, self.batch = problem, task, batch
        self.unit = unit = problem.inventory.length_unit
        self.gravity = as_gravity(task.gravity)
        self.com = np.array(task.payload_com)
        self.allowed = 1.0 - task.torque_margin
        self.label = [f"{t.name} at {point_text(t.pose[:3, 3])} {unit} was not reached: "
                      for t in task.targets]
        self.options = [make_options(tol=(t.tol_position, t.tol_rotation),
                                     restarts=task.ik.restarts) for t in task.targets]
        self.box = None
        if task.workspace is not None:
            lo, hi = np.array(task.workspace[0]), np.array(task.workspace[1])
            slack = _TOL * max(1.0, float(np.abs(np.concatenate([lo, hi])).max()))
            self.box = (lo - slack, hi + slack)


def _draw_index(task: Any, pending: list[int]) -> list[int]:
    """The draw index of each pending target: its position among the pending targets of
    its mask and tolerance (how the robot path groups one attempt's IK calls)."""
    seen: dict[tuple[Any, ...], int] = {}
    out = []
    for i in pending:
        t = task.targets[i]
        g = (t.mask, t.tol_position, t.tol_rotation)
        out.append(seen.get(g, 0))
        seen[g] = seen.get(g, 0) + 1
    return out


def _joint_names(c: Candidate) -> list[str]:
    return [name for name, kind in zip(c.names, c.kinds, strict=True) if kind != "L"]


def _reached(ctx: _Context, st: _State, q: Array, stats: NDArray[np.int64], errors: Array,
             todo: NDArray[np.int64]) -> list[tuple[int, Array]]:
    """The targets of one candidate this attempt reached within the joint ranges, with
    their solutions; the others' reasons go to ``st.why``."""
    task, chain, unit = ctx.task, st.chain, ctx.unit
    dof = chain.dof
    solved = []
    for i in range(todo.shape[0]):
        if not todo[i] or stats[i, 0] < 0:
            continue
        x = q[i, :dof]  # rotary values nearest the start, as the IK reports them
        if stats[i, 0] == 0:  # not reached: success is decided on the returned q, by
            # the kernel's forward kinematics, as the IK does; errors of that point
            if i not in st.why:
                ep, er = float(errors[i, 0]), float(errors[i, 1])
                why = no_solution(task.ik.restarts + 1, ep, er, ctx.options[i], unit)
                st.why[i] = ("ik", ctx.label[i] + why)
            continue
        if np.any(x < chain.lower - _TOL) or np.any(x > chain.upper + _TOL):
            st.why[i] = ("limits", f"the IK solution for {task.targets[i].name} leaves the "
                         "joint ranges")
            continue
        solved.append((i, x))
    return solved


def _statics(ctx: _Context, solved: list[tuple[_State, int, Array]], checks: Checks
             ) -> None:
    """The checks of the solutions ``(candidate, target, q)`` of one attempt: gravity
    torques within the ratings less the margin, the workspace box, collisions; rows of
    one chain shape computed together (:class:`~acdm.design.stacked.Stack`)."""
    groups: dict[tuple[bytes, int, int], list[int]] = {}
    for r, (st, _, _) in enumerate(solved):
        groups.setdefault(shape_key(st.chain), []).append(r)
    for rows in groups.values():
        chains = [solved[r][0].chain for r in rows]
        ratio, outside = _loads(ctx, chains, np.stack([solved[r][2] for r in rows]))
        for k, r in enumerate(rows):
            st, i, x = solved[r]
            _decide(ctx, st, i, x, ratio[k], None if outside is None else
                    (outside[0][k], outside[1][k]), checks)


def _loads(ctx: _Context, chains: list[NumericChain], Q: Array
           ) -> tuple[Array, tuple[Array, NDArray[np.bool_]] | None]:
    """``|τ| / rated`` of each row of ``Q`` on its chain (one shape), and the workspace
    box's points with which are outside (``None`` without a box)."""
    task = ctx.task
    stack = Stack(chains, Q)
    tau = stack.gravload(ctx.gravity, task.payload_kg, ctx.com)
    ratio: Array = np.abs(tau) / np.stack([ch.rated for ch in chains])
    outside = None
    if ctx.box is not None:
        points = stack.box_points()
        bad = np.any((points < ctx.box[0]) | (points > ctx.box[1]), axis=2)
        outside = (points, bad)
    return ratio, outside


def _decide(ctx: _Context, st: _State, i: int, x: Array, row: Array,
            box: tuple[Array, NDArray[np.bool_]] | None, checks: Checks) -> None:
    """Target ``i``'s solution ``x`` kept, or its reason recorded: ``row`` its
    ``|τ| / rated``; ``box``: the points of the workspace box and which are outside."""
    task, chain = ctx.task, st.chain
    target = task.targets[i]
    worst = worst_known(row)
    if worst >= 0 and row[worst] > ctx.allowed * (1 + 1e-9):
        r = chain.rated[worst]
        u = "N·m" if chain.kinds[worst] == 0 else "N"
        names = _joint_names(st.candidate)
        allowed = ctx.allowed
        st.why[i] = ("torque", f"at {target.name}, joint {names[worst]} needs "
                     f"{row[worst] * r:.4g} {u}, more than {allowed * r:.4g} {u} (rated "
                     f"{r:.4g} {u} less the {task.torque_margin:.0%} margin)")
        return
    if box is not None and box[1].any():
        at = int(np.argmax(box[1])) - 1  # -1 the base, k module k's output, M the tool
        where = f"{point_text(box[0][at + 1])} {ctx.unit}"
        names_all = st.candidate.names
        what = ("the base" if at < 0 else "the tool" if at == len(names_all) else
                f"the output frame of {names_all[at]}")
        st.why[i] = ("workspace", f"at {target.name}, {what} is at {where}, outside the "
                     "workspace box")
        return
    if checks.at_target is not None:
        reason = checks.at_target(st.candidate, chain, i, x)
        if reason:
            st.why[i] = ("collision", f"at {target.name}, {reason}")
            return
    st.solution[i], st.ratio[i] = x, row


def _other_solutions(ctx: _Context, states: list[_State], q: Array, checks: Checks) -> None:
    """Targets whose solution failed a check, on chains with a closed form or a search
    for them: every other solution, nearest first, until one passes; the target is
    settled when those were all its solutions (:mod:`acdm.design.branches`). ``q``: this attempt's
    solutions, one row per state."""
    for row, st in enumerate(states):
        if st.pending() == []:
            continue
        for i in range(st.n):
            if i in st.solution or i in st.settled or i not in st.why or \
                    st.why[i][0] not in RETRY_STAGES:
                continue
            found = chain_solutions(st.chain, ctx.task.targets[i], q[row, i, :st.chain.dof])
            if found is None:
                continue
            rest, complete = found
            if complete:
                st.settled.add(i)
            first = st.why[i]
            ratio, outside = _loads(ctx, [st.chain] * len(rest), rest) if len(rest) else (
                rest, None)
            for k, x in enumerate(rest):
                _decide(ctx, st, i, x, ratio[k], None if outside is None else
                        (outside[0][k], outside[1][k]), checks)
                if i in st.solution:
                    break
            else:
                st.why[i] = (first[0], f"{first[1]} (and at each of the {len(rest)} other "
                             "IK solutions)")


def _record(problem: Any, st: _State, checks: Checks) -> dict[str, Any]:
    n = st.n
    missing = [i for i in range(n) if i not in st.solution]
    if missing:
        known = [i for i in missing if i in st.why]
        stage, reason = st.why[known[0]] if known else ("ik", "not reached")
        if len(known) > 1:
            reason += f" (and {len(known) - 1} more target(s) failed)"
        return {"stage": stage, "reason": reason}
    chain = st.chain
    Q = np.stack([st.solution[i] for i in range(n)])
    extra: dict[str, Any] = {}
    if checks.feasible is not None:
        stage, reason, extra = checks.feasible(st.candidate, chain, Q)
        if stage:
            return {"stage": stage, "reason": reason}
    _, J = fk_jacobian_batch(chain.consts, chain.kinds, np.arange(chain.dof), Q, True)
    assert J is not None
    manip = np.atleast_1d(manipulability(J, chain.length_scale))
    margin = known_margin(np.stack([st.ratio[i] for i in range(n)]))
    return {"stage": "ok", "reason": "", "manipulability": round(float(np.min(manip)), 12),
            "torque_margin": margin,
            "solutions": tuple(tuple(round(float(v), 12) for v in q) for q in Q), **extra}

