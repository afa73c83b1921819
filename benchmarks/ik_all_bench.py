"""Every IK solution of one target (issue 27): acdm's closed forms against ik_geo.

Per target, in one process and the same run (the best of 11 rounds over 200 random
reachable targets; each round times acdm and ik_geo back to back, and the best round
of each is the figure least disturbed by the other work of a shared machine; the
median is printed too). Times are CPU time of this process (``time.process_time``):
on a shared machine the wall clock counts the time other processes had the core,
which inflated every figure 2–4× at load 7 (ik_geo's as much as acdm's); the batch's
figure is the CPU time of all its threads per target:

- ``ikine_all``: every solution, compiled (numba), checked by forward kinematics,
  ranges as geometry, sorted by distance to ``q0`` (here: zeros), repeats merged;
- ``ClosedSolver.solve_into`` (:func:`acdm.ik.closed.every.closed_solver`): the angle
  sets alone, into a preallocated array — ik_geo's job (no ranges, no check, no order);
- ``ikine_all`` on the numpy path (the reference; what the one-shot CLI commands run);
- ``ikine_all_batch``: the 200 targets in one call, compiled, on every core
  (per target);
- ik_geo 1.0.3's ``get_ik`` on the same axes (every solution, no check; the rotation
  and position passed as lists, its fastest input);
- acdm's ``ikine`` (one solution: the closed form first for these families) and the
  numeric solver alone (``ikine`` on a chain without a closed form takes that path).

Rows: the three classic arms of tests/ik/arms.py, then one random arm of each other
closed-form family (tests/ik/closed/families.py, seed 0; ``spherical`` and ``three
parallel`` are the quartic families of subproblems 5 and 6).

Run: ``python benchmarks/ik_all_bench.py`` (needs ik_geo, a test extra).
"""

from __future__ import annotations

import statistics
import sys
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT / "src"), str(ROOT)]

from tests.ik.arms import arms  # noqa: E402
from tests.ik.closed.families import random_arm  # noqa: E402
from tests.ik.closed.test_against_ik_geo import ik_geo_robot  # noqa: E402

from acdm.ik.closed.every import (  # noqa: E402
    closed_solver,
    ikine_all,
    ikine_all_batch,
    prepared_chain,
)
from acdm.ik.context import IKContext  # noqa: E402
from acdm.ik.single import ikine_plain  # noqa: E402
from acdm.kinematics.kernels import backend  # noqa: E402

ROUNDS, TARGETS = 11, 200


#: The random arms of the other families (tests/ik/closed/families.py, seed 0).
FAMILIES = ("spherical + two intersecting", "spherical", "three parallel")
_clock = time.process_time


def _round(run: Callable[[Any], object], items: Sequence[Any]) -> float:
    t0 = _clock()
    for x in items:
        run(x)
    return (_clock() - t0) / len(items)


def _row(name: str, robot: Any) -> str:
    ik = IKContext(robot.model, np.array([[-np.pi] * 6, [np.pi] * 6]))
    s, family, _ = prepared_chain(ik, robot.end_effectors[0])
    geo = ik_geo_robot(s, family)
    rng = np.random.default_rng(0)
    targets = [robot.fkine(rng.uniform(-np.pi, np.pi, 6)) for _ in range(TARGETS)]
    stack = np.array(targets)
    geo_in = [((T[:3, :3] @ s.M[:3, :3].T).T.tolist(), T[:3, 3].tolist()) for T in targets]
    backend.select("numba")
    count = np.mean([ikine_all(ik, T).count_exact for T in targets])
    ikine_batch = ikine_all_batch(ik, stack)  # warm
    assert len(ikine_batch) == TARGETS
    solver = closed_solver(ik)
    assert solver is not None
    out = solver.buffer()
    into = solver.solve_into
    rows: dict[str, list[float]] = {k: [] for k in ("ours", "geo", "into", "batch", "one",
                                                    "num")}
    for _ in range(ROUNDS):
        rows["ours"].append(_round(lambda T: ikine_all(ik, T), targets))
        rows["geo"].append(_round(lambda a: geo.get_ik(*a), geo_in))
        rows["into"].append(_round(lambda T: into(T, out), targets))
        t0 = _clock()
        ikine_all_batch(ik, stack)
        rows["batch"].append((_clock() - t0) / TARGETS)
        rows["one"].append(_round(lambda T: robot.ikine(T), targets))
        rows["num"].append(_round(lambda T: ikine_plain(robot.ik_context, T, None, 1e-6, 100,
                                                        100, 0, "lm", None), targets))
    med = {k: min(v) for k, v in rows.items()}
    mid = {k: statistics.median(v) * 1e6 for k, v in rows.items()}
    backend.select("numpy")
    numpy_path = min(_round(lambda T: ikine_all(ik, T), targets[:40]) for _ in range(3))
    backend.select("numba")
    us = {k: v * 1e6 for k, v in med.items()}
    return (f"| {name} | {family} | {count:.1f} | {us['ours']:.1f} µs | {us['geo']:.1f} µs | "
            f"{med['ours'] / med['geo']:.2f}× | {us['into']:.2f} µs "
            f"({med['into'] / med['geo']:.2f}×) | {us['batch']:.1f} µs "
            f"({med['batch'] / med['geo']:.2f}×) | {numpy_path * 1e6:.0f} µs | "
            f"{us['one']:.1f} µs | {us['num']:.1f} µs | {mid['ours']:.1f} / {mid['into']:.2f} / "
            f"{mid['geo']:.1f} µs |")


def main() -> None:
    print("| arm | family | solutions / target | acdm ikine_all (compiled) | ik_geo get_ik | "
          "ratio | acdm solve_into (angle sets only, preallocated) | "
          "acdm ikine_all_batch, per target | acdm ikine_all (numpy path) | "
          "acdm ikine (one; closed form first) | acdm numeric solve (one) | "
          "medians: ikine_all / solve_into / ik_geo |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for name in ("ur5-like", "kuka-like", "abb-like"):
        print(_row(name, arms()[name].robot), flush=True)
    for family in FAMILIES:
        print(_row(f"random {family}", random_arm(family, 0)), flush=True)


if __name__ == "__main__":
    main()
