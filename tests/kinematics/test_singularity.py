"""Singularity measures: the paper robot's wrist singularity at q = 0, generic poses,
definitions (Yoshikawa, rank, capped condition), and finiteness everywhere."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from acdm.errors import ModelError
from acdm.kinematics.singularity import (
    RANK_TOL,
    manipulability,
    scaled,
    singularity_report,
)
from tests.kinematics.test_jacobian import load, sample_q


def _all_finite(report) -> bool:  # type: ignore[no-untyped-def]
    values = [report.manipulability, report.condition, report.length_scale,
              *report.singular_values, *report.null_space.ravel(),
              *report.lost_directions.ravel()]
    return bool(np.all(np.isfinite(values)))


def test_paper_robot_home_is_singular() -> None:
    """Arm straight up: axes 1, 4 and 6 are all vertical (4 on 1), 2 and 3 parallel and
    the elbow stretched, so three ranks are lost."""
    robot = load("paper-6dof")
    J = robot.jacob0(np.zeros(6))
    np.testing.assert_allclose(J[3:, 3], J[3:, 5], atol=1e-15)  # axes 4 and 6 aligned
    report = robot.singularities(np.zeros(6))
    assert report.is_singular and report.rank == 3 and report.max_rank == 6
    assert _all_finite(report)
    assert report.condition == 1 / RANK_TOL
    assert report.manipulability < 1e-30
    assert report.null_space.shape == (3, 6) and report.lost_directions.shape == (3, 6)
    # the null space holds the motion that turns joints 1 and 4 against each other
    v = np.array([1.0, 0, 0, -1.0, 0, 0]) / np.sqrt(2)
    assert np.abs(J @ v).max() < 1e-12 * report.length_scale
    assert np.linalg.norm(report.null_space @ v) == pytest.approx(1.0, abs=1e-9)
    for null in report.null_space:
        assert np.abs(J @ null).max() < 1e-9 * report.length_scale
    # the lost task directions cannot be produced: orthogonal to every column
    Js = scaled(J, report.length_scale)
    assert np.abs(report.lost_directions @ Js).max() < 1e-9


def test_generic_configurations_are_not_singular() -> None:
    robot = load("paper-6dof")
    for q in sample_q(robot, 50, 11):
        report = robot.singularities(q)
        assert not report.is_singular and report.rank == 6
        assert report.null_space.shape == (0, 6) and report.lost_directions.shape == (0, 6)
        assert 1 <= report.condition < 1 / RANK_TOL
        Js = scaled(robot.jacob0(q), report.length_scale)
        assert report.manipulability == pytest.approx(np.sqrt(np.linalg.det(Js @ Js.T)),
                                                      rel=1e-9)
        s = np.linalg.svd(Js, compute_uv=False)
        assert report.condition == pytest.approx(s[0] / s[-1], rel=1e-12)


def test_near_the_singularity_the_measures_degrade_continuously() -> None:
    robot = load("paper-6dof")
    direction = sample_q(robot, 1, 12)[0]
    conditions = []
    for eps in (1e-1, 1e-2, 1e-3):
        report = robot.singularities(eps * direction)
        assert not report.is_singular and _all_finite(report)
        conditions.append(report.condition)
    assert conditions[0] < conditions[1] < conditions[2] < 1 / RANK_TOL


def test_fewer_than_six_joints_uses_the_jt_j_determinant() -> None:
    robot = load("scara-4dof")
    q = sample_q(robot, 1, 13)[0]
    report = robot.singularities(q)
    Js = scaled(robot.jacob0(q), report.length_scale)
    assert report.max_rank == 4 and report.rank == 4 and not report.is_singular
    assert report.manipulability == pytest.approx(np.sqrt(np.linalg.det(Js.T @ Js)), rel=1e-9)
    assert report.lost_directions.shape == (2, 6)  # what a 4-DOF robot never produces
    assert np.abs(report.lost_directions @ Js).max() < 1e-9


def test_redundant_robot_has_a_self_motion() -> None:
    robot = load("redundant-7dof")
    q = sample_q(robot, 1, 14)[0]
    report = robot.singularities(q)
    assert report.rank == 6 and not report.is_singular
    (null,) = report.null_space
    assert np.abs(robot.jacob0(q) @ null).max() < 1e-9 * report.length_scale


def test_tree_uses_the_branch_joints() -> None:
    robot = load("torso-two-arms")
    q = sample_q(robot, 1, 15)[0]
    for ee in robot.end_effectors:
        report = robot.singularities(q, ee)
        assert report.singular_values.shape == (len(robot.model.joints(ee)),)
        assert report.null_space.shape[1] == len(robot.model.joints(ee))


def test_manipulability_batched_matches_single() -> None:
    robot = load("paper-6dof")
    q = sample_q(robot, 20, 16)
    w = robot.manipulability(q)
    assert isinstance(w, np.ndarray) and w.shape == (20,)
    for qi, wi in zip(q, w, strict=True):
        assert robot.manipulability(qi) == pytest.approx(wi, rel=1e-12)
        assert robot.singularities(qi).manipulability == pytest.approx(wi, rel=1e-9)


def test_zero_jacobian_is_finite() -> None:
    report = singularity_report(np.zeros((6, 3)))
    assert report.rank == 0 and report.is_singular and report.manipulability == 0.0
    assert report.condition == 1 / RANK_TOL and _all_finite(report)
    assert report.null_space.shape == (3, 3) and report.lost_directions.shape == (6, 6)


def test_length_scale_makes_the_measure_unit_consistent() -> None:
    robot = load("paper-6dof")
    q = sample_q(robot, 1, 17)[0]
    J_mm = robot.jacob0(q)
    J_m = J_mm.copy()
    J_m[:3] /= 1000.0
    a = singularity_report(J_mm, length_scale=1500.0)
    b = singularity_report(J_m, length_scale=1.5)
    np.testing.assert_allclose(a.singular_values, b.singular_values, rtol=1e-12)


def test_bad_input() -> None:
    with pytest.raises(ModelError, match="shape"):
        manipulability(np.zeros((5, 6)))
    with pytest.raises(ModelError, match="finite"):
        manipulability(np.full((6, 6), np.nan))
    with pytest.raises(ModelError, match="length_scale"):
        manipulability(np.eye(6), length_scale=0.0)
    with pytest.raises(ModelError, match="one"):
        singularity_report(np.zeros((2, 6, 6)))
    with pytest.raises(ModelError, match="tol"):
        singularity_report(np.eye(6), tol=2.0)
    with pytest.raises(ModelError, match="one q"):
        load("paper-6dof").singularities(np.zeros((2, 6)))


@settings(max_examples=200, deadline=None)
@given(arrays(np.float64, st.tuples(st.just(6), st.integers(1, 8)),
              elements=st.one_of(st.just(0.0), st.floats(-1e3, 1e3))),
       st.floats(1e-3, 1e4))
def test_always_finite_and_condition_in_range(J: np.ndarray, L: float) -> None:
    report = singularity_report(J, length_scale=L)
    assert _all_finite(report)
    assert 1.0 <= report.condition <= 1 / RANK_TOL * (1 + 1e-12)
    assert 0 <= report.rank <= report.max_rank
    assert report.null_space.shape == (J.shape[1] - report.rank, J.shape[1])
    assert report.lost_directions.shape == (6 - report.rank, 6)
