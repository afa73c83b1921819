"""Timor 1.1.1's side of ``benchmarks/cobra_search_bench.py``: search an IMPROV assembly,
goal configurations and a joint motion for a CoBRA task with Timor's own tools, and
judge solutions with Timor. Run in Timor's environment, never acdm's (acdm never
imports Timor)::

    ~/.cache/timor-venv/bin/python benchmarks/timor_task_search.py search TASK.json \\
        --budget 60 --seed 0 --solution OUT.json
    ~/.cache/timor-venv/bin/python benchmarks/timor_task_search.py judge TASK.json SOLUTION.json

Each prints one line of JSON.

``search`` is built only from what Timor ships (it has no task solver of its own):

1. **Assemblies**: Timor's genetic algorithm (``timor.configuration_search.GA``, pygad,
   its default hyperparameters: 20 individuals of 12 genes; base module first,
   end-effector last, empty slots allowed) over the IMPROV database
   (``ModulesDB.from_name("IMPROV")``), stopped by the time budget.
2. **Fitness of one assembly**: the base at the task's nominal ``basePlacement`` (the
   identity without one; Timor searches no base pose), then Timor's default assembly
   filters (``AssemblyFilter.default_filters``: module length, robot creation, IK
   ignoring self-collisions with 150 iterations, IK with the task's constraints and
   obstacles with 1500 iterations). The module-length filter is left out where Timor
   cannot compute it (a ``basePlacement`` without a Cartesian tolerance, or none).
3. **Motion** for an assembly passing the filters: the goals in order (the
   ``allGoalsFulfilledInOrder`` order where given), the filters' IK configuration for
   ``at``/``reach`` goals, ``greedy_ik_trajectory`` for ``follow`` goals, the
   configuration held for ``pause``, the referenced configuration for ``returnTo``.
   Between them rest-to-rest quintic joint segments (Timor's ``jtraj``), each as long as
   the joint velocity limits need; through an untimed ``follow`` constant joint speed
   from pose to pose, through a timed one quintics at its times. Speed scale 1, then
   1/2, 1/4, 1/8 while Timor's judge finds only a joint or end-effector limit broken.
   Nothing here plans around obstacles: the straight joint-space segments are only
   checked, by the judge. Besides the filters' goal configurations, :data:`IK_RETRIES`
   more sets are tried per assembly (IK chained goal to goal, random restarts allowed);
   the valid motion of lowest cost is kept.
4. **Judge**: ``SolutionTrajectory(...).valid`` and ``.cost`` (cost function ``cyc``
   unless ``--cost`` says otherwise). The fitness is ``1e6 - cost`` for a valid
   solution, else ``1000 * (goals IK reached) + (filters passed)``; the best valid
   solution of the run is kept and written. ``judge`` reports Timor's verdict on any
   solution file, the cost recomputed with ``--cost`` whatever the file names.

Timor's GA imports ``tqdm`` for its progress bar; when the environment lacks it, a stub
is put in its place (the progress bar is off).
"""

# Timor is not installed where mypy checks acdm: its imports are not resolved there
# mypy: disable-error-code="import-not-found, import-untyped"
from __future__ import annotations

import argparse
import datetime
import itertools
import json
import logging
import signal
import sys
import time
import types
import warnings
from pathlib import Path
from typing import Any

import numpy as np

START = time.perf_counter()
#: Further goal configurations per assembly (IK chained goal to goal), besides the
#: filters' own; the motion of lowest cost is kept.
IK_RETRIES = 2
#: Speed scales tried, fastest first, while a joint or end-effector limit is broken.
SPEEDS = (1.0, 0.5, 0.25, 0.125)
#: Constraint class names a slower motion can cure.
SPEED_FAILURES = {"JointLimits", "EndEffector"}


class OutOfTime(Exception):
    """The budget is spent (raised in the fitness function only)."""


_IN_FITNESS = False


def _alarm(_signum: int, _frame: Any) -> None:
    """At the deadline: interrupt the fitness evaluation under way (Timor's IK callbacks
    cannot break its loops: ``chain_callbacks`` turns BREAK into FALSE); later ones return
    at once, and the GA stops at the end of the generation."""
    if _IN_FITNESS:
        raise OutOfTime


def _quiet() -> None:
    warnings.filterwarnings("ignore")
    logging.disable(logging.WARNING)
    if "tqdm" not in sys.modules:
        try:
            import tqdm  # noqa: F401
        except ImportError:
            stub = types.ModuleType("tqdm")
            stub.tqdm = None  # type: ignore[attr-defined]
            sys.modules["tqdm"] = stub


def _load_task(path: Path) -> Any:
    from timor.task.Task import Task

    return Task.from_json_file(path)


def _base_pose(task: Any) -> Any:
    from timor.task.Constraints import BasePlacement
    from timor.utilities.transformation import Transformation

    bases = [c for c in task.constraints if isinstance(c, BasePlacement)]
    if not bases:
        return Transformation.neutral()
    return Transformation(bases[0].base_pose.nominal.in_world_coordinates())


def _goal_order(task: Any) -> list[Any]:
    """The task's goals as listed, those an ``allGoalsFulfilledInOrder`` names in its order."""
    from timor.task.Constraints import GoalOrderConstraint

    goals = list(task.goals)
    for c in task.constraints:
        if isinstance(c, GoalOrderConstraint):
            ordered = [g for g in goals if g.id in c.order]
            ranked = iter(sorted(ordered, key=lambda g: list(c.order).index(g.id)))
            goals = [next(ranked) if g.id in c.order else g for g in goals]
    return goals


class Search:
    """One run: the GA's fitness function, the motion builder and the best solution."""

    def __init__(self, task: Any, budget: float, seed: int, cost: str,
                 modules: tuple[str, ...] = ()) -> None:
        from timor.configuration_search.AssemblyFilter import (
            AssemblyModuleLengthFilter,
            InverseKinematicsSolvable,
            RobotCreationFilter,
        )
        from timor.Module import ModulesDB
        from timor.task import CostFunctions

        self.task = task
        self.deadline = START + budget
        self.rng = np.random.default_rng(seed)
        self.cost_function = CostFunctions.CostFunctionBase.from_descriptor(cost)
        self.db = ModulesDB.from_name("IMPROV")
        if modules:  # the same database, only these module types (by name)
            names = {m.name for m in self.db}
            if set(modules) - names:
                raise SystemExit(f"not in IMPROV: {sorted(set(modules) - names)}")
            # keep the database's model settings (IMPROV: ignore_collisions rigid_via_joint)
            self.db = ModulesDB([m for m in self.db if m.name in modules], name=self.db.name,
                                **self.db._model_generation_kwargs)
        self.base = _base_pose(task)
        self.dt = float(task.header.timeStepSize)
        self.goals = _goal_order(task)
        # Timor's default_filters(task), the length filter only where Timor can compute it
        self.filters: list[Any] = [RobotCreationFilter(),
                                   InverseKinematicsSolvable(ignore_self_collisions=True,
                                                             max_iter=150),
                                   InverseKinematicsSolvable(task=task, max_iter=1500)]
        length = AssemblyModuleLengthFilter(self.db)
        try:
            length._get_task_required_length(task)
            self.filters.insert(0, length)
            self.length_filter = True
        except (ValueError, AttributeError):
            self.length_filter = False
        self.evaluated = 0
        self.passed_filters = 0
        self.motions = 0
        self.best: Any = None
        self.best_cost = float("inf")
        self.best_modules: tuple[str, ...] = ()
        self.t_first: float | None = None
        self.t_best: float | None = None

    def left(self) -> float:
        return self.deadline - time.perf_counter()

    # -- the GA's fitness --------------------------------------------------------------
    def fitness(self, assembly: Any, ga: Any, index: int) -> float:
        """The GA's fitness; interrupted at the deadline (see :func:`_alarm`)."""
        if self.left() <= 0:
            return -1.0
        global _IN_FITNESS
        _IN_FITNESS = True
        try:
            return self._fitness(assembly)
        except OutOfTime:
            return -1.0
        finally:
            _IN_FITNESS = False

    def _fitness(self, assembly: Any) -> float:
        from timor.configuration_search.AssemblyFilter import (
            IntermediateFilterResults,
        )

        self.evaluated += 1
        robot = assembly.robot
        robot.set_base_placement(self.base)
        robot._rng = np.random.default_rng(self.rng.integers(2**32))
        results = IntermediateFilterResults()
        passed = 0
        for f in self.filters:
            with results.allow_changes():
                ok = f.check(assembly, self.task, results, stop_early=False)
            if not ok:
                break
            passed += 1
        reached = sum(bool(v) for v in results.goal_ik_success.values())
        if passed < len(self.filters):
            return 1000.0 * reached + passed
        self.passed_filters += 1
        best: float | None = None
        q_goals: dict[str, np.ndarray] | None = {
            k: np.asarray(v) for k, v in results.q_goal_pose.items()}
        for attempt in range(IK_RETRIES + 1):
            if self.left() <= 0:
                break
            if attempt:
                q_goals = self._chained_ik(robot)
                if q_goals is None:
                    continue
            assert q_goals is not None
            outcome = self._motion(assembly, q_goals)
            if outcome == "no waypoints":
                break  # a follow goal's greedy IK failed (after its own retries)
            if isinstance(outcome, float) and (best is None or outcome < best):
                best = outcome
            if not self._has_ik_goals():
                break  # nothing to vary
        if best is not None:
            return 1e6 - best
        return 1000.0 * reached + passed

    def _has_ik_goals(self) -> bool:
        from timor.task import Goals

        return any(type(g) in (Goals.At, Goals.Reach) for g in self.goals)

    def _chained_ik(self, robot: Any) -> dict[str, np.ndarray] | None:
        """IK for the ``at``/``reach`` goals in order, each started from the previous
        goal's configuration (random restarts allowed), with the task's constraints."""
        from timor.task import Goals

        out: dict[str, np.ndarray] = {}
        q_init = None
        for g in self.goals:
            if type(g) in (Goals.At, Goals.Reach):
                q, ok = robot.ik(g.goal_pose, q_init=q_init, task=self.task, max_iter=1500)
                if not ok:
                    return None
                out[g.id] = q_init = np.asarray(q)
        return out

    # -- motion ------------------------------------------------------------------------
    def _waypoints(self, robot: Any, q_goals: dict[str, np.ndarray]
                   ) -> list[tuple[np.ndarray, str | None, float | None]] | None:
        """(configuration, goal reached there, fixed duration of the segment to it or
        None for a rest-to-rest quintic; -1 marks a pause held)."""
        from timor.task import Goals
        from timor.utilities.trajectory import greedy_ik_trajectory

        points: list[tuple[np.ndarray, str | None, float | None]] = []
        at_goal: dict[str, np.ndarray] = {}
        q = q_goals[self.goals[0].id] if self.goals and self.goals[0].id in q_goals else None
        if q is None:
            q = np.zeros(robot.dof)
            if self.goals and isinstance(self.goals[0], Goals.Follow):
                q = None
        if q is not None:
            points.append((q, None, None))
        for g in self.goals:
            if type(g) in (Goals.At, Goals.Reach):
                points.append((q_goals[g.id], g.id, None))
            elif isinstance(g, Goals.Pause):
                points.append((points[-1][0], g.id, -float(g.duration)))
            elif isinstance(g, Goals.ReturnTo):
                target = at_goal.get(g.return_to_goal) if g.return_to_goal else points[0][0]
                if target is None:
                    return None
                points.append((target, g.id, None))
            elif isinstance(g, Goals.Follow):
                q_init = points[-1][0] if points else None
                try:
                    follow = greedy_ik_trajectory(g.trajectory, robot, q_init=q_init,
                                                  task=self.task, max_iter=500, retries=3)
                except ValueError:
                    return None
                qs = np.asarray(follow.q)
                times = np.asarray(g.trajectory.t) if g.trajectory.is_timed else None
                if not points:
                    points.append((qs[0], None, None))
                for i, qi in enumerate(qs):
                    fixed = None
                    if times is not None and i > 0:
                        fixed = float(times[i] - times[i - 1])
                    elif times is None and i > 0:
                        fixed = 0.0  # sampled at the next step(s), see _segments
                    points.append((qi, g.id if i == len(qs) - 1 else None, fixed))
            else:
                return None
            at_goal[g.id] = points[-1][0]
        if not points:
            points.append((np.zeros(robot.dof), None, None))
        return points

    def _trajectory(self, robot: Any, points: list[tuple[np.ndarray, str | None, float | None]],
                    speed: float) -> Any:
        from timor.utilities.rtb_trajectory import jtraj
        from timor.utilities.trajectory import Trajectory

        dt = self.dt
        vmax = speed * np.asarray(robot.joint_velocity_limits, dtype=float)
        qs, dqs, ddqs = [points[0][0][None]], [np.zeros((1, robot.dof))], [np.zeros((1, robot.dof))]
        goal2step: dict[str, int] = {}
        steps = 1
        if points[0][1] is not None:
            goal2step[points[0][1]] = 0
        for (a, _, _), (b, goal, fixed) in itertools.pairwise(points):
            d = np.abs(b - a)
            if fixed is None and not d.any():  # already there
                if goal is not None:
                    goal2step[goal] = steps - 1
                continue
            if fixed is not None and fixed < 0:  # a pause: hold
                n = max(1, int(np.ceil(-fixed / dt - 1e-9)))
                qs.append(np.tile(a, (n, 1)))
                dqs.append(np.zeros((n, robot.dof)))
                ddqs.append(np.zeros((n, robot.dof)))
            elif fixed is not None and fixed == 0.0:  # untimed follow: constant speed
                n = max(1, int(np.ceil(float(np.max(d / vmax, initial=0.0)) / dt - 1e-9)))
                s = np.arange(1, n + 1)[:, None] / n
                qs.append(a + s * (b - a))
                dqs.append(np.tile((b - a) / (n * dt), (n, 1)))
                ddqs.append(np.zeros((n, robot.dof)))
            else:
                T = fixed if fixed is not None else 1.875 * float(np.max(d / vmax, initial=0.0))
                n = max(2, int(np.ceil(T / dt - 1e-9)))
                seg = jtraj(a, b, np.arange(n + 1) * dt)
                qs.append(seg.q[1:])
                dqs.append(seg.qd[1:])
                ddqs.append(seg.qdd[1:])
                qs[-1][-1] = b
            steps += qs[-1].shape[0]
            if goal is not None:
                goal2step[goal] = steps - 1
        if dqs[-1][-1].any():  # ends moving (an untimed follow): one more step to stop
            qs.append(qs[-1][-1:])
            dqs.append(np.zeros((1, robot.dof)))
            ddqs.append(np.zeros((1, robot.dof)))
        q = np.vstack(qs)
        dq, ddq = np.vstack(dqs), np.vstack(ddqs)
        # finite differences where follow samples meet rest (velocity steps): ddq
        # consistent with the sampled velocities
        jumps = np.abs(np.diff(dq, axis=0)).max(axis=1, initial=0.0) > 0
        for i in np.flatnonzero(jumps):
            if not ddq[i + 1].any():
                ddq[i + 1] = (dq[i + 1] - dq[i]) / dt
        t = np.round(np.arange(q.shape[0]) * dt, 10)
        if q.shape[0] == 1:  # one sample: hold it one step (a trajectory has a duration)
            q, dq, ddq = np.vstack([q, q]), np.zeros((2, robot.dof)), np.zeros((2, robot.dof))
            t = np.array([0.0, dt])
        goal2time = {g: float(t[i]) for g, i in goal2step.items()}
        return Trajectory(t=t, q=q, dq=dq, ddq=ddq, goal2time=goal2time)

    def _motion(self, assembly: Any, q_goals: dict[str, np.ndarray]) -> float | str:
        """Build, judge and keep the motion: its cost when valid, else why not."""
        from timor.task.Solution import SolutionHeader, SolutionTrajectory

        points = self._waypoints(assembly.robot, q_goals)
        if points is None:
            return "no waypoints"
        for speed in SPEEDS:
            if self.left() <= 0:
                return "time"
            self.motions += 1
            trajectory = self._trajectory(assembly.robot, points, speed)
            header = SolutionHeader(taskID=self.task.id,
                                    author=["acdm benchmarks/timor_task_search.py (Timor 1.1.1)"],
                                    date=datetime.date.today())
            sol = SolutionTrajectory(trajectory, header, self.task, assembly,
                                     self.cost_function, self.base)
            try:
                valid = bool(sol.valid)
            except (IndexError, ValueError):  # Timor's dynamics fail on 0-DOF robots
                return "judge failed"
            if valid:
                cost = float(sol.cost)
                now = time.perf_counter() - START
                if self.t_first is None:
                    self.t_first = now
                if cost < self.best_cost:
                    self.best, self.best_cost, self.t_best = sol, cost, now
                    self.best_modules = tuple(assembly.original_module_ids)
                return cost
            failed = {type(c).__name__ for c in sol.failed_constraints}
            if sol.failed_goals or not failed <= SPEED_FAILURES:
                return "invalid"
        return "too fast"


def search(args: argparse.Namespace) -> dict[str, Any]:
    from timor.configuration_search.GA import GA

    task = _load_task(Path(args.task))
    modules = tuple(args.modules.split(",")) if args.modules else ()
    run = Search(task, args.budget, args.seed, args.cost, modules)
    signal.signal(signal.SIGALRM, _alarm)
    signal.setitimer(signal.ITIMER_REAL, max(run.left(), 1e-3))
    ga = GA(run.db, rng=np.random.default_rng(args.seed))
    np.random.seed(args.seed)  # pygad's and Timor's own draws from the global generator
    hp: dict[str, Any] = {"num_generations": 100000}
    if args.genes:
        hp["num_genes"] = args.genes
    generations = 0
    try:
        instance = ga.optimize(run.fitness, hp=hp, progress_bar=False, debug_logging_frequency=None,
                               timeout=max(run.left(), 0.0), save_best_solutions=False,
                               random_seed=args.seed, suppress_warnings=True)
        generations = int(instance.generations_completed)
    except ValueError as exc:  # pygad / Timor refusing (e.g. no valid crossover)
        error = str(exc)
    else:
        error = ""
    signal.setitimer(signal.ITIMER_REAL, 0)
    seconds = time.perf_counter() - START
    if run.best is not None and args.solution:
        data = run.best.to_json_data()
        data["moduleConnection"] = sorted(map(list, data["moduleConnection"]))
        Path(args.solution).write_text(json.dumps(data) + "\n", encoding="utf-8")
    return {"solved": run.best is not None,
            "cost": run.best_cost if run.best is not None else None,
            "cost_function": run.cost_function.descriptor(),
            "seconds": seconds, "t_first": run.t_first, "t_best": run.t_best,
            "modules": list(run.best_modules), "assemblies": run.evaluated,
            "passed_filters": run.passed_filters, "motions": run.motions,
            "generations": generations, "length_filter": run.length_filter,
            "module_types": sorted(m.name for m in run.db),
            "genes": int(args.genes or GA.hp_default["num_genes"]),
            "error": error}


def judge(args: argparse.Namespace) -> dict[str, Any]:
    from timor.task import CostFunctions
    from timor.task.Solution import SolutionTrajectory

    task = _load_task(Path(args.task))
    sol = SolutionTrajectory.from_json_file(Path(args.solution), {task.id: task})
    cost = CostFunctions.CostFunctionBase.from_descriptor(args.cost)
    return {"valid": bool(sol.valid), "cost": float(cost.evaluate(sol)),
            "cost_function": cost.descriptor(),
            "file_cost_function": sol.cost_function.descriptor(),
            "failed_constraints": sorted({type(c).__name__ for c in sol.failed_constraints}),
            "failed_goals": sorted(g.id for g in sol.failed_goals),
            "modules": [str(m) for m in sol.module_assembly.original_module_ids]}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0] if __doc__ else None)
    sub = parser.add_subparsers(dest="command", required=True)
    s = sub.add_parser("search")
    s.add_argument("task")
    s.add_argument("--budget", type=float, default=60.0, help="seconds from start (default 60)")
    s.add_argument("--seed", type=int, default=0)
    s.add_argument("--cost", default="cyc", help="CoBRA cost descriptor (default cyc)")
    s.add_argument("--solution", help="write the best valid solution here")
    s.add_argument("--modules", help="only these IMPROV module types, by name, comma "
                   "separated (default: the whole database)")
    s.add_argument("--genes", type=int, help="the GA's genes: most modules of an assembly, "
                   "base and end effector included (default Timor's, 12)")
    j = sub.add_parser("judge")
    j.add_argument("task")
    j.add_argument("solution")
    j.add_argument("--cost", default="cyc", help="the cost reported (default cyc)")
    args = parser.parse_args(argv)
    _quiet()
    out = search(args) if args.command == "search" else judge(args)
    print(json.dumps(out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
