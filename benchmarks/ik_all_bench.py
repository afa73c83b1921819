"""Every IK solution of one target (issue 27): acdm's closed forms against ik_geo.

Times, per target (median of 7 rounds over 200 random reachable targets, one process,
one thread): ``ikine_all`` (every solution, checked by forward kinematics, ranges as
geometry), ik_geo's ``get_ik`` on the same axes (every solution, no check), and
acdm's numeric ``ikine`` (one solution). Run: ``python benchmarks/ik_all_bench.py``
(needs ik_geo, a test extra).
"""

from __future__ import annotations

import statistics
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT / "src"), str(ROOT)]

from tests.ik.arms import arms  # noqa: E402
from tests.ik.closed.test_against_ik_geo import ik_geo_robot  # noqa: E402

from acdm.ik.closed.every import ikine_all, prepared_chain  # noqa: E402
from acdm.ik.context import IKContext  # noqa: E402

ROUNDS, TARGETS = 7, 200


def _per_target(run: object, items: list[object]) -> float:
    times = []
    for _ in range(ROUNDS):
        t0 = time.perf_counter()
        for x in items:
            run(x)  # type: ignore[operator]
        times.append((time.perf_counter() - t0) / len(items))
    return statistics.median(times)


def _row(name: str) -> str:
    arm = arms()[name]
    ik = IKContext(arm.model, np.array([[-np.pi] * 6, [np.pi] * 6]))
    s, family, _ = prepared_chain(ik, arm.robot.end_effectors[0])
    geo = ik_geo_robot(s, family)
    rng = np.random.default_rng(0)
    targets = [arm.robot.fkine(rng.uniform(-np.pi, np.pi, 6)) for _ in range(TARGETS)]
    geo_in = [((T[:3, :3] @ s.M[:3, :3].T).T.copy(), T[:3, 3].copy()) for T in targets]
    count = np.mean([ikine_all(ik, T).count_exact for T in targets])
    ours = _per_target(lambda T: ikine_all(ik, T), targets)
    theirs = _per_target(lambda a: geo.get_ik(*a), geo_in)  # type: ignore[misc]
    numeric = _per_target(lambda T: arm.robot.ikine(T), targets[:50])
    return (f"| {name} | {family} | {count:.1f} | {ours * 1e6:.0f} µs | "
            f"{theirs * 1e6:.1f} µs | {ours / theirs:.0f}× | {numeric * 1e6:.0f} µs |")


def main() -> None:
    print("| arm | family | solutions / target | acdm ikine_all | ik_geo get_ik | ratio | "
          "acdm ikine (one, numeric) |")
    print("|---|---|---|---|---|---|---|")
    for name in ("ur5-like", "kuka-like"):
        print(_row(name))


if __name__ == "__main__":
    main()
