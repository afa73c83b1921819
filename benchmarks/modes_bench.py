"""CPU time of ``fkine(q, modes="all")`` on every closed-chain example (issue #30, point 7).

    PYTHONPATH=src python benchmarks/modes_bench.py [--repeat 3]

For each example with declared actuators: the actuated values of its reference assembly,
one warm-up call (numba's kernels loaded, the reference assembly solved), then the best of
``--repeat`` calls in CPU seconds of this process (``time.process_time``), the number of
valid and rejected modes and how they were sought (``fk.search``).
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import acdm
from acdm.errors import AcdmError

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    print(f"{'example':28s} {'CPU s':>7s} {'modes':>5s} {'rejected':>8s}  search")
    for path in sorted(EXAMPLES.glob("*.yaml")):
        try:
            robot = acdm.load(path)
        except AcdmError:
            continue
        mech = getattr(robot, "mechanism", None)
        if mech is None or not mech.model.has_actuation:
            continue
        q = mech.reference.q[list(mech.model.actuated_joints)]
        robot.fkine(q, modes="all")
        best = float("inf")
        for _ in range(args.repeat):
            t = time.process_time()
            fk = robot.fkine(q, modes="all")
            best = min(best, time.process_time() - t)
        print(f"{path.stem:28s} {best:7.3f} {len(fk.modes):5d} {len(fk.rejected):8d}  "
              f"{fk.search}")


if __name__ == "__main__":
    main()
