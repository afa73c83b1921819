"""Generated FK code (Robot.fk_function, acdm.symbolic.codegen) against fkine at every
size: 1,000 random ``q``, to 1e-12 (rotation absolute, translation relative to the
largest |p|); its size grows linearly with the chain."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from acdm import load
from acdm.robot import Robot
from acdm.symbolic.codegen import generate_fk, generate_fk_source
from tests.symbolic.chains import FAMILIES, chain
from tests.symbolic.numeric import TOL, worst_error

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


@pytest.mark.parametrize("family", FAMILIES)
@pytest.mark.parametrize("n", [6, 12, 24])
def test_generated_fk_is_fkine(family: str, n: int) -> None:
    robot = chain(family, n)
    q = np.random.default_rng(n + 1).uniform(robot.qlim[0], robot.qlim[1], (1000, robot.dof))
    fk = robot.fk_function()
    ref = robot.fkine(q)
    assert worst_error(fk(q), ref) <= TOL
    assert np.abs(fk(q[7]) - ref[7]).max() <= TOL * max(1.0, float(np.abs(ref[7]).max()))


@pytest.mark.parametrize("name", ["paper-6dof", "redundant-7dof", "torso-two-arms"])
def test_code_of_T_in_one_matrix_is_fkine_too(name: str) -> None:
    robot = load(EXAMPLES / f"{name}.yaml")
    assert isinstance(robot, Robot)
    q = np.random.default_rng(3).uniform(-np.pi, np.pi, (1000, robot.dof))
    for key in range(len(robot.end_effectors)):
        key_ = key if len(robot.end_effectors) > 1 else None
        fk = generate_fk(robot.symbolic(end_effector=key_), max_terms=None)
        joints = list(robot.model.joints(key_))
        assert worst_error(fk(q[:, joints]), robot.fkine(q, key_)) <= TOL


def test_code_grows_linearly() -> None:
    lines = {n: generate_fk_source(chain("side", n).symbolic()).count("\n") for n in (12, 24)}
    assert lines[24] <= 2.2 * lines[12]
