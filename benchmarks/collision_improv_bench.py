"""Self-collision checks of the IMPROV arm (examples/improv-6dof.yaml: 12 shapes,
spheres, cylinders and three meshes, 44 pairs) against Timor and pinocchio + coal.

Usage: ``PYTHONPATH=src python benchmarks/collision_improv_bench.py [--singles N]
[--batch N] [--timor PYTHON]``; prints a Markdown table (benchmarks/RESULTS.md,
"Collision checks").

- **acdm**: ``robot.in_collision(q)`` one call at a time (the mean over ``--singles``
  random q), and one call on an ``(N, 6)`` batch (all cores; time per configuration).
- **pinocchio + coal**: ``computeCollisions`` (stop at the first collision) on the URDF
  acdm exports, with acdm's pairs and requests (``acdm.collision.geometry.coal_request``:
  a pair with a mesh with contacts, primitives with the 1 µm tolerance).
- **Timor** 1.1.1: ``robot.has_self_collision(q)`` in Timor's own environment
  (``benchmarks/timor_collisions.py`` as a subprocess; skipped when ``--timor`` does
  not run), the same q.

Before the timing, the answers are compared configuration for configuration (acdm vs
pinocchio on the single-call q, acdm vs Timor likewise); disagreements are reported.
Each time is the best of three passes (a shared machine: see the load in the output).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(Path(__file__).resolve().parent))


def _best(run: object, repeats: int = 3) -> float:
    return min(run() for _ in range(repeats))  # type: ignore[operator]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--singles", type=int, default=1000)
    parser.add_argument("--batch", type=int, default=20_000)
    parser.add_argument("--timor", default=str(Path.home() / ".cache/timor-venv/bin/python"))
    args = parser.parse_args()

    import acdm
    from acdm.collision.geometry import CONTACT_TOLERANCE_M
    from acdm.robot import Robot

    robot = acdm.load(ROOT / "examples" / "improv-6dof.yaml")
    assert isinstance(robot, Robot)
    cm = robot.collision_model()
    rng = np.random.default_rng(11)
    lo, hi = robot.qlim
    Q1 = rng.uniform(lo, hi, (args.singles, robot.dof))
    QN = rng.uniform(lo, hi, (args.batch, robot.dof))
    ours = robot.in_collision(Q1)
    robot.in_collision(QN[:100])

    def single() -> float:
        check = robot.in_collision
        t0 = time.perf_counter()
        for q in Q1:
            check(q)
        return (time.perf_counter() - t0) / Q1.shape[0]

    def batch() -> float:
        t0 = time.perf_counter()
        robot.in_collision(QN)
        return (time.perf_counter() - t0) / QN.shape[0]

    rows = [("acdm `in_collision(q)`, single call", _best(single)),
            (f"acdm `in_collision(Q)`, batch of {args.batch:,} ({os.cpu_count()} cores)",
             _best(batch))]
    notes = [f"{cm.pairs.shape[0]} pairs; {ours.mean():.1%} of the random q in collision"]

    import pinocchio as pin
    from collision_bench import pinocchio_collisions

    folder = Path(tempfile.mkdtemp(prefix="acdm-improv-bench-"))
    model, geom, index, _ = pinocchio_collisions(robot, folder)
    data, gdata = model.createData(), pin.GeometryData(geom)
    for k, request in enumerate(gdata.collisionRequests):
        pair = geom.collisionPairs[k]
        if any(isinstance(geom.geometryObjects[g].geometry, pin.hppfcl.BVHModelBase)
               for g in (pair.first, pair.second)):
            request.enable_contact = True
        else:
            request.security_margin = -CONTACT_TOLERANCE_M
    qp = np.zeros((Q1.shape[0], model.nq))
    qp[:, index] = Q1
    theirs = np.array([pin.computeCollisions(model, data, geom, gdata, q, True) for q in qp])
    notes.append(f"pinocchio disagrees on {int((theirs != ours).sum())} of {Q1.shape[0]} q")

    def pin_single() -> float:
        t0 = time.perf_counter()
        for q in qp:
            pin.computeCollisions(model, data, geom, gdata, q, True)
        return (time.perf_counter() - t0) / qp.shape[0]

    rows.append(("pinocchio 4 + coal 3 `computeCollisions` (stop at first), single call",
                 _best(pin_single)))

    path = folder / "Q.npy"
    np.save(path, Q1)
    try:
        out = subprocess.run([args.timor, str(ROOT / "benchmarks" / "timor_collisions.py"),
                              str(path)], capture_output=True, text=True, check=True,
                             timeout=1800)
        timor = json.loads(out.stdout.strip().splitlines()[-1])
        answers = np.array(timor["answers"])
        rows.append(("Timor 1.1.1 `has_self_collision(q)`, single call", timor["per_call_s"]))
        notes.append(f"Timor checks {timor['pairs']} pairs, disagrees on "
                     f"{int((answers != ours).sum())} of {Q1.shape[0]} q")
    except (OSError, subprocess.SubprocessError, ValueError) as exc:
        notes.append(f"Timor not run ({type(exc).__name__})")

    print(f"IMPROV arm self-collision, load average {os.getloadavg()[0]:.1f} "
          f"on {os.cpu_count()} cores; " + "; ".join(notes))
    print()
    print("| check | time per configuration |")
    print("|---|---|")
    for what, seconds in rows:
        print(f"| {what} | {seconds * 1e6:.3g} µs |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
