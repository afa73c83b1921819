"""Random arms of each IK-Geo family, built from acdm's D-H modules.

Each arm is six modified D-H modules (``dh`` instances) with random twists, lengths
and offsets, with just the zeros that make its family: ``α_i = 0`` makes axes ``i``
and ``i + 1`` parallel, ``a_i = 0`` (with ``α_i ≠ 0``) makes them meet, and a
spherical wrist needs ``a_4 = a_5 = 0`` and ``d_5 = 0``. Rows ``(alpha, a, d, theta)``
of row ``i`` carry ``α_{i−1}, a_{i−1}`` (Craig's convention, as acdm's ``dh``).
"""

from __future__ import annotations

import numpy as np

from acdm.io.robot_file import load_description
from acdm.robot import Robot

#: For each family, which rows (0-based) get ``alpha = 0``, ``a = 0`` and ``d = 0``.
RECIPES: dict[str, tuple[tuple[int, ...], tuple[int, ...], tuple[int, ...]]] = {
    "spherical + two parallel": ((2,), (4, 5), (4,)),
    "spherical + two intersecting": ((), (1, 4, 5), (4,)),
    "spherical": ((), (4, 5), (4,)),
    "three parallel + two intersecting": ((2, 3), (5,), ()),
    "three parallel": ((2, 3), (), ()),
    "two parallel": ((2,), (), ()),
    "two intersecting": ((), (1,), ()),
    "general 6R": ((), (), ()),
}


H = np.pi / 2
#: Puma 560 (Craig's modified D-H, mm) and UR10 (the UR5 layout with UR10's lengths):
#: rows ``(alpha, a, d, theta)``.
CLASSIC_ROWS: dict[str, list[tuple[float, float, float, float]]] = {
    "puma-560": [(0.0, 0.0, 0.0, 0.0), (-H, 0.0, 0.0, 0.0), (0.0, 431.8, 149.09, 0.0),
                 (-H, 20.32, 433.07, 0.0), (H, 0.0, 0.0, 0.0), (-H, 0.0, 0.0, 0.0)],
    "ur10": [(0.0, 0.0, 127.3, 0.0), (H, 0.0, 0.0, 0.0), (0.0, -612.0, 0.0, 0.0),
             (0.0, -572.3, 163.941, 0.0), (H, 0.0, 115.7, 0.0), (-H, 0.0, 92.2, 0.0)],
}


def random_rows(family: str, rng: np.random.Generator) -> list[tuple[float, float, float, float]]:
    """Six D-H rows ``(alpha, a, d, theta)`` (mm, rad) of an arm of ``family``."""
    zero_alpha, zero_a, zero_d = RECIPES[family]
    rows = []
    for i in range(6):
        # twists kept away from 0 and ±π, so that only the recipe makes axes parallel
        alpha = 0.0 if i in zero_alpha or i == 0 else float(
            rng.choice([-1, 1]) * rng.uniform(0.3, np.pi - 0.3))
        a = 0.0 if i in zero_a or i == 0 else float(rng.uniform(50, 400))
        d = 0.0 if i in zero_d else float(rng.uniform(-200, 200))
        rows.append((alpha, a, d, float(rng.uniform(-np.pi, np.pi))))
    return rows


def dh_robot(name: str, rows: list[tuple[float, float, float, float]],
             tool: tuple[float, float, float] = (0.0, 0.0, 100.0)) -> Robot:
    """A robot of D-H modules (kinematics only, ±π ranges by default)."""
    modules = {f"R{i + 1}": {"dh": {"alpha": alpha, "a": a, "d": d, "theta": theta}}
               for i, (alpha, a, d, theta) in enumerate(rows)}
    return Robot(load_description({"name": name, "units": {"length": "mm"},
                                   "expression": " · ".join(modules), "modules": modules,
                                   "tool": {"xyz": list(tool)}}))


def random_arm(family: str, seed: int) -> Robot:
    """A random arm of ``family``."""
    return dh_robot(f"{family} {seed}", random_rows(family, np.random.default_rng(seed)))
