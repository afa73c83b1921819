"""CPU time per call of the hot paths, for comparing two source trees on a busy machine.

    PYTHONPATH=<tree>/src python benchmarks/cpu_percall.py

Prints ``name seconds`` lines: the minimum over repeats of the *thread CPU time* per
call (``time.thread_time``), which a process waiting for a core does not accumulate, so
that another process's load moves it far less than wall time. Used by
``compare_trees.py --cpu``; the performance targets themselves are wall-clock figures of
``run.py``.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

import acdm

ROBOT = Path(__file__).resolve().parents[1] / "examples" / "paper-6dof.yaml"


def per_call(fn: Callable[[], object], loops: int, repeats: int = 7) -> float:
    best = float("inf")
    for _ in range(repeats):
        start = time.thread_time()
        for _ in range(loops):
            fn()
        best = min(best, (time.thread_time() - start) / loops)
    return best


def main() -> None:
    robot = acdm.load(ROBOT)
    rng = np.random.default_rng(0)
    q = rng.uniform(-1, 1, 6)
    Q = rng.uniform(-1, 1, (20_000, 6))
    T = robot.fkine(q)
    starts = rng.uniform(-1, 1, (200, 6))
    targets = robot.fkine(starts)
    robot.jacob0(q)
    robot.ikine(T)
    robot.fkine(Q)
    k = iter(range(10**9))

    def at_solution() -> object:
        i = next(k) % 200
        return robot.ikine(targets[i], starts[i])

    figures = {
        "fkine": per_call(lambda: robot.fkine(q), 20_000),
        "jacob0": per_call(lambda: robot.jacob0(q), 20_000),
        "fkine batch of 20,000 (per pose)": per_call(lambda: robot.fkine(Q), 5) / len(Q),
        "ikine (per target)": per_call(lambda: robot.ikine(targets[next(k) % 200]), 400),
        "ikine(T, q0), q0 the solution (0 iterations)": per_call(at_solution, 4000),
    }
    for name, seconds in figures.items():
        print(f"{name}\t{seconds:.6e}")


if __name__ == "__main__":
    main()
