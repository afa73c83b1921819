"""Freeze Timor's costs of two trajectories of the IMPROV 6-DOF arm for the tests.

Run in Timor's own venv (timor-python 1.1.1; acdm never imports Timor):

    ~/.cache/timor-venv/bin/python tools/make_cost_refs.py

It builds the arm of ``examples/improv-6dof.yaml`` (CoBRA modules 1, 21, 4, 22, 5, 23,
101 of ``acdm:improv``, ``src/acdm/catalog/sets/improv/modules.json``) in Timor, times
two motions given by formula on a fixed time grid, and writes to
``tests/data/motion_cost_refs.json``: the samples (``t``, ``q``, ``dq``, ``ddq``),
Timor's torques with and without rotor inertia and friction (``robot.id``, gravity
``(0, 0, -9.81)``), and what Timor's cost functions (``timor.task.CostFunctions``) give
on a ``SolutionTrajectory`` of them.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
from timor.Module import ModuleAssembly, ModulesDB
from timor.task import CostFunctions, Solution, Task
from timor.utilities.trajectory import Trajectory

ROOT = Path(__file__).resolve().parents[1]
#: acdm:improv in the source tree (not through the examples/modules link, which a
#: checkout without symbolic links lacks; Timor's venv cannot import acdm).
DB = ROOT / "src" / "acdm" / "catalog" / "sets" / "improv"
OUT = ROOT / "tests" / "data" / "motion_cost_refs.json"
CHAIN = ["1", "21", "4", "22", "5", "23", "101"]
DESCRIPTORS = ["cyc", "mechEnergy", "linkMechEnergy", "qDist", "effort", "mass", "numJ",
               "cyc_0.5,mechEnergy_2,qDist", "cyc_-1,qDist_0.25"]


def motion(kind: str) -> tuple[np.ndarray, ...]:
    """Samples of a motion given by formula: a quintic rest-to-rest move, or a swing
    whose joints speed up and slow down against each other (power of both signs)."""
    if kind == "quintic":
        dt, duration = 0.01, 2.0
        t = np.arange(0, round(duration / dt) + 1) * dt
        s = t / duration
        q0 = np.zeros(6)
        dq_total = np.array([1.0, 0.6, -0.8, 1.2, -0.5, 0.9])
        shape = 10 * s**3 - 15 * s**4 + 6 * s**5
        rate = (30 * s**2 - 60 * s**3 + 30 * s**4) / duration
        accel = (60 * s - 180 * s**2 + 120 * s**3) / duration**2
        return (t, q0 + np.outer(shape, dq_total), np.outer(rate, dq_total),
                np.outer(accel, dq_total))
    dt, duration = 0.02, 3.0
    t = np.arange(0, round(duration / dt) + 1) * dt
    amp = np.array([0.8, 0.5, 0.7, -0.6, 0.9, 0.4])
    freq = np.array([1.0, 1.5, 0.7, 2.0, 1.2, 0.9])
    phase = np.array([0.0, 0.5, 1.0, 1.5, 2.0, 2.5])
    w = 2 * np.pi * freq / duration
    arg = np.outer(t, w) + phase
    return t, amp * np.sin(arg), amp * w * np.cos(arg), -amp * w**2 * np.sin(arg)


def main() -> None:
    db = ModulesDB.from_json_file(DB / "modules.json", package_dir=DB)
    assembly = ModuleAssembly.from_serial_modules(db, CHAIN)
    robot = assembly.robot
    task = Task.Task.empty()
    out = {"timor": "timor-python 1.1.1", "chain": CHAIN, "gravity": [0.0, 0.0, -9.81],
           "robot": "examples/improv-6dof.yaml", "trajectories": []}
    for kind in ("quintic", "swing"):
        t, q, dq, ddq = motion(kind)
        trajectory = Trajectory(t=t, q=q, dq=dq, ddq=ddq)
        costs = {}
        for text in DESCRIPTORS:
            cost = CostFunctions.CostFunctionBase.from_descriptor(text)
            solution = Solution.SolutionTrajectory(
                trajectory, Solution.SolutionHeader(taskID=task.id), task, assembly, cost)
            costs[text] = {"value": float(cost.evaluate(solution)),
                           "descriptor": cost.descriptor()}
        drive = np.array([robot.id(a, b, c) for a, b, c in zip(q, dq, ddq, strict=True)])
        link = np.array([robot.id(a, b, c, motor_inertia=False, friction=False)
                         for a, b, c in zip(q, dq, ddq, strict=True)])
        out["trajectories"].append({
            "name": kind, "t": t.tolist(), "q": q.tolist(), "dq": dq.tolist(),
            "ddq": ddq.tolist(), "tau_drive": drive.tolist(), "tau_link": link.tolist(),
            "mass": float(robot.mass), "dof": int(robot.dof), "costs": costs})
    OUT.write_text(json.dumps(out, indent=1) + "\n", encoding="utf-8")
    print(f"wrote {OUT}")


if __name__ == "__main__":
    main()
