"""Timor's self-collision check on the IMPROV arm, timed (run in Timor's own
environment: ``~/.cache/timor-venv/bin/python benchmarks/timor_collisions.py Q.npy``;
``benchmarks/collision_improv_bench.py`` starts it as a subprocess).

Builds ``examples/improv-6dof.yaml``'s chain of IMPROV modules in Timor
(``ModuleAssembly.from_serial_modules``, the database's ``rigid_via_joint`` rule),
checks every configuration of the ``(N, 6)`` array in ``Q.npy`` with
``robot.has_self_collision(q)`` and prints JSON: the answers, the mean time per call
(s) over the whole array, and the best of three passes.
"""

from __future__ import annotations

import json
import logging
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
#: The shipped module sets in the source tree (not through the examples/modules link,
#: which a checkout without symbolic links lacks; Timor's venv cannot import acdm).
SETS = ROOT / "src" / "acdm" / "catalog" / "sets"
CHAIN = ["1", "21", "4", "22", "5", "23", "101"]


def main(path: str) -> int:
    logging.disable(logging.WARNING)
    from timor.Module import ModuleAssembly, ModulesDB

    db = ModulesDB.from_json_file(SETS / "improv" / "modules.json")
    robot = ModuleAssembly.from_serial_modules(db, CHAIN).robot
    Q = np.load(path)
    answers = [bool(robot.has_self_collision(q)) for q in Q]
    times = []
    for _ in range(3):
        t0 = time.perf_counter()
        for q in Q:
            robot.has_self_collision(q)
        times.append((time.perf_counter() - t0) / Q.shape[0])
    print(json.dumps({"answers": answers, "per_call_s": min(times),
                      "pairs": len(robot.collision_pairs)}))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
