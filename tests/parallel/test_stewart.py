"""6-UPS Stewart–Gough platform: leg lengths against |p + R b_i − a_i|, FK recovering
the pose to 1e-9, mobility, failures."""

from __future__ import annotations

import numpy as np
import pytest

from tests.parallel.helpers import leg_lengths, pose, robot, rpy_matrix

POSES = [((0.0, 0.0, 600.0), (0.0, 0.0, 0.0)),
         ((30.0, -20.0, 650.0), (0.1, -0.05, 0.2)),
         ((-60.0, 45.0, 560.0), (-0.15, 0.1, -0.3)),
         ((10.0, 80.0, 700.0), (0.2, 0.2, 0.1))]


def _target(xyz: tuple[float, ...], rpy: tuple[float, ...]) -> np.ndarray:
    return pose(rpy_matrix(*rpy), list(xyz))


@pytest.mark.parametrize(("xyz", "rpy"), POSES)
def test_ik_leg_lengths_are_the_anchor_distances(xyz: tuple[float, ...],
                                                 rpy: tuple[float, ...]) -> None:
    r = robot("stewart-6ups")
    T = _target(xyz, rpy)
    ik = r.ikine(T, frame="platform")
    assert ik.success and all(s.method == "closed-form" for s in ik.legs)
    assert np.abs(ik.q_actuated - leg_lengths("stewart-6ups", T)).max() <= 1e-9
    assert ik.residual <= 1e-9


@pytest.mark.parametrize(("xyz", "rpy"), POSES[1:])
def test_fk_recovers_the_pose_from_the_leg_lengths(xyz: tuple[float, ...],
                                                   rpy: tuple[float, ...]) -> None:
    r = robot("stewart-6ups")
    T = _target(xyz, rpy)
    res = r.fkine(leg_lengths("stewart-6ups", T), seeds=0)
    assert res.success and res.residual <= 1e-9
    assert np.abs(res.platform[:3, 3] - T[:3, 3]).max() <= 1e-9
    assert np.abs(res.platform[:3, :3] - T[:3, :3]).max() <= 1e-9


def test_fk_reports_several_assembly_modes_all_with_the_given_lengths() -> None:
    r = robot("stewart-6ups")
    lengths = leg_lengths("stewart-6ups", _target(*POSES[1]))
    res = r.fkine(lengths, seeds=8)
    assert len(res.modes) >= 2
    for mode in res.modes:
        assert np.abs(leg_lengths("stewart-6ups", mode.platform) - lengths).max() <= 1e-8
    poses = [m.platform[:3, 3] for m in res.modes]
    assert min(np.linalg.norm(a - b) for i, a in enumerate(poses) for b in poses[i + 1:]) > 1e-3


def test_impossible_leg_lengths_are_reported() -> None:
    r = robot("stewart-6ups")
    res = r.fkine([100.0] * 6, seeds=2)  # anchors are at least 200 mm apart
    assert not res.success and "cannot be assembled" in res.reason


def test_mobility_six_both_ways_and_not_singular_at_home() -> None:
    r = robot("stewart-6ups")
    mob = r.mobility()
    assert mob.grubler.mobility == 6 and mob.grubler.space == "spatial"
    assert mob.rank is not None and mob.rank.mobility == 6 and mob.rank.platform_dof == 6
    assert [g.label for g in r.model.legs[0].groups] == ["U", "P", "S"]
    assert not r.singularities().singular
