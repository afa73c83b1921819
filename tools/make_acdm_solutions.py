"""Freeze acdm's solver's solutions of the sample tasks into tests/data/cobra/acdm-written/.

Run with acdm's environment (never Timor's), then have Timor judge them:

    python tools/make_acdm_solutions.py      # acdm installed (or PYTHONPATH=src)
    ~/.cache/timor-venv/bin/python tools/make_cobra_verdicts.py

For every sample task the IMPROV 6-DOF arm can do (:data:`TASKS`) it runs
:func:`acdm.tasks.solve.solve` (seed 0, the default budget, the task's cost
function of :data:`TASKS`) and writes the solution as
``solve_<task ID, / as _>.json``. The motion is rounded as tools/make_cobra_verdicts.py
rounds Timor's own files (q, dq, ddq to 6 decimals, t and the goal times to 10) when
acdm's judge still finds the rounded motion valid, else kept as found (the script says
which); the cost written is the judge's for the motion in the file.
make_cobra_verdicts.py records Timor's verdict on every file of acdm-written/ in
verdicts.json (and stops if Timor finds one invalid); tests/tasks/test_solve.py checks
that Timor judged each valid and that acdm's judge agrees.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np

from acdm.catalog.portable import shipped_set
from acdm.tasks import (
    Assembly,
    Solution,
    Trajectory,
    build_robot,
    judge,
    load_module_set,
    read_task,
    write_solution,
)
from acdm.tasks.solve import solve

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "tests" / "data" / "cobra"
OUT = DATA / "acdm-written"
ARM = Assembly("IMPROV", ("1", "21", "4", "22", "5", "23", "101"))
#: The tasks and the cost each solution is optimised for (several, so that Timor's costs
#: of acdm's motions are compared on torques and distances too, not only on time).
TASKS = {"simple/Empty": "cyc", "simple/PTP_3": "mechEnergy", "simple/traj_1": "effort",
         "acdm/base": "cyc", "acdm/floor": "cyc", "acdm/goals": "cyc,qDist_0.5",
         "acdm/obstacle": "cyc", "acdm/speed": "mechEnergy"}
SEED = 0
#: A file larger than this (bytes) is not frozen (the data stays small).
MAX_BYTES = 1_500_000


def rounded(trajectory: Trajectory) -> Trajectory:
    """The trajectory as the frozen files hold it (6 decimals; times to 10)."""
    t, q, dq, ddq = trajectory.arrays()
    q, dq, ddq = (np.round(a, 6) + 0.0 for a in (q, dq, ddq))  # + 0.0: no -0.0 written
    return Trajectory.of(np.round(t, 10), q, dq, ddq,
                         goal2time={k: round(v, 10) for k, v in trajectory.goal2time})


def main() -> None:
    robot = build_robot(ARM, load_module_set(shipped_set("acdm:improv")))
    OUT.mkdir(parents=True, exist_ok=True)
    for name, cost_function in TASKS.items():
        task = read_task(DATA / f"{name}.json")
        attempt = solve(task, robot, ARM, cost_function=cost_function, seed=SEED)
        if attempt.solution is None:
            raise SystemExit(f"{name}: no solution ({attempt.reason})")
        solution: Solution = attempt.solution
        small = replace(solution, trajectory=rounded(solution.trajectory))
        verdict = judge(task, small, robot)
        if verdict.valid:
            solution, how = replace(small, cost=verdict.cost), "rounded"
        else:
            how = f"full precision (rounded: {[f.kind for f in verdict.failures]})"
        path = OUT / f"solve_{name.replace('/', '_')}.json"
        write_solution(solution, path)
        size = path.stat().st_size
        if size > MAX_BYTES:
            path.unlink()
            print(f"{name:14s} left out: {size} bytes")
            continue
        print(f"{name:14s} {cost_function} = {solution.cost:.6g}, {how}, {size} bytes, "
              f"{attempt.seconds:.1f} s")


if __name__ == "__main__":
    main()
