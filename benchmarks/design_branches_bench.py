"""Candidates per CPU-second of the design search's evaluation with and without the
every-solution reach check (acdm.design.branches), in one process, on an example.

    PYTHONPATH=src python benchmarks/design_branches_bench.py \\
        examples/design-inventory.yaml examples/design-task.yaml [N]

Both settings evaluate the same first N candidates (default 2000) in batches of 100
after a warm-up batch, alternately, REPEAT times (default 3); the median CPU time
(``time.process_time``) is reported because the development machine is shared (wall
time varies with its load). Prints the rejection stages and the feasible count of each
setting.
"""

from __future__ import annotations

import collections
import dataclasses
import itertools
import statistics
import sys
import time

from acdm.design.enumerate import enumerate_candidates
from acdm.design.evaluate import Problem, evaluate_many
from acdm.design.inventory import load_inventory
from acdm.design.task import load_task


def main() -> None:
    inventory, task_file = sys.argv[1], sys.argv[2]
    n = int(sys.argv[3]) if len(sys.argv) > 3 else 2000
    repeat = int(sys.argv[4]) if len(sys.argv) > 4 else 3
    inv = load_inventory(inventory)
    task = load_task(task_file)
    candidates = list(itertools.islice(enumerate_candidates(inv), n))
    times: dict[bool, list[float]] = {False: [], True: []}
    outcome: dict[bool, str] = {}
    for _ in range(repeat):
        for every in (False, True):
            t = dataclasses.replace(task, ik=dataclasses.replace(task.ik,
                                                                 every_solution=every))
            problem = Problem.of(inv, t)
            evaluate_many(problem, candidates[:100])  # warm-up: kernels, caches
            t0 = time.process_time()
            out = []
            for k in range(0, len(candidates), 100):
                out.extend(evaluate_many(problem, candidates[k:k + 100]))
            times[every].append(time.process_time() - t0)
            stages = collections.Counter(e.stage for e in out)
            outcome[every] = (f"feasible {stages.pop('ok', 0)}; rejections "
                              f"{dict(sorted(stages.items()))}")
    for every in (False, True):
        cpu = statistics.median(times[every])
        print(f"every_solution={every}: {len(candidates)} candidates, median {cpu:.2f} s "
              f"CPU ({len(candidates) / cpu:.0f}/s; runs {[round(x, 2) for x in times[every]]}"
              f"); {outcome[every]}")

if __name__ == "__main__":
    main()
