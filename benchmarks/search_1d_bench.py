"""The 1D searches (two parallel, two intersecting) compiled against the numpy
reference: the search kernel's time per target, ``ikine_all``'s compiled and numpy
(docs/ik.md, "The searches compiled").

    PYTHONPATH=src:. python benchmarks/search_1d_bench.py
"""

from __future__ import annotations

import os
import time
from typing import Any

import numpy as np
from tests.ik.closed.families import random_arm

import acdm
from acdm.ik.closed import search_compiled, search_families
from acdm.ik.closed.every import ikine_all, prepared_chain
from acdm.ik.context import IKContext
from acdm.kinematics.kernels import backend

PI = np.pi


def main(targets: int = 20) -> None:
    backend.select("numba")
    robots: list[tuple[str, Any]] = [("paper robot", acdm.load("examples/paper-6dof.yaml"))]
    robots += [(f"random {f}", random_arm(f, 0)) for f in ("two parallel", "two intersecting")]
    real = search_compiled.compiled_1d
    for name, robot in robots:
        ik = IKContext(robot.model, np.array([[-PI] * 6, [PI] * 6]))
        prepared_chain(ik, robot.end_effectors[0])
        rng = np.random.default_rng(0)
        Ts = [robot.fkine(rng.uniform(-PI, PI, 6)) for _ in range(targets)]
        ikine_all(ik, Ts[0])  # loads (or compiles) the kernels
        kernel: list[float] = []

        def timed(*a: Any, kernel: list[float] = kernel) -> Any:
            t = time.perf_counter()
            found = real(*a)
            kernel.append(time.perf_counter() - t)
            return found

        search_families.compiled_1d = timed  # type: ignore[assignment]
        total = []
        try:
            for T in Ts:
                t = time.perf_counter()
                ikine_all(ik, T)
                total.append(time.perf_counter() - t)
        finally:
            search_families.compiled_1d = real  # type: ignore[assignment]
        backend.select("numpy")
        slow = []
        for T in Ts[:3]:
            t = time.perf_counter()
            ikine_all(ik, T)
            slow.append(time.perf_counter() - t)
        backend.select("numba")
        print(f"{name}: search kernel median {1e3 * np.median(kernel):.2f} ms (least "
              f"{1e3 * min(kernel):.2f}), ikine_all compiled median "
              f"{1e3 * np.median(total):.2f} ms, numpy median {1e3 * np.median(slow):.0f} ms "
              f"(load {os.getloadavg()[0]:.1f})")


if __name__ == "__main__":
    main()
