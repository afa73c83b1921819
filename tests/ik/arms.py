"""Arms with tight joint ranges for the IK protocol (tests/ik/test_protocol_ranges.py).

Geometries after well-known industrial arms (modified D-H, lengths in mm; the numbers
are close to, not exactly, the vendors' data), with the ranges those arms have — or
±π, the tightest range a revolute joint can have without a gap. Each arm is a robot
description (geometry) and an :class:`~acdm.ik.context.IKContext` with its ranges: the
public way to solve over a model with ranges of one's own.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import numpy as np

from acdm.ik.context import IKContext
from acdm.io.robot_file import load_description
from acdm.kinematics.model import KinematicModel
from acdm.robot import Robot

PI = np.pi
DEG = PI / 180


@dataclass(frozen=True)
class Arm:
    """A test arm: its name, model, ranges (``(2, dof)``) and IK context."""

    name: str
    robot: Robot
    qlim: np.ndarray

    @property
    def model(self) -> KinematicModel:
        return self.robot.model

    @property
    def ik(self) -> IKContext:
        return _context(self.name)

    @property
    def dof(self) -> int:
        return self.robot.dof

    @property
    def revolute(self) -> np.ndarray:
        return np.array([lim.kind == "R" for lim in self.robot.limits])


def _robot(name: str, rows: list[tuple[str, float, float, float, float]],
           tool: tuple[float, float, float] = (0.0, 0.0, 0.0)) -> Robot:
    """A robot of modified D-H rows ``(kind, alpha, a, d, theta)`` (kinematics only)."""
    modules = {f"{kind}{i + 1}": {"dh": {"alpha": float(alpha), "a": float(a),
                                          "d": float(d), "theta": float(theta)}}
               for i, (kind, alpha, a, d, theta) in enumerate(rows)}
    expression = " · ".join(modules)
    return Robot(load_description({"name": name, "units": {"length": "mm"},
                                   "expression": expression, "modules": modules,
                                   "tool": {"xyz": list(tool)}}))


def _ranges(*pairs: tuple[float, float]) -> np.ndarray:
    return np.array(pairs, dtype=np.float64).T.copy()


def _deg(*pairs: tuple[float, float]) -> np.ndarray:
    return _ranges(*[(lo * DEG, hi * DEG) for lo, hi in pairs])


def _build() -> dict[str, Arm]:
    h = PI / 2
    full = (-PI, PI)
    arms = [
        # UR5-like: offsets everywhere, no spherical wrist; ±π on every joint
        Arm("ur5-like", _robot("ur5-like", [
            ("R", 0, 0, 89.2, 0), ("R", h, 0, 0, 0), ("R", 0, -425, 0, 0),
            ("R", 0, -392.2, 109.3, 0), ("R", h, 0, 94.75, 0), ("R", -h, 0, 82.5, 0)]),
            _ranges(*[full] * 6)),
        # KUKA KR-like: shoulder offset, elbow offset, the vendor's asymmetric ranges
        Arm("kuka-like", _robot("kuka-like", [
            ("R", 0, 0, 400, 0), ("R", -h, 25, 0, -h), ("R", 0, 455, 0, 0),
            ("R", -h, 35, 420, 0), ("R", h, 0, 0, 0), ("R", -h, 0, 80, 0)]),
            _deg((-170, 170), (-190, 45), (-120, 156), (-185, 185), (-120, 120),
                 (-350, 350))),
        # ABB IRB-like: ±165°/±110° and an asymmetric elbow
        Arm("abb-like", _robot("abb-like", [
            ("R", 0, 0, 290, 0), ("R", -h, 0, 0, -h), ("R", 0, 270, 0, 0),
            ("R", -h, 70, 302, 0), ("R", h, 0, 0, 0), ("R", -h, 0, 72, 0)]),
            _deg((-165, 165), (-110, 110), (-110, 70), (-160, 160), (-120, 120),
                 (-170, 170))),
        # the paper's robot (Table 2) with ±π instead of its ±2π
        Arm("paper-pi", _robot("paper-pi", [
            ("R", 0, 0, 420, 0), ("R", h, 0, 0, h), ("R", PI, 254, 0, h),
            ("R", h, 0, 469, 0), ("R", h, 0, 111, 0), ("R", -h, 0, 251, 0)]),
            _ranges(*[full] * 6)),
        # a 6R with ±170° everywhere (Fanuc-like offsets)
        Arm("fanuc-like", _robot("fanuc-like", [
            ("R", 0, 0, 330, 0), ("R", -h, 50, 0, -h), ("R", 0, 330, 0, 0),
            ("R", -h, 35, 335, 0), ("R", h, 0, 0, 0), ("R", -h, 0, 80, 0)]),
            _deg(*[(-170, 170)] * 6)),
        # a 7R redundant arm (Franka-Panda-like geometry and ranges)
        Arm("panda-like", _robot("panda-like", [
            ("R", 0, 0, 333, 0), ("R", -h, 0, 0, 0), ("R", h, 0, 316, 0),
            ("R", h, 82.5, 0, 0), ("R", -h, -82.5, 384, 0), ("R", h, 0, 0, 0),
            ("R", h, 88, 0, 0)], tool=(0, 0, 107)),
            _ranges((-2.8973, 2.8973), (-1.7628, 1.7628), (-2.8973, 2.8973),
                    (-3.0718, -0.0698), (-2.8973, 2.8973), (-0.0175, 3.7525),
                    (-2.8973, 2.8973))),
        # SCARA: two parallel rotary joints, a vertical stroke, a roll
        Arm("scara", _robot("scara", [
            ("R", 0, 0, 400, 0), ("R", 0, 325, 0, 0), ("D", PI, 275, 0, 0),
            ("R", 0, 0, 0, 0)]),
            _ranges((-132 * DEG, 132 * DEG), (-150 * DEG, 150 * DEG), (0.0, 200.0), full)),
        # a Stanford-like arm: a prismatic joint in the middle of a 6-DOF arm
        Arm("stanford-like", _robot("stanford-like", [
            ("R", 0, 0, 0, 0), ("R", -h, 0, 154, 0), ("D", h, 0, 0, 0),
            ("R", 0, 0, 0, 0), ("R", -h, 0, 0, 0), ("R", h, 0, 0, 0)], tool=(0, 0, 263)),
            _ranges((-170 * DEG, 170 * DEG), (-170 * DEG, 170 * DEG), (200.0, 900.0),
                    (-170 * DEG, 170 * DEG), (-120 * DEG, 120 * DEG), full)),
        # a 2R planar arm, ±π
        Arm("planar-2r", _robot("planar-2r", [("R", 0, 0, 0, 0), ("R", 0, 400, 0, 0)],
                                tool=(300, 0, 0)), _ranges(full, full)),
    ]
    return {a.name: a for a in arms}


@cache
def arms() -> dict[str, Arm]:
    """The arms by name (built once)."""
    return _build()


@cache
def _context(name: str) -> IKContext:
    arm = arms()[name]
    return IKContext(arm.model, arm.qlim)


def joint_samples(arm: Arm, n: int, rng: np.random.Generator, near_end: float,
                  band: float = 0.1) -> tuple[np.ndarray, np.ndarray]:
    """``n`` joint vectors in the ranges and which of them lie near a range end: a
    fraction ``near_end`` has one rotary joint (at random) within ``band`` rad of one of
    its range ends (either end, at random), the others are uniform in the ranges."""
    lo, hi = arm.qlim
    q = rng.uniform(lo, hi, (n, arm.dof))
    near = rng.random(n) < near_end
    rotary = np.flatnonzero(arm.revolute)
    rows = np.flatnonzero(near)
    joint = rotary[rng.integers(0, rotary.size, rows.size)]
    offset = rng.uniform(0, band, rows.size)
    at_upper = rng.random(rows.size) < 0.5
    q[rows, joint] = np.where(at_upper, hi[joint] - offset, lo[joint] + offset)
    return q, near
