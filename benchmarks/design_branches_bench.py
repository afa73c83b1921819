"""Candidates per CPU-second of the design search's evaluation with and without the
every-solution reach check (acdm.design.branches), in one process, on an example.

    PYTHONPATH=src python benchmarks/design_branches_bench.py \\
        examples/design-inventory.yaml examples/design-task.yaml [N]

Both settings evaluate the same first N candidates (default 2000) in batches of 100
after a warm-up batch; CPU time (``time.process_time``) is reported because the
development machine is shared (wall time varies with its load). Prints the rejection
stages and the feasible count of each setting.
"""

from __future__ import annotations

import collections
import dataclasses
import itertools
import sys
import time

from acdm.design.enumerate import enumerate_candidates
from acdm.design.evaluate import Problem, evaluate_many
from acdm.design.inventory import load_inventory
from acdm.design.task import load_task


def main() -> None:
    inventory, task_file = sys.argv[1], sys.argv[2]
    n = int(sys.argv[3]) if len(sys.argv) > 3 else 2000
    inv = load_inventory(inventory)
    task = load_task(task_file)
    candidates = list(itertools.islice(enumerate_candidates(inv), n))
    for every in (False, True):
        t = dataclasses.replace(task, ik=dataclasses.replace(task.ik, every_solution=every))
        problem = Problem.of(inv, t)
        evaluate_many(problem, candidates[:100])  # warm-up: kernels, caches
        t0 = time.process_time()
        out = []
        for k in range(0, len(candidates), 100):
            out.extend(evaluate_many(problem, candidates[k:k + 100]))
        cpu = time.process_time() - t0
        stages = collections.Counter(e.stage for e in out)
        print(f"every_solution={every}: {len(out)} candidates in {cpu:.2f} s CPU "
              f"({len(out) / cpu:.0f}/s); feasible {stages.pop('ok', 0)}; "
              f"rejections {dict(sorted(stages.items()))}")


if __name__ == "__main__":
    main()
