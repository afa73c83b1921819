"""Kinova's Jaco written as published (examples/kinova/jaco.yaml): its standard D-H
table with joint 1 flipped equals the table evaluated here from Kinova's constants
("DH Parameters of Jaco" 1.0.8, the Robotics Toolbox's reading: ``theta = -q + offset``
for a flipped joint, ``A = Rz(theta) Tz(d) Tx(a) Rx(alpha)``) to 1e-12 m."""

from __future__ import annotations

from math import cos, pi, radians, sin
from pathlib import Path

import numpy as np

import acdm

FILE = Path(__file__).resolve().parents[2] / "examples" / "kinova" / "jaco.yaml"

D1, D2, D3, D4, D5, D6, E2 = 0.2755, 0.41, 0.2073, 0.0743, 0.0743, 0.1687, 0.0098
AA = radians(30.0)
K = sin(AA) / sin(2 * AA)
ROWS = [  # alpha, a, d, offset, flip (standard D-H, Kinova's table)
    (pi / 2, 0.0, D1, 0.0, True),
    (pi, D2, 0.0, -pi / 2, False),
    (pi / 2, 0.0, -E2, pi / 2, False),
    (2 * AA, 0.0, -(D3 + K * D4), 0.0, False),
    (2 * AA, 0.0, -(K * D4 + K * D5), -pi, False),
    (pi, 0.0, -(K * D5 + D6), radians(100.0), False),
]


def _standard_dh(q: np.ndarray, *, flips: bool = True) -> np.ndarray:
    T = np.eye(4)
    for (alpha, a, d, offset, flip), qi in zip(ROWS, q, strict=True):
        th = (-qi if flip and flips else qi) + offset
        ct, st, ca, sa = cos(th), sin(th), cos(alpha), sin(alpha)
        T = T @ np.array([[ct, -st * ca, st * sa, a * ct], [st, ct * ca, -ct * sa, a * st],
                          [0.0, sa, ca, d], [0.0, 0.0, 0.0, 1.0]])
    return T


def test_jaco_as_published() -> None:
    robot = acdm.load(FILE)
    Q = np.random.default_rng(6).uniform(-np.pi, np.pi, (200, 6))
    Q[0] = 0.0
    ours = robot.fkine(Q)
    reference = np.stack([_standard_dh(q) for q in Q])
    assert np.abs(ours - reference).max() <= 1e-12
    unflipped = np.stack([_standard_dh(q, flips=False) for q in Q[1:]])
    assert np.abs(ours[1:, :3, 3] - unflipped[:, :3, 3]).max() > 0.1  # the flip is read
    assert len(FILE.read_text("utf-8").splitlines()) <= 20
