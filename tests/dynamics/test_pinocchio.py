"""Gravity torques and inverse dynamics against pinocchio, on the same bodies."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from acdm.dynamics import Payload
from tests.dynamics.helpers import SERIAL, assert_relative, example, random_motion
from tests.kinematics.robots import robot, robot_mappings

pytest.importorskip("pinocchio")
from tests.dynamics.pin_dyn import build

GRAV = np.array([0.4, -0.3, -9.80665])


def _check(rob, payload, seed: int, count: int) -> None:  # type: ignore[no-untyped-def]
    ref = build(rob.bodies, rob.bodies.with_payload(payload), GRAV)
    q, qd, qdd = random_motion(rob, seed, count)
    ours = rob.rne(q, qd, qdd, payload=payload, gravity=GRAV)
    theirs = np.array([ref.rnea(a, b, c) for a, b, c in zip(q, qd, qdd, strict=True)])
    assert_relative(ours, theirs)
    assert_relative(rob.gravload(q, payload=payload, gravity=GRAV),
                    np.array([ref.gravity(a) for a in q]))


@pytest.mark.parametrize("name", ["paper-6dof", "arm-6dof"])
def test_rnea_paper_and_arm(name: str) -> None:
    _check(example(name), Payload(4.0, (10, -20, 60)), 1, 200)


@pytest.mark.parametrize("name", SERIAL[2:])
def test_rnea_other_examples(name: str) -> None:
    _check(example(name), Payload(2.5, (0, 0, 30)), 2, 40)


def test_rnea_tree_with_two_payloads() -> None:
    """A tree: each joint carries the bodies of its own subtree (pinocchio's tree RNEA)."""
    _check(example("torso-two-arms"), [Payload(1.5, (0, 0, 20), "R4"),
                                       Payload(3.0, (5, 0, 0), "R7")], 3, 40)


@settings(max_examples=30, deadline=None)
@given(robot_mappings(), st.integers(0, 2**32 - 1))
def test_rnea_random_robots(data, seed: int) -> None:  # type: ignore[no-untyped-def]
    _check(robot(data), Payload(1.0, (3, 4, 5)), seed, 5)


def test_gravity_is_rnea_at_rest() -> None:
    """Two implementations: the static formula and RNEA with q̇ = q̈ = 0."""
    rob = example("redundant-7dof")
    q, _, _ = random_motion(rob, 9, 20)
    zero = np.zeros_like(q)
    pay = Payload(6.0, (0, 10, 20))
    assert_relative(rob.rne(q, zero, zero, payload=pay), rob.gravload(q, payload=pay), 1e-12)
