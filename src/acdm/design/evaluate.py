"""Evaluate one candidate against the task: a pure function, candidate → record.

A candidate is *feasible* when, for every target, one IK solution was found (checked by
forward kinematics, within the target's tolerances) that respects the joint ranges,
keeps every joint's static torque (module masses plus the payload) within
``(1 − torque_margin) · rated`` and, if the task has a workspace box, keeps every
module junction and the tool inside it. One IK solve (with ``ik.restarts`` random
restarts, seed ``ik.seed``) decides whether a target is reached; when its solution
fails the torque or box check, up to ``ik.attempts − 1`` more solves (seeds
``seed + 1, seed + 2, …``) look for another solution that passes. Every rejection
records its stage and a reason in words. Robots are built through the normal path:
the candidate's robot file data → :func:`acdm.io.robot_file.load_description` →
:class:`acdm.robot.Robot`.

A feasible candidate of a task with a ``current`` robot also gets ``changes``: the cost of
the cheapest build plan from that robot (:func:`acdm.reconfiguration`).

A joint whose rated torque is unknown (CoBRA module databases give peak torques only)
is left out of the torque check and of ``torque_margin`` (:mod:`acdm.design.ratings`).

Stages: ``model`` (the robot cannot be built), ``reach`` (a target beyond the reach
bound), ``ik`` (not reached), ``limits``, ``torque``, ``workspace``, ``collision``
(with ``collision_free``: a module touches another or an obstacle), ``motion`` (a
path's speeds or torques); ``ok`` for a feasible candidate.
"""

from __future__ import annotations

import hashlib
import time
from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from numpy.typing import NDArray

from acdm.design.build import build_robot, catalog_paths
from acdm.design.enumerate import Candidate, candidate_dof
from acdm.design.inventory import Inventory
from acdm.design.ratings import known_margin, worst_known
from acdm.design.starts import start
from acdm.design.task import Task
from acdm.design.trees import TreeCandidate
from acdm.errors import AcdmError
from acdm.robot import Robot

__all__ = ["Evaluation", "Problem", "build_robot", "catalog_paths", "evaluate", "evaluate_many"]

Array = NDArray[np.float64]
_TOL = 1e-9


@dataclass(frozen=True)
class Problem:
    """What every evaluation needs: the inventory and the task in the robots' unit."""

    inventory: Inventory
    task: Task

    @classmethod
    def of(cls, inventory: Inventory, task: Task) -> Problem:
        """The problem with the task converted to the inventory's length unit."""
        return cls(inventory, task.in_unit(inventory.length_unit))

    @property
    def digest(self) -> str:
        """Hash of inventory and task (a store belongs to one problem)."""
        return hashlib.sha256((self.inventory.digest + self.task.digest).encode()).hexdigest()


@dataclass(frozen=True)
class Evaluation:
    """The record of one evaluated candidate (lengths in the robots' unit).

    Attributes:
        key: The candidate's key (canonical expression and types).
        index: Its position in the enumeration.
        expression: The canonical expression.
        types: Module types, base first.
        modules: Number of modules.
        dof: Number of joints.
        mass: Total module mass, kg.
        feasible: Whether every check passed.
        stage: ``ok`` or the stage that rejected it (module docstring).
        reason: Why it was rejected (``""`` when feasible).
        manipulability: Worst (lowest) manipulability over the targets, or ``None``.
        torque_margin: Worst ``1 − |τ|/rated`` over joints and targets, or ``None``.
        solutions: The joint values used at each target (feasible candidates).
        seconds: Time the evaluation took.
        changes: Cost of the build plan from the task's current robot (feasible
            candidates, when the task has one), or ``None``.
        cycle_time: Total duration of the task's paths (s), or ``None``.
        energy: Mechanical energy along the paths (J), or ``None``.
    """

    key: str
    index: int
    expression: str
    types: tuple[str, ...]
    modules: int
    dof: int
    mass: float
    feasible: bool
    stage: str
    reason: str
    manipulability: float | None = None
    torque_margin: float | None = None
    solutions: tuple[tuple[float, ...], ...] = ()
    seconds: float = 0.0
    changes: float | None = None
    cycle_time: float | None = None
    energy: float | None = None

    def objective(self, name: str) -> float | None:
        """The value of objective ``name`` (see :data:`acdm.design.task.OBJECTIVES`)."""
        value: float | None = {"modules": float(self.modules), "dof": float(self.dof),
                               "mass": self.mass, "manipulability": self.manipulability,
                               "torque_margin": self.torque_margin,
                               "changes": self.changes, "cycle_time": self.cycle_time,
                               "energy": self.energy}[name]
        return value

    def identical(self, other: Evaluation) -> bool:
        """Equal outcome, ignoring the timing."""
        return {**self.__dict__, "seconds": 0} == {**other.__dict__, "seconds": 0}


def _vec(v: Array) -> str:
    return "(" + ", ".join(f"{x:.4g}" for x in v) + ")"


class _Checker:
    """The checks of one robot against the task (module docstring)."""

    def __init__(self, robot: Robot, task: Task) -> None:
        from acdm.dynamics.bodies import Payload

        self.robot, self.task = robot, task
        self.lower, self.upper = robot.qlim
        # NaN: unknown (the torque check is skipped for that joint: design/ratings.py)
        self.rated = np.array([lim.rated_effort or np.nan for lim in robot.limits])
        self.payload = Payload(task.payload_kg, task.payload_com) if task.payload_kg else None
        self.unit = robot.units.length
        ends = robot.end_effectors
        self.arms: tuple[str | None, ...] = (None,) if len(ends) == 1 else tuple(ends)
        self.arm: dict[int, str | None] = {}  # the arm that reached each target

    def solve(self, indices: Sequence[int], seed: int) -> list[Any]:
        """IK of the given targets (grouped by mask and tolerance), one result each."""
        task = self.task
        out: dict[int, Any] = {}
        groups: dict[tuple[Any, ...], list[int]] = {}
        for i in indices:
            t = task.targets[i]
            groups.setdefault((t.mask, t.tol_position, t.tol_rotation), []).append(i)
        for (mask, tp, tr), members in groups.items():
            poses = np.stack([task.targets[i].pose for i in members])
            # the first attempt starts as acdm.ik does (the nearest pose of the table of
            # starts), each later one from new points, as the numeric batch (starts.py)
            q0 = None if seed == task.ik.seed else np.array(
                [start(seed, i, self.lower, self.upper) for i in members])
            for arm in self.arms:  # a tree: the first arm that reaches the target
                left = [k for k, i in enumerate(members) if not (i in out and out[i].success)]
                if not left:
                    break
                res = self.robot.ikine_batch(poses[left], None if q0 is None else q0[left],
                                             mask=list(mask), restarts=task.ik.restarts,
                                             seed=seed, tol=(tp, tr), end_effector=arm,
                                             max_iterations=task.ik.max_iterations, workers=1)
                for k, r in zip(left, res, strict=True):
                    if members[k] not in out or r.success:
                        out[members[k]] = r
                        self.arm[members[k]] = arm
        return [out[i] for i in indices]

    def torque(self, Q: Array, arms: Sequence[str | None] | None = None) -> Array:
        """``|τ| / rated`` per target and joint, ``(N, dof)``; on a tree the payload
        hangs on the arm that reached the target (``arms``, one per row of ``Q``)."""
        if arms is None or self.payload is None or len(self.arms) == 1:
            tau = np.atleast_2d(self.robot.gravload(Q, payload=self.payload,
                                                    gravity=self.task.gravity))
        else:
            tau = np.stack([self.robot.gravload(q, payload=replace(self.payload,
                                                                    end_effector=arm),
                                                gravity=self.task.gravity)
                            for q, arm in zip(Q, arms, strict=True)])
        ratio: Array = np.abs(tau) / self.rated
        return ratio

    def outside(self, q: Array) -> str:
        """Why ``q`` leaves the workspace box, or ``""``."""
        box = self.task.workspace
        if box is None:
            return ""
        lo, hi = np.array(box[0]), np.array(box[1])
        frames = self.robot.fkine_all(q)
        names = ["base", *(i.name for i in self.robot.instances)]
        points = [*zip(names, frames[:, :3, 3], strict=True),
                  *(("tool", self.robot.fkine(q, arm)[:3, 3]) for arm in self.arms)]
        slack = _TOL * max(1.0, float(np.abs(np.concatenate([lo, hi])).max()))
        for name, p in points:
            if np.any(p < lo - slack) or np.any(p > hi + slack):
                what = "the tool" if name == "tool" else f"the output frame of {name}"
                if name == "base":
                    what = "the base"
                return f"{what} is at {_vec(p)} {self.unit}, outside the workspace box"
        return ""


def _verdict(checker: _Checker, i: int, q: Array, row: Array) -> tuple[str, str] | None:
    """Why the solution ``q`` of target ``i`` (``row``: its ``|τ| / rated``) fails the
    torque, workspace or collision check, or ``None``."""
    task, robot = checker.task, checker.robot
    target = task.targets[i]
    allowed = 1.0 - task.torque_margin
    worst = worst_known(row)
    if worst >= 0 and row[worst] > allowed * (1 + 1e-9):
        lim = robot.limits[worst]
        unit = "N·m" if lim.kind == "R" else "N"
        return ("torque", f"at {target.name}, joint {lim.name} needs "
                f"{row[worst] * checker.rated[worst]:.4g} {unit}, more than "
                f"{allowed * checker.rated[worst]:.4g} {unit} (rated "
                f"{checker.rated[worst]:.4g} {unit} less the "
                f"{task.torque_margin:.0%} margin)")
    box = checker.outside(q)
    if box:
        return ("workspace", f"at {target.name}, {box}")
    if task.collision_free:
        from acdm.design.checks import collision_reason

        hit = collision_reason(robot, q, task.obstacles)
        if hit:
            return ("collision", f"at {target.name}, {hit}")
    return None


def _other_solutions(checker: _Checker, reached: list[tuple[int, Array]],
                     solution: dict[int, Array], ratios: dict[int, Array],
                     why: dict[int, tuple[str, str]], settled: set[int]) -> None:
    """Every other solution of the targets whose solution failed a check, where the
    robot has a closed form or a search for them (:mod:`acdm.design.branches`), nearest
    first."""
    from acdm.design.branches import RETRY_STAGES, robot_solutions

    for i, x in reached:
        if i in solution or i in settled or why.get(i, ("", ""))[0] not in RETRY_STAGES:
            continue
        found = robot_solutions(checker.robot, checker.task.targets[i], x)
        if found is None:
            continue
        rest, complete = found
        if complete:
            settled.add(i)
        first = why[i]
        for q in rest:
            row = checker.torque(q[None])[0]
            if _verdict(checker, i, q, row) is None:
                solution[i], ratios[i] = q, row
                break
        else:
            why[i] = (first[0], f"{first[1]} (and at each of the {len(rest)} other IK "
                      "solutions)")


def _reject(base: dict[str, Any], stage: str, reason: str, t0: float) -> Evaluation:
    return Evaluation(**base, feasible=False, stage=stage, reason=reason,
                      seconds=time.perf_counter() - t0)


def evaluate(problem: Problem, candidate: Candidate | TreeCandidate) -> Evaluation:
    """Evaluate ``candidate`` (see the module docstring). Never raises for a bad
    candidate: every failure is a rejected record with its reason."""
    t0 = time.perf_counter()
    inv, task = problem.inventory, problem.task
    mass = sum(inv.stock[inv.index(t)].mass for t in candidate.types)
    base: dict[str, Any] = {"key": candidate.key, "index": candidate.index,
                            "expression": candidate.expression,
                            "types": candidate.types, "modules": candidate.modules,
                            "dof": candidate_dof(inv, candidate), "mass": round(mass, 9)}
    try:
        robot = build_robot(inv, candidate)
        checker = _Checker(robot, task)
    except AcdmError as exc:
        return _reject(base, "model", f"the robot cannot be built: {exc}", t0)
    n = len(task.targets)
    solution: dict[int, Array] = {}
    ratios: dict[int, Array] = {}
    why: dict[int, tuple[str, str]] = {}
    settled: set[int] = set()  # every solution tried (acdm.design.branches)
    for attempt in range(task.ik.attempts):
        # a target the IK did not reach (with its restarts) is not tried again; other
        # seeds are for targets whose solution failed the torque or workspace check
        pending = [i for i in range(n) if i not in solution and i not in settled and not (
            i in why and why[i][0] in ("reach", "ik"))]
        if not pending:
            break
        solved, reached = [], []
        for i, r in zip(pending, checker.solve(pending, task.ik.seed + attempt), strict=True):
            target = task.targets[i]
            if not r.success:
                stage = "reach" if "farther than the reach bound" in r.reason else "ik"
                if i not in why:
                    why[i] = (stage, f"{target.name} at {_vec(target.pose[:3, 3])} "
                              f"{checker.unit} was not reached: {r.reason}")
                continue
            reached.append((i, r.q))
            if np.any(r.q < checker.lower - _TOL) or np.any(r.q > checker.upper + _TOL):
                why[i] = ("limits", f"the IK solution for {target.name} leaves the joint "
                          "ranges")
                continue
            solved.append((i, r.q))
        if solved:
            ratio = checker.torque(np.stack([q for _, q in solved]),
                                   [checker.arm.get(i) for i, _ in solved])
            for (i, q), row in zip(solved, ratio, strict=True):
                failed = _verdict(checker, i, q, row)
                if failed:
                    why[i] = failed
                else:
                    solution[i], ratios[i] = q, row
        if task.ik.every_solution and len(checker.arms) == 1 and not any(
                stage in ("reach", "ik") for stage, _ in why.values()):
            _other_solutions(checker, reached, solution, ratios, why, settled)
    missing = [i for i in range(n) if i not in solution]
    if missing:
        stage, reason = why[missing[0]]
        if len(missing) > 1:
            reason += f" (and {len(missing) - 1} more target(s) failed)"
        return _reject(base, stage, reason, t0)
    Q = np.stack([solution[i] for i in range(n)])
    from acdm.design.checks import after_targets

    stage, reason, extra = after_targets(problem, robot, Q)
    if stage:
        return _reject(base, stage, reason, t0)
    manip = np.array([robot.manipulability(Q[i], checker.arm.get(i)) for i in range(n)])
    margin = known_margin(np.stack([ratios[i] for i in range(n)]))
    return Evaluation(**base, feasible=True, stage="ok", reason="",
                      manipulability=round(float(np.min(manip)), 12),
                      torque_margin=margin,
                      solutions=tuple(tuple(round(float(v), 12) for v in q) for q in Q),
                      seconds=time.perf_counter() - t0, **extra)


def _base_fields(problem: Problem, candidate: Candidate | TreeCandidate) -> dict[str, Any]:
    inv = problem.inventory
    mass = sum(inv.stock[inv.index(t)].mass for t in candidate.types)
    return {"key": candidate.key, "index": candidate.index, "expression": candidate.expression,
            "types": candidate.types, "modules": candidate.modules,
            "dof": candidate_dof(inv, candidate),
            "mass": round(mass, 9)}


def evaluate_many(problem: Problem, candidates: Sequence[Candidate | TreeCandidate]
                  ) -> list[Evaluation]:
    """Evaluate a batch: on numeric chains in one compiled IK call
    (:mod:`acdm.design.fast`) when the inventory's types allow it, else one robot each
    (:func:`evaluate`). ``seconds`` is the batch's time shared out evenly."""
    from acdm.design.checks import task_checks
    from acdm.design.fast import evaluate_chains
    from acdm.design.numeric import numeric_kit

    if not candidates:
        return []
    t0 = time.perf_counter()
    if problem.inventory.arms > 1 or numeric_kit(problem.inventory) is None:
        return [evaluate(problem, c) for c in candidates]
    serial = [c for c in candidates if isinstance(c, Candidate)]
    records = evaluate_chains(problem, serial, task_checks(problem))
    each = (time.perf_counter() - t0) / len(candidates)
    out = []
    for c, r in zip(serial, records, strict=True):
        feasible = r.get("stage") == "ok"
        out.append(Evaluation(**_base_fields(problem, c), feasible=feasible,
                              **{"seconds": each, **r}))
    return out
