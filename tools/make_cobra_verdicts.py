"""Freeze Timor 1.1.1's verdicts on CoBRA solutions into tests/data/cobra/verdicts.json.

Run with Timor's own environment (never with acdm's; acdm never imports Timor):

    ~/.cache/timor-venv/bin/python tools/make_cobra_verdicts.py

It builds IMPROV solutions (the 6-DOF arm base · PB21 · L1 · PB22 · L2 · PB23 · L11)
for the sample tasks in tests/data/cobra/simple/ and for small tasks of its own in
tests/data/cobra/acdm/ (written here, in the same format, and read back by Timor):
valid ones, and ones broken in one way each — a goal missed, q / dq / ddq / tau over a
limit, a self-collision, an obstacle collision (also one touching the base), the base
outside its tolerance, goals out of order, an end-effector speed limit. Each solution is
written by Timor (``SolutionTrajectory.to_json_data``) to tests/data/cobra/solutions/,
and Timor's verdict (valid, cost, the failed constraints and goals) is recorded. Cases
are kept away from the borders (every margin checked below is at least 1e-3).

It also judges every file acdm wrote in tests/data/cobra/acdm-written/ (solver-made
solutions, among them acdm's own solver's, ``solve_*.json`` by
tools/make_acdm_solutions.py: run that first, with acdm's environment), each expected
valid (it stops if Timor finds one invalid).
"""

from __future__ import annotations

import json
import logging
import sys
import warnings
from pathlib import Path

import numpy as np

warnings.filterwarnings("ignore")
logging.disable(logging.WARNING)

from timor.Module import ModuleAssembly, ModulesDB  # noqa: E402
from timor.task import CostFunctions  # noqa: E402
from timor.task.Solution import SolutionHeader, SolutionTrajectory  # noqa: E402
from timor.task.Task import Task  # noqa: E402
from timor.utilities.tolerated_pose import ToleratedPose  # noqa: E402
from timor.utilities.trajectory import Trajectory  # noqa: E402
from timor.utilities.transformation import Transformation  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "tests" / "data" / "cobra"
ARM = ("1", "21", "4", "22", "5", "23", "101")
DT = 0.01
DB = ModulesDB.from_name("IMPROV")
RNG = np.random.default_rng(20261225)


def robot(base: np.ndarray):  # type: ignore[no-untyped-def]
    assembly = ModuleAssembly.from_serial_modules(DB, ARM)
    assembly.robot.set_base_placement(Transformation(base))
    assembly.robot._rng = np.random.default_rng(1)  # Timor's IK restarts: reproducible
    return assembly


def quintic(q0: np.ndarray, q1: np.ndarray, duration: float, dt: float = DT
            ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Rest-to-rest quintic from q0 to q1, sampled every dt after t = 0 (end included)."""
    s = np.arange(1, round(duration / dt) + 1) * dt / duration
    d = q1 - q0
    pos = 10 * s**3 - 15 * s**4 + 6 * s**5
    vel = (30 * s**2 - 60 * s**3 + 30 * s**4) / duration
    acc = (60 * s - 180 * s**2 + 120 * s**3) / duration**2
    q = q0 + np.outer(pos, d)
    q[-1] = q1  # exactly the target (a pause compares q bit for bit)
    dq, ddq = np.outer(vel, d), np.outer(acc, d)
    dq[-1] = 0.0
    ddq[-1] = 0.0
    return q, dq, ddq


def motion(points: list[np.ndarray], durations: list[float], dt: float = DT
           ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, list[float]]:
    """Quintic segments through ``points`` (a duration 0 holds the point for one step);
    returns t, q, dq, ddq and the time each point is reached."""
    qs, dqs, ddqs, reached = [points[0][None]], [np.zeros((1, 6))], [np.zeros((1, 6))], [0.0]
    for a, b, T in zip(points[:-1], points[1:], durations, strict=True):
        q, dq, ddq = quintic(a, b, T, dt)
        qs.append(q)
        dqs.append(dq)
        ddqs.append(ddq)
        reached.append(round(reached[-1] + T, 10))
    q = np.vstack(qs)
    t = np.round(np.arange(q.shape[0]) * dt, 10)
    return t, q, np.vstack(dqs), np.vstack(ddqs), reached


def ik(assembly, T: np.ndarray, projections: dict[str, list[float]],  # type: ignore[no-untyped-def]
       seed: np.ndarray, accept=None) -> np.ndarray:
    from timor.task import Tolerance

    tol = Tolerance.Composed([Tolerance.ToleranceBase.from_projection(k, v)
                              for k, v in projections.items()])
    pose = ToleratedPose(Transformation(T), tol)
    for attempt in range(60):
        q0 = seed if attempt == 0 else RNG.uniform(-2.5, 2.5, 6)
        q, ok = assembly.robot.ik(pose, q_init=q0, max_iter=2000)
        if ok and not assembly.robot.has_self_collision(q) and (accept is None or accept(q)):
            return np.asarray(q)
    raise RuntimeError(f"no IK solution for\n{T}")


class Maker:
    def __init__(self) -> None:
        self.records: list[dict[str, object]] = []
        self.tasks: dict[str, Task] = {}
        self.data = DATA
        self.robot = robot
        (DATA / "solutions").mkdir(parents=True, exist_ok=True)

    def task(self, task_id: str) -> Task:
        if task_id not in self.tasks:
            self.tasks[task_id] = Task.from_json_file(DATA / f"{task_id}.json")
        return self.tasks[task_id]

    def case(self, name: str, task_id: str, base: np.ndarray, t: np.ndarray, q: np.ndarray,
             dq: np.ndarray, ddq: np.ndarray, goal2time: dict[str, float],
             cost: str, expect_valid: bool) -> None:
        task = self.task(task_id)
        assembly = robot(base)
        trajectory = Trajectory(t=t, q=q, dq=dq, ddq=ddq, goal2time=goal2time)
        header = SolutionHeader(taskID=task.id, author=["acdm tools/make_cobra_verdicts.py"],
                                date="2026-12-25")
        sol = SolutionTrajectory(trajectory, header, task, assembly,
                                 CostFunctions.CostFunctionBase.from_descriptor(cost), base)
        # the file holds 6 decimals (keeps the data small); Timor judges the file as
        # written, read back
        data = sol.to_json_data()
        # Timor lists the connections in set order (varies with the hash seed): sorted
        data["moduleConnection"] = sorted(map(list, data["moduleConnection"]))
        tr = data["trajectory"]
        tr["t"] = np.round(np.asarray(tr["t"]), 10).tolist()
        for key in ("q", "dq", "ddq"):
            tr[key] = (np.round(np.asarray(tr[key]), 6) + 0.0).tolist()
        data["cost"] = 0.0
        path = DATA / "solutions" / f"{name}.json"
        path.write_text(json.dumps(data, separators=(",", ":")) + "\n", encoding="utf-8")
        sol = SolutionTrajectory.from_json_file(path, {task.id: task})
        data["cost"] = float(sol.cost)  # the cost Timor computes for the file's motion
        path.write_text(json.dumps(data, separators=(",", ":")) + "\n", encoding="utf-8")
        self.record(name, task_id, path, sol, expect_valid)

    def record(self, name: str, task_id: str, path: Path, sol: SolutionTrajectory,
               expect_valid: bool) -> None:
        valid = bool(sol.valid)
        failed_constraints = sorted({type(c).__name__ for c in sol.failed_constraints})
        failed_goals = sorted(g.id for g in sol.failed_goals)
        from timor.task.Constraints import JointLimits

        joint_parts = sorted(part for part in ("q", "dq", "ddq", "tau")
                             if not JointLimits([part]).fulfilled(sol))
        if valid != expect_valid:
            raise SystemExit(f"{name}: Timor says valid={valid} ({failed_constraints}, "
                             f"{failed_goals}); the case is wrong")
        self.records.append({"case": name, "task": f"{task_id}.json",
                             "solution": path.relative_to(DATA).as_posix(), "valid": valid,
                             "cost": float(sol.cost),
                             "cost_function": sol.cost_function.descriptor(),
                             "failed_constraints": failed_constraints,
                             "failed_goals": failed_goals, "joint_parts": joint_parts,
                             "mass": float(sol.robot.mass)})
        print(f"{name:24s} valid={valid!s:5s} cost={sol.cost:.6g} {failed_constraints} "
              f"{failed_goals} {joint_parts}")

    def write(self) -> None:
        out = {"generator": "tools/make_cobra_verdicts.py (Timor 1.1.1)",
               "robot": "IMPROV " + " ".join(ARM), "cases": self.records}
        (DATA / "verdicts.json").write_text(json.dumps(out, indent=1) + "\n", encoding="utf-8")


def main() -> None:
    mk = Maker()
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    import cobra_cases

    cobra_cases.build(mk, robot, ik, motion)
    # solutions acdm wrote (tests/tasks/test_solution.py checks acdm writes them so;
    # solve_*.json: acdm's solver, tools/make_acdm_solutions.py): Timor judges them too
    for path in sorted((DATA / "acdm-written").glob("*.json")):
        content = json.loads(path.read_text(encoding="utf-8"))
        task = mk.task(content["taskID"])
        sol = SolutionTrajectory.from_json_file(path, {task.id: task})
        mk.record(f"acdm_written_{path.stem}", content["taskID"], path, sol, True)
    mk.write()


if __name__ == "__main__":
    main()
