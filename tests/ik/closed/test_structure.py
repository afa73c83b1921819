"""Structure detection (acdm.ik.closed.structure): axis relations and IK-Geo families,
on random arms of every family, classic arms, exact models, and the reports."""

from __future__ import annotations

import json
import math

import pytest

import acdm
from acdm.cli.main import main
from acdm.ik.closed.structure import FAMILIES, chain_structure
from acdm.kinematics.chain import Chain
from acdm.kinematics.steps import MDH
from acdm.robot import Robot
from tests.ik.arms import arms
from tests.ik.closed.families import RECIPES, dh_robot, random_arm


def serial(path: str) -> Robot:
    robot = acdm.load(path)
    assert isinstance(robot, Robot)
    return robot


@pytest.mark.parametrize("family", sorted(RECIPES))
def test_random_arms_of_each_family_are_recognised(family: str) -> None:
    for seed in range(5):
        robot = random_arm(family, seed)
        s = chain_structure(robot.model.chain(), exact=False)
        assert s.family == family, (seed, str(s))
        assert s.kinds == "RRRRRR" and not s.reversed
        assert s.spherical_wrist == family.startswith("spherical")


def test_every_family_has_a_recipe() -> None:
    assert set(RECIPES) == set(FAMILIES) - {"not 6R"}


def test_a_spherical_shoulder_is_the_spherical_wrist_read_backwards() -> None:
    # axes 1, 2, 3 meet (a_1 = a_2 = 0, d_2 = 0), 4 ∥ 5: read from the tool back, the
    # last three meet and the second and third are parallel
    rows = [(0.0, 0.0, 300.0, 0.0), (1.2, 0.0, 0.0, 0.4), (-1.0, 0.0, 150.0, 0.0),
            (0.9, 250.0, 40.0, 0.3), (0.0, 300.0, -30.0, 0.0), (1.4, 200.0, 10.0, 0.0)]
    s = chain_structure(dh_robot("shoulder", rows).model.chain(), exact=False)
    assert s.spherical_shoulder and not s.spherical_wrist
    assert s.family == "spherical + two parallel" and s.reversed


@pytest.mark.parametrize(("name", "family"), [
    ("ur5-like", "three parallel + two intersecting"),
    ("kuka-like", "spherical + two parallel"),
    ("abb-like", "spherical + two parallel"),
    ("fanuc-like", "spherical + two parallel"),
    ("paper-pi", "two parallel"),
    ("panda-like", "not 6R"),
    ("stanford-like", "not 6R"),
])
def test_classic_arms(name: str, family: str) -> None:
    s = chain_structure(arms()[name].model.chain(), exact=False)
    assert s.family == family, str(s)


def test_puma_560() -> None:
    h = math.pi / 2  # Craig's Puma 560 (m)
    puma = Chain((MDH(0, 0, 0, 0), MDH(-h, 0, 0, 0), MDH(0, 0.4318, 0, 0.15005),
                  MDH(-h, 0.0203, 0, 0.4318), MDH(h, 0, 0, 0), MDH(-h, 0, 0, 0)))
    s = chain_structure(puma, exact=False)
    assert s.family == "spherical + two parallel"
    assert s.parallel == ((2, 3),) and (1, 2) in s.intersecting and s.spherical_wrist


def test_exact_models_are_proved_and_float_ones_are_not() -> None:
    paper = chain_structure(serial("examples/paper-6dof.yaml").model.chain())
    assert paper.exact and paper.family == "two parallel"
    assert paper.parallel == ((2, 3),)
    # R4 × R5 × R6 always makes a spherical joint
    wrist = chain_structure(serial("examples/spherical-wrist-6dof.yaml").model.chain())
    assert wrist.spherical_wrist and wrist.exact
    floats = chain_structure(arms()["kuka-like"].model.chain())
    assert not floats.exact and floats.spherical_wrist  # found within the tolerance


def test_a_small_offset_breaks_the_relation() -> None:
    rows = [(0.0, 0.0, 300.0, 0.0), (1.2, 0.0, 0.0, 0.0), (0.0, 250.0, 0.0, 0.0),
            (0.9, 30.0, 200.0, 0.0), (1.1, 0.0, 0.0, 0.0), (-1.3, 0.0, 0.0, 0.0)]
    assert chain_structure(dh_robot("w", rows).model.chain()).spherical_wrist
    rows[4] = (1.1, 1e-4, 0.0, 0.0)  # 0.1 µm: far above 1e-9 of the length scale
    s = chain_structure(dh_robot("w", rows).model.chain())
    assert not s.spherical_wrist and s.family == "two parallel"


def test_robot_and_acdm_model_report_it(capsys: pytest.CaptureFixture[str]) -> None:
    robot = serial("examples/improv-6dof.yaml")
    s = robot.ik_structure()
    assert s.family == "spherical + two parallel" and robot.ik_structure() is s
    assert main(["model", "examples/improv-6dof.yaml", "--format", "json"]) == 0
    (data,) = json.loads(capsys.readouterr().out)["ik_structure"].values()
    assert data["family"] == "spherical + two parallel"
    assert data["parallel"] == [[2, 3]] and data["spherical_wrist"] is True
    assert main(["model", "examples/paper-6dof.yaml"]) == 0
    assert "IK family: two parallel" in capsys.readouterr().out
