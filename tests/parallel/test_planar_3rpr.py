"""3-RPR planar platform and the hybrid 2-R arm on it."""

from __future__ import annotations

import math

import numpy as np

from tests.parallel.helpers import leg_lengths, pose, robot, rotz

HOME = pose(rotz(math.radians(20)), [200.0, 115.47, 0.0])


def _planar(x: float, y: float, phi: float) -> np.ndarray:
    return pose(rotz(phi), [x, y, 0.0])


def test_ik_is_the_closed_form_leg_length() -> None:
    r = robot("planar-3rpr")
    for x, y, phi in [(200, 115.47, 0.35), (180, 140, 0.1), (230, 100, -0.4)]:
        T = _planar(x, y, phi)
        ik = r.ikine(T)
        assert ik.success and all(s.method == "closed-form" for s in ik.legs)
        assert np.abs(ik.q_actuated - leg_lengths("planar-3rpr", T)).max() <= 1e-9


def test_fk_recovers_the_pose_and_every_mode_has_the_lengths() -> None:
    r = robot("planar-3rpr")
    T = _planar(190, 125, 0.5)
    lengths = leg_lengths("planar-3rpr", T)
    res = r.fkine(lengths, seeds=12)
    assert res.success and res.residual <= 1e-9
    assert 1 <= len(res.modes) <= 6  # a 3-RPR has at most six assembly modes
    assert min(np.abs(m.platform - T).max() for m in res.modes) <= 1e-9
    for mode in res.modes:
        assert np.abs(leg_lengths("planar-3rpr", mode.platform) - lengths).max() <= 1e-9
        assert abs(mode.platform[2, 3]) <= 1e-9  # stays in the plane


def test_mobility_three_planar() -> None:
    mob = robot("planar-3rpr").mobility()
    assert (mob.grubler.space, mob.grubler.lam, mob.grubler.mobility) == ("planar", 3, 3)
    assert mob.rank is not None and mob.rank.mobility == 3 and mob.rank.platform_dof == 3


def test_concurrent_legs_are_a_type_two_singularity() -> None:
    r = robot("planar-3rpr")
    centre = _planar(200, 115.47, 0.0)  # every leg points at the platform centre
    ik = r.ikine(centre)
    s = r.singularities(ik)
    assert ik.success and s.type_ii and not s.type_i
    omega = s.platform_motions[3:, 0]
    assert abs(abs(omega[2]) - np.linalg.norm(s.platform_motions[:, 0])) < 1e-6  # turns about z


def test_hybrid_tool_is_the_platform_times_the_arm() -> None:
    r = robot("hybrid-3rpr-arm")
    assert r.actuated == ("D2", "D5", "D8", "R11", "R13")
    q_legs = leg_lengths("hybrid-3rpr-arm", _planar(195, 120, 0.3))
    res = r.fkine([*q_legs, 0.4, -0.7], seeds=0)
    arm = pose(rotz(0.4), [0, 0, 0]) @ pose(np.eye(3), [150, 0, 0]) \
        @ pose(rotz(-0.7), [0, 0, 0]) @ pose(np.eye(3), [100, 0, 0])
    assert res.success
    assert np.abs(res.pose - res.platform @ arm).max() <= 1e-9
    assert np.abs(res.platform - _planar(195, 120, 0.3)).max() <= 1e-9


def test_hybrid_tool_ik_is_redundant_and_exact() -> None:
    r = robot("hybrid-3rpr-arm")
    target = _planar(380, 190, 0.6)
    ik = r.ikine(target)
    assert ik.success, ik.reason
    fk = r.fkine(ik.q_actuated, q0=ik.q, seeds=0)
    assert np.abs(fk.pose - target).max() <= 1e-8
    assert np.abs(r.ikine(ik.platform, frame="platform").q_actuated[:3]
                  - ik.q_actuated[:3]).max() <= 1e-9
    mob = r.mobility()
    assert mob.grubler.mobility == 5 and mob.rank is not None and mob.rank.mobility == 5
