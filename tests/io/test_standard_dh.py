"""``convention: standard`` robot files: a published standard D-H table pasted as it is
gives the robot it describes (against the standard product computed here)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import acdm
from acdm.errors import RobotFileError

#: UR5, the published standard table: (alpha, a, d) per joint, lengths in mm.
UR5 = ((math.pi / 2, 0.0, 89.159), (0.0, -425.0, 0.0), (0.0, -392.25, 0.0),
       (math.pi / 2, 0.0, 109.15), (-math.pi / 2, 0.0, 94.65), (0.0, 0.0, 82.3))
ALPHA = ("pi/2", "0", "0", "pi/2", "-pi/2", "0")


def _file(tool: dict[str, list[float]] | None = None) -> dict[str, object]:
    modules = {f"R{i + 1}": {"dh": {"alpha": ALPHA[i], "a": a, "d": d, "theta": 0}}
               for i, (_, a, d) in enumerate(UR5)}
    data: dict[str, object] = {"name": "ur5", "convention": "standard",
                               "expression": "R1 · R2 · R3 · R4 · R5 · R6", "modules": modules}
    if tool is not None:
        data["tool"] = tool
    return data


def _standard(q: np.ndarray) -> np.ndarray:
    """``Π RotZ(θ)·TransZ(d)·TransX(a)·RotX(α)`` — the standard convention, by hand."""
    T = np.eye(4)
    for (alpha, a, d), theta in zip(UR5, q, strict=True):
        ct, st, ca, sa = math.cos(theta), math.sin(theta), math.cos(alpha), math.sin(alpha)
        T = T @ np.array([[ct, -st * ca, st * sa, a * ct], [st, ct * ca, -ct * sa, a * st],
                          [0, sa, ca, d], [0, 0, 0, 1]])
    return T


def test_a_standard_table_gives_the_robot_it_describes() -> None:
    robot = acdm.load(_file())
    rng = np.random.default_rng(5)
    for q in rng.uniform(-math.pi, math.pi, (50, 6)):
        assert np.allclose(robot.fkine(q), _standard(q), rtol=0, atol=1e-9)
    modified = acdm.load({**_file(), "convention": "modified"})  # the same numbers, read
    assert not np.allclose(modified.fkine(np.zeros(6)), _standard(np.zeros(6)))  # as Craig's


def test_the_files_tool_comes_after_the_flange() -> None:
    tool = {"xyz": [0.0, 0.0, 50.0], "rpy": [0.0, 0.0, 0.3]}
    robot = acdm.load(_file(tool))
    c, s = math.cos(0.3), math.sin(0.3)
    flange_to_tool = np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 50], [0, 0, 0, 1]])
    q = np.array([0.1, -0.7, 1.2, 0.4, -0.5, 2.0])
    assert np.allclose(robot.fkine(q), _standard(q) @ flange_to_tool, rtol=0, atol=1e-9)


def test_what_a_standard_table_cannot_describe_is_refused() -> None:
    crossed = {**_file(), "expression": "R1 · R2 · R3 · (R4 × R5) · R6"}
    with pytest.raises(RobotFileError, match="serial chain") as info:
        acdm.load(crossed)
    assert info.value.key_path == ("convention",)
    missing = _file()
    del missing["modules"]["R3"]["dh"]  # type: ignore[index]
    missing["modules"]["R3"]["type"] = "Type2"  # type: ignore[index]
    with pytest.raises(RobotFileError, match="R3 has none") as info:
        acdm.load(missing)
    assert info.value.key_path == ("modules", "R3")
    with pytest.raises(RobotFileError, match="convention"):
        acdm.load({**_file(), "convention": "craig"})
