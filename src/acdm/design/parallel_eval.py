"""Evaluate a parallel candidate (:mod:`acdm.design.parallel_families`) against the task.

The candidate's robot file data is loaded with :func:`acdm.load` (a
:class:`~acdm.robots.closed.ParallelRobot`); then, for every target (a pose of the tool,
which is the platform's frame — plus the inventory's ``tool`` — when there is no arm):

1. ``ik``: the mechanism is assembled at the target: per-leg inverse kinematics
   (closed form for prismatic legs, else numeric) and, with an arm, the arm; success
   means every loop closes and the tool is on the target within 1e-9 (length unit and
   rad), :meth:`acdm.parallel.mechanism.ClosedChain.ikine`;
2. ``limits``: every joint, actuated and passive, within its range (and cone);
3. ``mobility``: the rank-based mobility at that assembly equals the number of actuated
   joints (one per leg plus the arm's joints): the mechanism neither locks nor has
   uncontrolled motions there;
4. ``singular``: not a type I or type II singularity there;
5. ``torque``: the static actuator forces and torques holding the mechanism (module
   masses and the task's payload at the tool; spanning-tree statics with the loops'
   Lagrange multipliers, :mod:`acdm.parallel.dynamics`) within
   ``(1 − torque_margin) · rated``; passive joints carry none.

Objectives: ``modules``, ``mass``, ``torque_margin`` as for serial chains;
``manipulability`` is the worst type II singularity measure over the targets (0 at a
singularity, ≤ 1). ``model`` rejects as for serial candidates; an actuator of unknown
rating is left out of the torque check (:mod:`acdm.design.ratings`). Paths, workspace
boxes and collision checks are not made for parallel candidates (the search refuses a
task that asks for them).
"""

from __future__ import annotations

import time
from dataclasses import replace
from typing import Any

import numpy as np

from acdm.design.build import catalog_paths
from acdm.design.evaluate import Evaluation, Problem
from acdm.design.parallel_families import FRAME, ParallelCandidate
from acdm.errors import AcdmError

__all__ = ["evaluate_parallel", "parallel_robot"]


def _vec(v: Any) -> str:
    return "(" + ", ".join(f"{x:.4g}" for x in v) + ")"


def parallel_robot(problem: Problem, candidate: ParallelCandidate) -> Any:
    """The candidate's :class:`~acdm.robots.closed.ParallelRobot`, through its robot file
    data and :func:`acdm.load`."""
    from acdm.robots.dispatch import load

    inv = problem.inventory
    return load(candidate.robot_mapping(inv.length_unit, tool=inv.tool,
                                        catalogs=catalog_paths(inv)))


def _base(problem: Problem, c: ParallelCandidate) -> dict[str, Any]:
    inv = problem.inventory
    mass = sum(inv.stock[inv.index(t)].mass for t in c.types if t != FRAME)
    return {"key": c.key, "index": c.index, "expression": c.expression, "types": c.types,
            "modules": c.modules, "dof": c.dof, "mass": round(mass, 9)}


def evaluate_parallel(problem: Problem, candidate: ParallelCandidate) -> Evaluation:
    """Evaluate ``candidate`` (module docstring). Never raises for a bad candidate:
    every failure is a rejected record with its stage and reason."""
    t0 = time.perf_counter()
    task = problem.task
    base = _base(problem, candidate)

    def reject(stage: str, reason: str) -> Evaluation:
        return Evaluation(**base, feasible=False, stage=stage, reason=reason,
                          seconds=time.perf_counter() - t0)

    try:  # without platform_home: seeking the reference assembly costs more than the
        # evaluation, which assembles at the targets anyway (the written files keep it)
        robot = parallel_robot(problem, replace(candidate, home=None))
    except AcdmError as exc:
        return reject("model", f"the robot cannot be built: {exc}")
    limits = {lim.name: lim for lim in robot.limits}
    # an actuator of unknown rated force/torque is left out of the check and the margin
    # (design/ratings.py; a task asking for a margin on it was refused before the search)
    rated_known = any(limits[n].rated_effort is not None for n in robot.actuated)
    unit = robot.units.length
    expected = candidate.dof
    try:
        payload = robot.dynamics.payload(task.payload_kg, task.payload_com) \
            if task.payload_kg else None
    except AcdmError as exc:
        return reject("model", f"the payload cannot be placed on the tool: {exc}")
    allowed = 1.0 - task.torque_margin
    solutions, measures, worst = [], [], 0.0
    for target in task.targets:
        where = f"{target.name} at {_vec(target.pose[:3, 3])} {unit}"
        try:
            ik = robot.ikine(target.pose, frame="tool", mask=list(target.mask),
                             restarts=task.ik.restarts, seed=task.ik.seed)
        except AcdmError as exc:
            return reject("ik", f"{where} was not reached: {exc}")
        if not ik.success:
            return reject("ik", f"{where} was not reached: {ik.reason}")
        bad = robot.mechanism.limits.violations(ik.q)
        if bad:
            return reject("limits", f"at {target.name}, the assembly leaves the joint "
                          f"ranges: {', '.join(bad)}")
        try:
            rank = robot.mobility(ik.q).rank
            sing = robot.singularities(ik.q)
            report = robot.torque_report(ik.q, payload=payload, gravity=task.gravity)
        except AcdmError as exc:
            return reject("mobility", f"at {target.name}, the assembly cannot be analysed: "
                          f"{exc}")
        if rank is None or rank.mobility != expected:
            got = "unknown" if rank is None else str(rank.mobility)
            return reject("mobility", f"at {target.name}, the mobility by rank is {got}, not "
                          f"the {expected} of its actuated joints "
                          f"({', '.join(robot.actuated)})")
        if sing.singular:
            return reject("singular", f"at {target.name}, the mechanism is {sing.summary()}")
        for j in report.joints:
            if j.name not in robot.actuated or not j.rated:
                continue
            ratio = abs(j.torque) / j.rated
            if ratio > allowed * (1 + 1e-9):
                return reject("torque", f"at {target.name}, actuator {j.name} needs "
                              f"{abs(j.torque):.4g} {j.unit}, more than "
                              f"{allowed * j.rated:.4g} {j.unit} (rated {j.rated:.4g} "
                              f"{j.unit} less the {task.torque_margin:.0%} margin)")
            worst = max(worst, ratio)
        solutions.append(tuple(round(float(v), 12) for v in ik.q))
        measures.append(float(sing.measure_ii))
    return Evaluation(**base, feasible=True, stage="ok", reason="",
                      manipulability=round(float(np.min(measures)), 12),
                      torque_margin=round(1.0 - worst, 12) if rated_known else None,
                      solutions=tuple(solutions),
                      seconds=time.perf_counter() - t0)
