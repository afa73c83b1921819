"""Platform and inverse Jacobians against finite differences of FK."""

from __future__ import annotations

import numpy as np
import pytest

from acdm.parallel.geometry import log_so3
from tests.parallel.helpers import robot


def _twist(T1: np.ndarray, T0: np.ndarray, h: float) -> np.ndarray:
    return np.concatenate([(T1[:3, 3] - T0[:3, 3]) / h, log_so3(T1[:3, :3] @ T0[:3, :3].T) / h])


@pytest.mark.parametrize(("name", "q"), [("five-bar", [1.2, 1.9]), ("delta", [0.3, -0.1, 0.2])])
def test_platform_jacobian_is_the_derivative_of_fk(name: str, q: list[float]) -> None:
    r = robot(name)
    base = r.fkine(q, seeds=0)
    J = r.jacobians(base)
    h = 1e-6
    for k in range(r.dof):
        dq = np.zeros(r.dof)
        dq[k] = h
        plus = r.fkine(np.array(q) + dq, q0=base.q, seeds=0)
        minus = r.fkine(np.array(q) - dq, q0=base.q, seeds=0)
        numeric = _twist(plus.platform, minus.platform, 2 * h)
        assert np.abs(numeric - J.platform[:, k]).max() <= 1e-5 * (1 + np.abs(numeric).max())
    assert np.abs(J.inverse @ J.platform - np.eye(r.dof)).max() <= 1e-8
    assert J.constraint.shape == (6 * len(r.legs), len(r.model.leg_joints) + 6)
    assert J.columns[-6:] == ("vx", "vy", "vz", "ωx", "ωy", "ωz")
