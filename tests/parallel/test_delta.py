"""Delta robot (3-RUU equivalent): translational FK and IK against the classic forms."""

from __future__ import annotations

import numpy as np
import pytest

from tests.parallel.helpers import delta_fk, delta_ik, robot


@pytest.mark.parametrize("theta", [(0.0, 0.0, 0.0), (0.3, -0.1, 0.2), (0.5, 0.4, -0.2)])
def test_fk_is_the_trilateration_and_keeps_the_orientation(theta: tuple[float, ...]) -> None:
    r = robot("delta")
    res = r.fkine(theta, seeds=0)
    assert res.success and res.residual <= 1e-9
    assert np.abs(res.platform[:3, 3] - delta_fk(np.array(theta))[0]).max() <= 1e-8
    assert np.abs(res.platform[:3, :3] - np.eye(3)).max() <= 1e-9


@pytest.mark.parametrize("p", [(0.0, 0.0, -450.0), (80.0, -40.0, -500.0), (-60, 90, -420)])
def test_ik_matches_the_classic_closed_form(p: tuple[float, ...]) -> None:
    r = robot("delta")
    T = np.eye(4)
    T[:3, 3] = p
    ik = r.ikine(T)
    assert ik.success
    roots = delta_ik(np.array(p, dtype=float))
    for value, (a, b) in zip(ik.q_actuated, roots, strict=True):
        assert min(abs(np.remainder(value - a + np.pi, 2 * np.pi) - np.pi),
                   abs(np.remainder(value - b + np.pi, 2 * np.pi) - np.pi)) <= 1e-9


def test_mobility_three_and_the_platform_only_translates() -> None:
    r = robot("delta")
    mob = r.mobility()
    assert mob.grubler.mobility == 3 and mob.rank is not None and mob.rank.mobility == 3
    J = r.jacobians().platform
    assert J.shape == (6, 3) and np.abs(J[3:]).max() <= 1e-9  # no angular velocity
    assert np.linalg.matrix_rank(J[:3]) == 3
