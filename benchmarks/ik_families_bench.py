"""Every IK solution of one target, per IK-Geo family (issue 27, point 2): acdm's
closed forms of the quartic families and its 1D/2D searches against ik_geo 1.0.3.

For each family a random arm of tests/ik/closed/families.py (seed 0) and the paper's
robot (±π); per target: the median ``time.perf_counter`` time of ``ikine_all`` (every
solution, checked by forward kinematics) and of ik_geo's ``get_ik`` on the same axes,
and the mean number of exact solutions of each (ik_geo's counted when its pose is
within 1e-9 of the reach). The quartic families run compiled (numba, the default
backend) and on the numpy path (the reference); the searches are plain Python. Run:
``python benchmarks/ik_families_bench.py [quartic]`` (needs ik_geo, a test extra;
``quartic``: the two quartic families' rows only).
"""

from __future__ import annotations

import statistics
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT / "src"), str(ROOT)]

from tests.ik.arms import arms  # noqa: E402
from tests.ik.closed.families import random_arm  # noqa: E402
from tests.ik.closed.test_against_ik_geo import ik_geo_robot  # noqa: E402
from tests.ik.closed.test_search_families import geo_robot  # noqa: E402

from acdm.ik.closed.every import ikine_all, prepared_chain  # noqa: E402
from acdm.ik.closed.search_families import search_kind  # noqa: E402
from acdm.ik.context import IKContext  # noqa: E402
from acdm.kinematics.kernels import backend  # noqa: E402
from acdm.robot import Robot  # noqa: E402

#: (row name, robot, targets timed)
CASES: list[tuple[str, Any, int]] = [
    ("spherical", lambda: random_arm("spherical", 0), 20),
    ("three parallel", lambda: random_arm("three parallel", 0), 20),
    ("two parallel", lambda: random_arm("two parallel", 0), 5),
    ("two intersecting", lambda: random_arm("two intersecting", 0), 5),
    ("paper robot (two parallel)", lambda: arms()["paper-pi"].robot, 5),
    ("general 6R", lambda: random_arm("general 6R", 0), 2),
]


def _median(run: Any, items: list[Any], rounds: int) -> float:
    times = []
    for _ in range(rounds):
        t0 = time.perf_counter()
        for x in items:
            run(x)
        times.append((time.perf_counter() - t0) / len(items))
    return statistics.median(times)


def _row(name: str, robot: Robot, count: int) -> str:
    ik = IKContext(robot.model, np.array([[-np.pi] * 6, [np.pi] * 6]))
    s, family, _ = prepared_chain(ik, robot.end_effectors[0])
    back, signs = False, np.ones(6)
    if family in ("spherical", "three parallel"):
        geo, c = ik_geo_robot(s, family), s
    else:
        kind, back = search_kind(s)
        c = s.reversed() if back else s
        geo, signs = geo_robot(c, kind)
    rng = np.random.default_rng(0)
    targets = [robot.fkine(rng.uniform(-np.pi, np.pi, 6)) for _ in range(count)]
    frames = [np.linalg.inv(T) if back else T for T in targets]
    geo_in = [((F[:3, :3] @ c.M[:3, :3].T).T.copy(), F[:3, 3].copy()) for F in frames]
    compiled = "—"
    if family in ("spherical", "three parallel"):
        backend.select("numba")
        ikine_all(ik, targets[0])  # loads the kernels
        fast = _median(lambda T: ikine_all(ik, T), targets * 10, 7)
        ratio = fast / _median(lambda a: geo.get_ik(*a), geo_in, 50)
        compiled = f"{fast * 1e6:.1f} µs ({ratio:.1f}× ik_geo)"
        backend.select("numpy")
    ours = _median(lambda T: ikine_all(ik, T), targets, 3 if count < 10 else 5)
    backend.select("numba")
    theirs = _median(lambda a: geo.get_ik(*a), geo_in, 50)
    n_ours = np.mean([ikine_all(ik, T).count_exact for T in targets])
    reach = ik.branch().length_scale

    def exact(T: np.ndarray, q: list[float]) -> bool:
        x = signs * np.array(q)
        x = -x[::-1] if back else x
        F = robot.fkine(x)
        return bool(np.linalg.norm(F[:3, 3] - T[:3, 3]) <= 1e-9 * reach
                    and np.abs(F[:3, :3] - T[:3, :3]).max() <= 1e-9)

    n_geo = np.mean([sum(exact(T, q) for q, _ in geo.get_ik(*a))
                     for T, a in zip(targets, geo_in, strict=True)])
    return (f"| {name} | {family} | {n_ours:.1f} | {compiled} | {ours * 1e3:.1f} ms | "
            f"{n_geo:.1f} | {theirs * 1e6:.1f} µs |")


def main() -> None:
    print("| arm | family | acdm exact / target | acdm ikine_all compiled | acdm ikine_all "
          "numpy path / plain Python | ik_geo exact / target | ik_geo get_ik |")
    print("|---|---|---|---|---|---|---|")
    quartic = sys.argv[1:] == ["quartic"]
    for name, make, count in CASES[:2] if quartic else CASES:
        print(_row(name, make(), count), flush=True)


if __name__ == "__main__":
    main()
