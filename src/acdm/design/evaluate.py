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

Stages: ``model`` (the robot cannot be built), ``ratings`` (a joint's ratings are
unknown), ``reach`` (a target beyond the reach bound), ``ik`` (not reached), ``limits``,
``torque``, ``workspace``; ``ok`` for a feasible candidate.
"""

from __future__ import annotations

import hashlib
import os
import tempfile
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from acdm.design.enumerate import Candidate
from acdm.design.inventory import Inventory
from acdm.design.task import Task
from acdm.errors import AcdmError
from acdm.io.robot_file import load_description
from acdm.robot import Robot

__all__ = ["Evaluation", "Problem", "build_robot", "catalog_paths", "evaluate"]

Array = NDArray[np.float64]
_TOL = 1e-9
_CATALOG_DIR: dict[str, str] = {}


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

    def objective(self, name: str) -> float | None:
        """The value of objective ``name`` (see :data:`acdm.design.task.OBJECTIVES`)."""
        value: float | None = {"modules": float(self.modules), "dof": float(self.dof),
                               "mass": self.mass, "manipulability": self.manipulability,
                               "torque_margin": self.torque_margin,
                               "changes": self.changes}[name]
        return value

    def identical(self, other: Evaluation) -> bool:
        """Equal outcome, ignoring the timing."""
        return {**self.__dict__, "seconds": 0} == {**other.__dict__, "seconds": 0}


def catalog_paths(inventory: Inventory) -> tuple[str, ...]:
    """Paths of the inventory's user catalogs on this machine: the original files when
    they are there unchanged, else copies written once per process to a temporary
    directory (workers of a remote cluster)."""
    out = []
    for cat in inventory.catalogs:
        found = _CATALOG_DIR.get(cat.digest)
        if found is None:
            path = Path(cat.path)
            try:
                same = path.is_file() and hashlib.sha256(
                    path.read_text("utf-8").encode()).hexdigest() == cat.digest
            except OSError:
                same = False
            if not same:
                folder = Path(tempfile.gettempdir()) / f"acdm-design-{os.getpid()}"
                folder.mkdir(exist_ok=True)
                path = folder / f"{cat.digest[:16]}{cat.suffix}"
                path.write_text(cat.text, "utf-8")
            found = _CATALOG_DIR[cat.digest] = str(path)
        out.append(found)
    return tuple(out)


def build_robot(inventory: Inventory, candidate: Candidate) -> Robot:
    """The candidate as a :class:`~acdm.robot.Robot`, built from its robot file data."""
    data = candidate.robot_mapping(inventory.length_unit, tool=inventory.tool,
                                   catalogs=catalog_paths(inventory))
    return Robot(load_description(data))


def _vec(v: Array) -> str:
    return "(" + ", ".join(f"{x:.4g}" for x in v) + ")"


class _Checker:
    """The checks of one robot against the task (module docstring)."""

    def __init__(self, robot: Robot, task: Task) -> None:
        from acdm.dynamics.bodies import Payload

        self.robot, self.task = robot, task
        self.lower, self.upper = robot.qlim
        self.rated = np.array([lim.rated_effort or np.nan for lim in robot.limits])
        self.payload = Payload(task.payload_kg, task.payload_com) if task.payload_kg else None
        self.unit = robot.units.length

    def solve(self, indices: Sequence[int], seed: int) -> list[Any]:
        """IK of the given targets (grouped by mask and tolerance), one result each."""
        task, out = self.task, {}
        groups: dict[tuple[Any, ...], list[int]] = {}
        for i in indices:
            t = task.targets[i]
            groups.setdefault((t.mask, t.tol_position, t.tol_rotation), []).append(i)
        for (mask, tp, tr), members in groups.items():
            poses = np.stack([task.targets[i].pose for i in members])
            q0 = None
            if seed != task.ik.seed:  # a later attempt: new random starts (without q0
                # every attempt would start from the same table entry, acdm.ik.seeds)
                lo = np.where(np.isfinite(self.lower), self.lower, -np.pi)
                hi = np.where(np.isfinite(self.upper), self.upper, np.pi)
                q0 = np.random.default_rng(seed).uniform(lo, hi, (len(members), lo.shape[0]))
            res = self.robot.ikine_batch(poses, q0, mask=list(mask), restarts=task.ik.restarts,
                                         seed=seed, tol=(tp, tr),
                                         max_iterations=task.ik.max_iterations, workers=1)
            out.update({i: res[k] for k, i in enumerate(members)})
        return [out[i] for i in indices]

    def torque(self, Q: Array) -> Array:
        """``|τ| / rated`` per target and joint, ``(N, dof)``."""
        tau = np.atleast_2d(self.robot.gravload(Q, payload=self.payload,
                                                gravity=self.task.gravity))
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
                  ("tool", self.robot.fkine(q)[:3, 3])]
        slack = _TOL * max(1.0, float(np.abs(np.concatenate([lo, hi])).max()))
        for name, p in points:
            if np.any(p < lo - slack) or np.any(p > hi + slack):
                what = "the tool" if name == "tool" else f"the output frame of {name}"
                if name == "base":
                    what = "the base"
                return f"{what} is at {_vec(p)} {self.unit}, outside the workspace box"
        return ""


def _reject(base: dict[str, Any], stage: str, reason: str, t0: float) -> Evaluation:
    return Evaluation(**base, feasible=False, stage=stage, reason=reason,
                      seconds=time.perf_counter() - t0)


def evaluate(problem: Problem, candidate: Candidate) -> Evaluation:
    """Evaluate ``candidate`` (see the module docstring). Never raises for a bad
    candidate: every failure is a rejected record with its reason."""
    t0 = time.perf_counter()
    inv, task = problem.inventory, problem.task
    mass = sum(inv.stock[inv.index(t)].mass for t in candidate.types)
    base: dict[str, Any] = {"key": candidate.key, "index": candidate.index,
                            "expression": candidate.expression,
                            "types": candidate.types, "modules": candidate.modules,
                            "dof": candidate.dof, "mass": round(mass, 9)}
    try:
        robot = build_robot(inv, candidate)
        checker = _Checker(robot, task)
    except AcdmError as exc:
        return _reject(base, "model", f"the robot cannot be built: {exc}", t0)
    unknown = [lim.name for lim in robot.limits if lim.rated_effort is None]
    if unknown:
        return _reject(base, "ratings", f"the rated torque of {', '.join(unknown)} is "
                       "unknown, so the torque check cannot be made", t0)
    n = len(task.targets)
    solution: dict[int, Array] = {}
    ratios: dict[int, Array] = {}
    why: dict[int, tuple[str, str]] = {}
    allowed = 1.0 - task.torque_margin
    for attempt in range(task.ik.attempts):
        # a target the IK did not reach (with its restarts) is not tried again; other
        # seeds are for targets whose solution failed the torque or workspace check
        pending = [i for i in range(n) if i not in solution and not (
            i in why and why[i][0] in ("reach", "ik"))]
        if not pending:
            break
        solved = []
        for i, r in zip(pending, checker.solve(pending, task.ik.seed + attempt), strict=True):
            target = task.targets[i]
            if not r.success:
                stage = "reach" if "farther than the reach bound" in r.reason else "ik"
                if i not in why:
                    why[i] = (stage, f"{target.name} at {_vec(target.pose[:3, 3])} "
                              f"{checker.unit} was not reached: {r.reason}")
                continue
            if np.any(r.q < checker.lower - _TOL) or np.any(r.q > checker.upper + _TOL):
                why[i] = ("limits", f"the IK solution for {target.name} leaves the joint "
                          "ranges")
                continue
            solved.append((i, r.q))
        if not solved:
            continue
        ratio = checker.torque(np.stack([q for _, q in solved]))
        for (i, q), row in zip(solved, ratio, strict=True):
            target = task.targets[i]
            worst = int(np.argmax(row))
            if row[worst] > allowed * (1 + 1e-9):
                lim = robot.limits[worst]
                unit = "N·m" if lim.kind == "R" else "N"
                why[i] = ("torque", f"at {target.name}, joint {lim.name} needs "
                          f"{row[worst] * checker.rated[worst]:.4g} {unit}, more than "
                          f"{allowed * checker.rated[worst]:.4g} {unit} (rated "
                          f"{checker.rated[worst]:.4g} {unit} less the "
                          f"{task.torque_margin:.0%} margin)")
                continue
            box = checker.outside(q)
            if box:
                why[i] = ("workspace", f"at {target.name}, {box}")
                continue
            solution[i], ratios[i] = q, row
    missing = [i for i in range(n) if i not in solution]
    if missing:
        stage, reason = why[missing[0]]
        if len(missing) > 1:
            reason += f" (and {len(missing) - 1} more target(s) failed)"
        return _reject(base, stage, reason, t0)
    Q = np.stack([solution[i] for i in range(n)])
    changes = None
    if task.current is not None:
        from acdm.reconfig.api import reconfiguration

        changes = reconfiguration(task.current, robot.description).cost
    manip = np.atleast_1d(robot.manipulability(Q))
    margin = 1.0 - float(np.max(np.stack([ratios[i] for i in range(n)])))
    return Evaluation(**base, feasible=True, stage="ok", reason="",
                      manipulability=round(float(np.min(manip)), 12),
                      torque_margin=round(margin, 12),
                      solutions=tuple(tuple(round(float(v), 12) for v in q) for q in Q),
                      seconds=time.perf_counter() - t0, changes=changes)
