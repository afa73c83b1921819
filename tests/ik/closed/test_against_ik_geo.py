"""The closed forms against ik_geo (the IK-Geo authors' Rust solvers, a test-only
dependency): on the same arms and targets, the exact solution sets are equal, matched
within 1e-7 rad."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from acdm.ik.closed.every import ikine_all, prepared_chain
from acdm.ik.closed.screws import ScrewChain
from acdm.ik.closed.wrist import meeting_point
from acdm.ik.context import IKContext
from acdm.robot import Robot
from tests.ik.arms import arms
from tests.ik.closed.families import CLASSIC_ROWS, dh_robot, random_arm

ik_geo = pytest.importorskip("ik_geo")
PI = np.pi
NAMES = {"spherical + two parallel": "spherical_two_parallel",
         "spherical + two intersecting": "spherical_two_intersecting",
         "spherical": "spherical",
         "three parallel + two intersecting": "three_parallel_two_intersecting",
         "three parallel": "three_parallel"}


def ik_geo_robot(s: ScrewChain, family: str) -> Any:
    """ik_geo's robot of the same axes, with the points IK-Geo's families expect: one
    point for axes that meet (the wrist centre; the meeting point of 1 and 2, of 5 and 6)."""
    h, o = s.axes, s.points.copy()
    if family.startswith("spherical"):
        o[3] = o[4] = o[5] = meeting_point(h[3], o[3], h[4], o[4])
    if family == "spherical + two intersecting":
        o[0] = o[1] = meeting_point(h[0], o[0], h[1], o[1])
    if family == "three parallel + two intersecting":
        o[4] = o[5] = meeting_point(h[4], o[4], h[5], o[5])
    P = [o[0], *(o[i + 1] - o[i] for i in range(5)), s.M[:3, 3] - o[5]]
    return getattr(ik_geo.Robot, NAMES[family])(h.tolist(), [p.tolist() for p in P])


def gap(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.max(np.abs(np.angle(np.exp(1j * (np.asarray(a) - b))))))


def compare(robot: Robot, targets: int, seed: int) -> int:
    ik = IKContext(robot.model, np.array([[-PI] * 6, [PI] * 6]))
    s, family, reverse = prepared_chain(ik, robot.end_effectors[0])
    assert not reverse
    theirs = ik_geo_robot(s, family)
    rng = np.random.default_rng(seed)
    compared = 0
    for _ in range(targets):
        T = robot.fkine(rng.uniform(-PI, PI, 6))
        R = T[:3, :3] @ s.M[:3, :3].T  # ik_geo: identity tool rotation at q = 0
        # ik_geo's binding reads a rotation column by column: pass the transpose
        geo = [np.array(q) for q, ls in theirs.get_ik(R.T, T[:3, 3]) if not ls]
        solutions = ikine_all(ik, T)
        ours = solutions.q[solutions.exact]
        for q in geo:
            assert min(gap(q, x) for x in ours) <= 1e-7
        for x in ours:
            assert min(gap(q, x) for q in geo) <= 1e-7
        assert len(geo) == len(ours)
        compared += len(ours)
    return compared


@pytest.mark.parametrize("family", list(NAMES))
def test_random_arms_agree_with_ik_geo(family: str) -> None:
    assert sum(compare(random_arm(family, seed), 10, seed) for seed in range(4)) > 100


@pytest.mark.parametrize("name", ["ur5-like", "kuka-like", "abb-like", "fanuc-like"])
def test_classic_arms_agree_with_ik_geo(name: str) -> None:
    assert compare(arms()[name].robot, 20, 1) > 40


@pytest.mark.parametrize("name", sorted(CLASSIC_ROWS))
def test_puma_560_and_ur10_agree_with_ik_geo(name: str) -> None:
    assert compare(dh_robot(name, CLASSIC_ROWS[name]), 20, 2) > 60
