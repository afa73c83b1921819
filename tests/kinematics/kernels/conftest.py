"""Shared fixtures: the example robots that have a kinematic model, and both kernel sets."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest

from acdm import load
from acdm.kinematics.kernels import backend
from acdm.robot import Robot

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"


def example_robots() -> list[tuple[str, Robot]]:
    """Every example robot file that describes a serial robot or a tree (closed chains
    and catalog-only files are skipped)."""
    out = []
    for path in sorted(EXAMPLES.glob("*.yaml")):
        text = path.read_text(encoding="utf-8")
        if "expression:" not in text:
            continue
        robot = load(path)
        if isinstance(robot, Robot):
            out.append((path.stem, robot))
    return out


ROBOTS = example_robots()


def random_q(robot: Robot, n: int, seed: int = 0) -> np.ndarray:
    """``(n, dof)`` joint values: R joints in ±2π, D joints in ±500 length units."""
    rng = np.random.default_rng(seed)
    kinds = np.zeros(robot.dof, dtype=bool)
    for b in range(len(robot.end_effectors)):
        chain = robot.model.chain(b)
        for j, kind in zip(robot.model.joints(b), chain.kinds, strict=True):
            kinds[j] = kind == "D"
    q = rng.uniform(-2 * np.pi, 2 * np.pi, (n, robot.dof))
    q[:, kinds] = rng.uniform(-500, 500, (n, int(kinds.sum())))
    return q


def assert_close(actual: np.ndarray, expected: np.ndarray) -> None:
    """Equal to 1e-12 relative to the size of the expected array (lengths of ~1000 mm
    and unit rotations are compared at the scale of the largest entry)."""
    scale = max(1.0, float(np.abs(expected).max(initial=0.0)))
    np.testing.assert_allclose(actual, expected, rtol=1e-12, atol=1e-12 * scale)


@pytest.fixture(params=["numba", "numpy"])
def kernels(request: pytest.FixtureRequest) -> Iterator[backend.Kernels]:
    """Each kernel set in turn (the numpy one is the fallback without numba)."""
    if request.param == "numba" and not backend.numba_available():
        pytest.skip("numba is not installed")
    chosen = backend.select(request.param)
    try:
        yield chosen
    finally:
        backend.select("auto")
