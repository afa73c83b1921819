"""Example robots and independent closed forms for the closed-chain tests.

The closed forms below use only numpy and the geometry written in the example files
(read with plain ``yaml.safe_load``), never acdm's model, so that they check it.
"""

from __future__ import annotations

import math
from functools import cache
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from acdm.io.robot_file import load_description
from acdm.robots.closed import ParallelRobot

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "examples"
CLOSED_EXAMPLES = ("five-bar", "planar-3rpr", "stewart-6ups", "delta", "hybrid-3rpr-arm",
                   "delta-parallelograms", "stacked-3rpr", "arm-parallel-wrist")


@cache
def robot(name: str) -> ParallelRobot:
    """An example robot (cached: its reference assembly is computed once)."""
    return ParallelRobot(load_description(EXAMPLES / f"{name}.yaml"))


def make(data: dict[str, Any]) -> ParallelRobot:
    return ParallelRobot(load_description(data))


def raw(name: str) -> dict[str, Any]:
    """The example file as plain data."""
    out: dict[str, Any] = yaml.safe_load((EXAMPLES / f"{name}.yaml").read_text("utf-8"))
    return out


def rotz(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def rpy_matrix(r: float, p: float, y: float) -> np.ndarray:
    cr, sr, cp, sp = math.cos(r), math.sin(r), math.cos(p), math.sin(p)
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    return rotz(y) @ ry @ rx


def pose(R: np.ndarray, p: np.ndarray | list[float]) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3] = R
    T[:3, 3] = p
    return T


def anchors(name: str) -> tuple[np.ndarray, np.ndarray]:
    """Base and platform joint centres ``(k, 3)`` of each leg, from the file."""
    data = raw(name)
    legs = sorted(data["branches"], key=lambda n: int(n[1:]))
    a = np.array([[float(v) for v in data["branches"][n]["base"]["xyz"]] for n in legs])
    b = np.array([[float(v) for v in data["branches"][n]["platform"]["xyz"]] for n in legs])
    return a, b


def leg_lengths(name: str, T: np.ndarray) -> np.ndarray:
    """``|p + R b_i − a_i|`` for the platform pose ``T``."""
    a, b = anchors(name)
    return np.linalg.norm(T[:3, 3] + b @ T[:3, :3].T - a, axis=1)


def circle_intersections(c1: np.ndarray, r1: float, c2: np.ndarray, r2: float
                         ) -> list[np.ndarray]:
    """The (0, 1 or 2) intersections of two circles in the plane."""
    d = float(np.linalg.norm(c2 - c1))
    if d > r1 + r2 or d < abs(r1 - r2) or d == 0.0:
        return []
    a = (r1**2 - r2**2 + d**2) / (2 * d)
    h = math.sqrt(max(r1**2 - a**2, 0.0))
    mid = c1 + a * (c2 - c1) / d
    n = np.array([-(c2 - c1)[1], (c2 - c1)[0]]) / d
    return [mid + h * n, mid - h * n]


FIVE_BAR = {"A1": np.array([0.0, 0.0]), "A2": np.array([200.0, 0.0]), "crank": 150.0,
            "distal": 200.0}


def five_bar_points(theta1: float, theta2: float) -> list[np.ndarray]:
    """Coupler point(s) of the five-bar example for crank angles (rad)."""
    g = FIVE_BAR
    b1 = g["A1"] + g["crank"] * np.array([math.cos(theta1), math.sin(theta1)])
    b2 = g["A2"] + g["crank"] * np.array([math.cos(theta2), math.sin(theta2)])
    return circle_intersections(b1, g["distal"], b2, g["distal"])


DELTA = {"upper": 250.0, "lower": 600.0}


DELTA_ARMS = {"delta": ("R1", "R8", "R15"), "delta-parallelograms": ("R1", "R12", "R23")}


def _delta_legs(example: str = "delta") -> list[tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """Per arm: actuated-axis point a_i, platform joint offset b_i, radial direction e_i
    (the anchor's x axis, from its yaw), as written in the example file."""
    data = raw(example)
    out = []
    for name in DELTA_ARMS[example]:
        leg = data["branches"][name]
        yaw = str(leg["base"]["rpy"][2]).replace("deg", "").strip()
        phi = math.radians(float(yaw))
        e = np.array([math.cos(phi), math.sin(phi), 0.0])
        a = np.array([float(v) for v in leg["base"]["xyz"]])
        b = np.array([float(v) for v in leg["platform"]["xyz"]])
        out.append((a, b, e))
    return out


def _elbow(a: np.ndarray, e: np.ndarray, theta: float) -> np.ndarray:
    return a + DELTA["upper"] * (math.cos(theta) * e - math.sin(theta) * np.array([0, 0, 1.0]))


def delta_ik(p: np.ndarray, example: str = "delta") -> list[tuple[float, float]]:
    """Both actuated-angle roots of each arm for platform position ``p`` (classic form):
    with ``w = p + b_i − a_i``, ``|w − L_a (cos θ e_i − sin θ z)|² = L_b²`` is
    ``E cos θ + F sin θ + G = 0``, solved by the tangent half-angle."""
    la, lb = DELTA["upper"], DELTA["lower"]
    out = []
    for a, b, e in _delta_legs(example):
        w = p + b - a
        E, F = -2 * la * float(w @ e), 2 * la * float(w[2])
        G = float(w @ w) + la**2 - lb**2
        root = math.sqrt(E**2 + F**2 - G**2)
        out.append((2 * math.atan2(-F + root, G - E), 2 * math.atan2(-F - root, G - E)))
    return out


def delta_fk(theta: np.ndarray, example: str = "delta") -> list[np.ndarray]:
    """Platform positions: trilateration of the spheres of radius L_b about
    ``elbow_i − b_i``, lower solution first."""
    centres = [_elbow(a, e, th) - b
               for (a, b, e), th in zip(_delta_legs(example), theta, strict=True)]
    p1, p2, p3 = centres
    d = float(np.linalg.norm(p2 - p1))
    ex = (p2 - p1) / d
    i = float(ex @ (p3 - p1))
    ey = p3 - p1 - i * ex
    ey /= np.linalg.norm(ey)
    ez = np.cross(ex, ey)
    j = float(ey @ (p3 - p1))
    x = d / 2
    y = (i**2 + j**2 - 2 * i * x) / (2 * j)
    z = math.sqrt(DELTA["lower"] ** 2 - x**2 - y**2)
    sols = [p1 + x * ex + y * ey + s * z * ez for s in (1.0, -1.0)]
    return sorted(sols, key=lambda q: float(q[2]))
