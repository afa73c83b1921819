"""Robots and random motions shared by the dynamics tests."""

from __future__ import annotations

from functools import cache
from pathlib import Path

import numpy as np

import acdm
from acdm.robot import Robot

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
SERIAL = ("paper-6dof", "arm-6dof", "redundant-7dof", "spherical-wrist-6dof", "scara-4dof",
          "cylindrical-5dof")


@cache
def example(name: str) -> Robot:
    """An example robot (cached)."""
    return acdm.load(EXAMPLES / f"{name}.yaml")


def random_motion(robot: Robot, seed: int, count: int) -> tuple[np.ndarray, ...]:
    """Random ``(q, q̇, q̈)`` of shape ``(count, dof)``: R joints in ±π (rates ±3 rad/s,
    accelerations ±10 rad/s²), D joints inside their stroke (±300 mm/s, ±1000 mm/s²)."""
    rng = np.random.default_rng(seed)
    n = robot.dof
    q = rng.uniform(-np.pi, np.pi, (count, n))
    qd = rng.uniform(-3, 3, (count, n))
    qdd = rng.uniform(-10, 10, (count, n))
    for j, lim in enumerate(robot.limits):
        if lim.kind == "D":
            q[:, j] = rng.uniform(lim.lower, lim.upper, count)
            qd[:, j] *= 100
            qdd[:, j] *= 100
    return q, qd, qdd


def horizontal_arm(payload_tool_x: float = 300.0) -> Robot:
    """Two rotary joints with horizontal parallel axes (explicit D-H, the base turned
    90° about x so that joint z points along base −y), link lengths 400 and 300 mm
    (the tool at the end of the second link). Type 1 then Type 2 for the masses."""
    return acdm.load({
        "name": "horizontal-arm", "units": {"length": "mm"}, "expression": "R1 · R2",
        "base": {"rpy": ["pi/2", 0, 0]}, "tool": {"xyz": [payload_tool_x, 0, 0]},
        "modules": {"R1": {"type": "Type1", "dh": {"alpha": 0, "a": 0, "d": 0, "theta": 0}},
                    "R2": {"type": "Type2", "dh": {"alpha": 0, "a": 400, "d": 0, "theta": 0}}}})


def assert_relative(ours: np.ndarray, ref: np.ndarray, rtol: float = 1e-9) -> None:
    """``max |ours − ref| ≤ rtol · max(1, max |ref|)``, sample by sample."""
    ours, ref = np.atleast_2d(ours), np.atleast_2d(ref)
    scale = np.maximum(1.0, np.abs(ref).max(axis=-1))
    err = np.abs(ours - ref).max(axis=-1) / scale
    assert err.max() <= rtol, err.max()
