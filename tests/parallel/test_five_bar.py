"""Planar five-bar: FK against the circle intersection, IK, mobility, failures,
singularities of both kinds."""

from __future__ import annotations

import math

import numpy as np
import pytest

from tests.parallel.helpers import FIVE_BAR, circle_intersections, five_bar_points, robot


@pytest.mark.parametrize("theta", [(1.2, 1.9), (0.8, 2.4), (1.6, 1.4), (2.0, 0.9)])
def test_fk_finds_both_circle_intersections(theta: tuple[float, float]) -> None:
    r = robot("five-bar")
    res = r.fkine(theta)
    expected = five_bar_points(*theta)
    assert res.success and res.residual <= 1e-9
    found = [m.platform[:2, 3] for m in res.modes]
    assert len(found) == 2  # the two assembly modes
    for p in expected:
        assert min(np.linalg.norm(f - p) for f in found) <= 1e-9
    assert min(np.linalg.norm(res.platform[:2, 3] - p) for p in expected) <= 1e-9
    assert np.array_equal(res.pose, res.platform)  # the platform frame is the tool


def test_fk_passive_joints_close_each_leg() -> None:
    r = robot("five-bar")
    res = r.fkine([1.2, 1.9], seeds=0)
    g = FIVE_BAR
    elbow1 = g["A1"] + g["crank"] * np.array([math.cos(1.2), math.sin(1.2)])
    th3 = res.passive["R3"]
    p = elbow1 + g["distal"] * np.array([math.cos(1.2 + th3), math.sin(1.2 + th3)])
    assert np.linalg.norm(p - res.platform[:2, 3]) <= 1e-9


def test_unreachable_cranks_fail_with_a_reason() -> None:
    r = robot("five-bar")
    res = r.fkine([math.pi, 0.0])  # elbows 500 mm apart, distal links reach 400
    assert not res.success and not res.modes
    assert "cannot be assembled" in res.reason and "outside the workspace" in res.reason
    assert res.residual > 1.0


def test_ik_roundtrip_and_position_only() -> None:
    r = robot("five-bar")
    fk = r.fkine([0.9, 2.1], seeds=0)
    ik = r.ikine(fk.pose)
    assert ik.success and all(s.method == "numeric" for s in ik.legs)
    back = r.fkine(ik.q_actuated, seeds=[fk.platform])
    assert np.abs(back.platform - fk.platform).max() <= 1e-9
    target = np.eye(4)
    target[:3, 3] = [100.0, 250.0, 0.0]
    pos = r.ikine(target, mask=[1, 1, 1, 0, 0, 0])
    assert pos.success
    assert np.linalg.norm(r.fkine(pos.q_actuated, q0=pos.q, seeds=0).platform[:3, 3]
                          - target[:3, 3]) <= 1e-9
    far = target.copy()
    far[1, 3] = 600.0
    out = r.ikine(far, mask=[1, 1, 1, 0, 0, 0])
    assert not out.success and "out of reach" in out.reason


def test_mobility_counts_agree() -> None:
    mob = robot("five-bar").mobility()
    assert mob.grubler.space == "planar" and mob.grubler.mobility == 2
    assert mob.rank is not None and mob.rank.mobility == 2 and mob.rank.locked == 0
    assert "agree" in mob.note and "fully actuated" in mob.note


def _elbows_2(point: np.ndarray, distance: float) -> list[np.ndarray]:
    """Where elbow 2 can be: on crank 2's circle, ``distance`` from ``point``."""
    return circle_intersections(FIVE_BAR["A2"], FIVE_BAR["crank"], point, distance)


def _configuration(theta1: float, theta3: float, theta6: float) -> np.ndarray:
    """Full q with the coupler joint and elbow 2 solved from the geometry."""
    r = robot("five-bar")
    g = FIVE_BAR
    b1 = g["A1"] + g["crank"] * np.array([math.cos(theta1), math.sin(theta1)])
    p = b1 + g["distal"] * np.array([math.cos(theta1 + theta3), math.sin(theta1 + theta3)])
    b2 = g["A2"] + g["crank"] * np.array([math.cos(theta6), math.sin(theta6)])
    assert abs(np.linalg.norm(p - b2) - g["distal"]) < 1e-9
    phi2 = math.atan2(*(p - b2)[::-1])
    q = np.zeros(len(r.joint_names))
    values = {"R1": theta1, "R3": theta3, "R6": theta6, "R8": phi2 - theta6,
              "R5": phi2 - (theta1 + theta3)}
    for name, v in values.items():
        q[r.joint_names.index(name)] = v
    return q


def test_type_one_singularity_when_a_leg_is_stretched() -> None:
    r = robot("five-bar")
    # leg 1 stretched (elbow angle 0): P on the circle of radius 350 about A1
    p = np.array([350 * math.cos(1.0), 350 * math.sin(1.0)])
    b2 = _elbows_2(p, FIVE_BAR["distal"])[0]
    theta6 = math.atan2(*(b2 - FIVE_BAR["A2"])[::-1])
    s = r.singularities(_configuration(1.0, 0.0, theta6))
    assert s.type_i and not s.type_ii and s.measure_i < 1e-8
    assert s.actuator_motions.shape[1] == 1
    regular = r.singularities(r.fkine([1.2, 1.9], seeds=0))
    assert not regular.singular and regular.measure_i > 1e-3 and regular.measure_ii > 1e-3


def test_type_two_singularity_when_distal_links_align() -> None:
    r = robot("five-bar")
    # B1, P and B2 on one line: P the midpoint between the elbows, 400 mm apart
    theta1 = 1.9
    b1 = FIVE_BAR["A1"] + 150 * np.array([math.cos(theta1), math.sin(theta1)])
    b2 = _elbows_2(b1, 2 * FIVE_BAR["distal"])[0]
    theta6 = math.atan2(*(b2 - FIVE_BAR["A2"])[::-1])
    direction = (b2 - b1) / np.linalg.norm(b2 - b1)
    theta3 = math.atan2(direction[1], direction[0]) - theta1
    s = r.singularities(_configuration(theta1, theta3, theta6))
    assert s.type_ii and s.measure_ii < 1e-8
    assert s.platform_motions.shape == (6, 1)
    v = s.platform_motions[:2, 0]
    assert abs(float(v @ direction)) < 1e-6 * np.linalg.norm(v)  # moves across the links

