"""The joint-space inertia matrix and forward dynamics (RTB ``inertia``/``accel``)
against pinocchio's CRBA and ABA on the same bodies, and their own laws."""

from __future__ import annotations

import numpy as np
import pytest

from acdm.dynamics import Payload
from tests.dynamics.helpers import SERIAL, assert_relative, example, random_motion

pytest.importorskip("pinocchio")
from tests.dynamics.pin_dyn import build

GRAV = np.array([0.4, -0.3, -9.80665])


@pytest.mark.parametrize("name", SERIAL)
def test_inertia_and_accel_equal_pinocchio(name: str) -> None:
    rob = example(name)
    pay = Payload(2.0, (5, -10, 30))
    ref = build(rob.bodies, rob.bodies.with_payload(pay), GRAV)
    q, qd, qdd = random_motion(rob, 4, 10)
    M = rob.inertia(q, payload=pay)
    assert M.shape == (10, rob.n, rob.n)
    assert_relative(M, np.array([ref.mass_matrix(a) for a in q]))
    tau = rob.rne(q, qd, qdd, payload=pay, gravity=GRAV)
    assert_relative(rob.accel(q, qd, tau, payload=pay, gravity=GRAV),
                    np.array([ref.accel(a, b, t) for a, b, t in zip(q, qd, tau, strict=True)]))


def test_inertia_is_symmetric_positive_definite_and_accel_inverts_rne() -> None:
    rob = example("paper-6dof")
    q, qd, qdd = random_motion(rob, 7, 25)
    M = rob.inertia(q)  # every joint R: symmetric
    assert np.array_equal(M, M.transpose(0, 2, 1))
    assert (np.linalg.eigvalsh(M) > 0).all()
    assert_relative(rob.accel(q, qd, rob.rne(q, qd, qdd)), qdd, 1e-9)
    assert np.allclose(rob.inertia(q[0]), M[0], rtol=0, atol=0)


def test_toolbox_names() -> None:
    rob = example("paper-6dof")
    assert rob.n == rob.dof == 6 and np.array_equal(rob.qz, np.zeros(6))
    lower, upper = rob.qlim
    assert np.allclose(rob.qr, (lower + upper) / 2) and (rob.qr >= lower).all()
