"""``dh: {flip: true}``: a joint that moves about (along) −z, the table otherwise as
published (issue 30, point 5). Each robot equals its hand-converted form
(``alpha + π``, ``θ → −θ``, ``d → −d``, ``π`` added to the next ``alpha``) at random
joint values, and the flag survives the robot writer."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

import acdm
from acdm.io.robot_writer import robot_mapping

# Kinova Jaco² (6 DOF, spherical wrist) as Kinova publishes it, lengths in m, with the
# joint-angle conventions of its manual read as D-H offsets; the first joint turns the
# other way round than the table's z axis
D1, D2, E2, D3, D4, D5, D6 = 0.2755, 0.41, 0.0098, 0.2073, 0.0741, 0.0741, 0.16
JACO = [  # alpha_{i-1}, a_{i-1}, d_i, theta_i, flip (modified D-H)
    ("0", 0, D1, "0", True),
    ("pi/2", 0, 0, "-pi/2", False),
    ("pi", D2, 0, "pi/2", False),
    ("pi/2", 0, -(D3 + D4 / 2), "0", True),
    ("pi/2", 0, 0, "-pi", False),
    ("pi/2", 0, -(D5 + D6) + E2, "pi/2", True),
]


def robot(rows: list[tuple[str, float, float, str, bool]], *, flips: bool,
          kinds: str = "RRRRRR", tool: bool = True) -> dict[str, Any]:
    names = [f"{k}{i + 1}" for i, k in enumerate(kinds)]
    modules = {}
    for n, (alpha, a, d, theta, flip) in zip(names, rows, strict=True):
        dh: dict[str, Any] = {"alpha": alpha, "a": a, "d": d, "theta": theta}
        if flip and flips:
            dh["flip"] = True
        modules[n] = {"dh": dh}
    out = {"name": "jaco", "units": {"length": "m"}, "expression": " · ".join(names),
           "modules": modules}
    if tool:
        out["tool"] = {"xyz": [0, 0, 0.05]}
    return out


def hand_converted(rows: list[tuple[str, float, float, str, bool]]
                   ) -> list[tuple[str, float, float, str, bool]]:
    out = [list(r) for r in rows]
    for i, (_, _, _, _, flip) in enumerate(rows):
        if not flip:
            continue
        out[i][0] = f"({out[i][0]}) + pi"
        out[i][2] = -float(out[i][2])  # type: ignore[arg-type]
        out[i][3] = f"-({out[i][3]})"
        if i + 1 < len(rows):
            out[i + 1][0] = f"({out[i + 1][0]}) + pi"
    return [(str(r[0]), float(r[1]), float(r[2]), str(r[3]), False) for r in out]  # type: ignore[arg-type]


def test_flipped_jaco_is_its_hand_converted_form() -> None:
    flipped = acdm.load(robot(JACO, flips=True))
    plain = acdm.load(robot(JACO, flips=False))
    converted = acdm.load(robot(hand_converted(JACO), flips=False))
    q = np.random.default_rng(3).uniform(-np.pi, np.pi, (50, 6))
    a, c = flipped.fkine(q), converted.fkine(q)
    # the last flipped row has no next row: its flip turns the tool frame by π about x
    turn = np.diag([1.0, -1.0, -1.0, 1.0])
    tool = np.eye(4)
    tool[2, 3] = 0.05
    last = c @ np.linalg.inv(tool) @ turn @ tool
    assert np.abs(a - last).max() <= 1e-12
    assert np.abs(a - plain.fkine(q)).max() > 0.1  # the flags change the robot
    # the Jacobians (base frame, at the last frame's origin) agree too
    f = acdm.load(robot(JACO, flips=True, tool=False))
    h = acdm.load(robot(hand_converted(JACO), flips=False, tool=False))
    for qk in q[:5]:
        assert np.abs(f.jacob0(qk) - h.jacob0(qk)).max() <= 1e-12


@pytest.mark.parametrize("kinds", ["RRRRRR", "RDRRRR"])
def test_flip_survives_the_writer(kinds: str) -> None:
    rows = [r if k == "R" else (r[0], r[1], 0.3, r[3], True) for r, k in zip(JACO, kinds,
                                                                          strict=True)]
    r = acdm.load(robot(rows, flips=True, kinds=kinds))
    again = acdm.load(robot_mapping(r.description))
    assert [i.dh.flip for i in again.instances if i.dh] == [row[4] for row in rows]
    q = np.random.default_rng(5).uniform(-1, 1, (10, 6))
    assert np.abs(r.fkine(q) - again.fkine(q)).max() <= 1e-12


def test_a_flipped_prismatic_joint_moves_down() -> None:
    up = acdm.load({"name": "d", "expression": "D1", "modules": {"D1": {"dh": {}}}})
    down = acdm.load({"name": "d", "expression": "D1",
                      "modules": {"D1": {"dh": {"flip": True}}}})
    assert up.fkine([0.2])[2, 3] == pytest.approx(0.2)
    assert down.fkine([0.2])[2, 3] == pytest.approx(-0.2)
