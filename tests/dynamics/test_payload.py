"""Payload capacity (exact) and the mass reader."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import acdm
from acdm.dynamics import Payload, parse_mass
from acdm.dynamics.payload import capacity
from acdm.errors import ModelError
from tests.dynamics.helpers import example, horizontal_arm


@pytest.mark.parametrize(("text", "kg"), [("5kg", 5.0), ("5 kg", 5.0), ("500 g", 0.5),
                                          ("5", 5.0), ("0", 0.0), (" 2.5kg ", 2.5),
                                          (".5", 0.5), ("1e3 g", 1.0), ("12.", 12.0)])
def test_parse_mass(text: str, kg: float) -> None:
    assert parse_mass(text) == kg


@pytest.mark.parametrize("text", ["", "kg", "-5kg", "5 lb", "5kgkg", "nan", "inf", "5 k g",
                                  "1e999", "__import__('os')", "5,0", "1e5000 g"])
def test_parse_mass_rejects(text: str) -> None:
    with pytest.raises(ModelError, match="payload mass"):
        parse_mass(text)


@given(st.floats(0, 1e6, allow_nan=False), st.sampled_from(["kg", " kg", "g", " g", ""]))
def test_parse_mass_roundtrip(value: float, unit: str) -> None:
    got = parse_mass(f"{value!r}{unit}")
    assert got == (value / 1000 if unit.strip() == "g" else value)


def _exact_at_capacity(robot, q, com, which: str) -> None:  # type: ignore[no-untyped-def]
    cap = robot.max_payload(q, com)
    mass = cap.rated if which == "rated" else cap.peak
    joint = cap.rated_joint if which == "rated" else cap.peak_joint
    assert mass is not None and math.isfinite(mass) and mass > 0
    names = list(robot.joint_names)
    j = names.index(joint)
    limits = np.array([getattr(lim, f"{which}_effort") for lim in robot.limits], dtype=float)
    tau = robot.gravload(q, payload=Payload(mass, com))
    assert abs(abs(tau[j]) - limits[j]) <= 1e-9 * limits[j]     # exactly at its rating
    assert np.all(np.abs(tau) <= limits * (1 + 1e-9))           # nobody else over it
    more = robot.gravload(q, payload=Payload(mass * (1 + 1e-6), com))
    assert abs(more[j]) > limits[j]                               # a bit more fails


@settings(max_examples=25, deadline=None)
@given(st.lists(st.floats(-np.pi, np.pi), min_size=6, max_size=6),
       st.tuples(st.integers(-100, 100), st.integers(-100, 100), st.integers(0, 200)))
def test_capacity_is_exact_paper_robot(q: list[float], com: tuple[int, int, int]) -> None:
    robot = example("paper-6dof")
    if robot.gravload(q).any() and robot.torque_report(q).ok:
        cap = robot.max_payload(q, com)
        if cap.rated is not None and math.isfinite(cap.rated):
            _exact_at_capacity(robot, q, com, "rated")
            _exact_at_capacity(robot, q, com, "peak")
            assert cap.peak is not None and cap.peak >= cap.rated


def test_capacity_closed_form_horizontal_arm() -> None:
    """Arm horizontal, payload at the tool (0.7 m out; R2's 8.5 kg at 0.4 m): within
    rated R2 limits, m = 220 / (g·0.3); within peak R1, m = (1300/g − 8.5·0.4) / 0.7."""
    g = 9.80665
    cap = horizontal_arm().max_payload([0.0, 0.0])
    assert cap.rated_joint == "R2" and cap.rated == pytest.approx(220 / (g * 0.3), rel=1e-12)
    assert cap.peak_joint == "R1" and cap.peak == pytest.approx((1300 / g - 3.4) / 0.7,
                                                                 rel=1e-12)
    assert cap.to_dict()["rated_kg"] == cap.rated


def test_capacity_over_poses_is_the_minimum() -> None:
    robot = example("arm-6dof")
    qs = np.random.default_rng(4).uniform(-1.5, 1.5, (8, 6))
    each = [robot.max_payload(q, (0, 0, 30)) for q in qs]
    worst = robot.max_payload(qs, (0, 0, 30))
    rated = [c.rated for c in each]
    assert None not in rated
    assert worst.rated == min(rated)  # type: ignore[type-var]
    assert worst.rated_pose == int(np.argmin(rated))  # type: ignore[arg-type]
    assert worst.peak == min(c.peak for c in each)  # type: ignore[type-var]


def test_unbounded_and_infeasible() -> None:
    vertical = acdm.load({"name": "v", "expression": "R1", "modules": {"R1": {"type": "Type3"}}})
    cap = vertical.max_payload([0.3])
    assert cap.rated == math.inf and cap.rated_joint is None
    assert cap.to_dict()["rated_kg"] is None and cap.to_dict()["rated_unbounded"]
    heavy = horizontal_arm().max_payload([0.0, 0.0], gravity=(0, 0, -1000))
    assert heavy.rated is None and heavy.to_dict()["rated_unbounded"] is False


def test_capacity_function() -> None:
    assert capacity([10.0], [0.0], [30.0]) == (math.inf, None)
    assert capacity([40.0], [1.0], [30.0]) == (None, None)
    assert capacity([0.0, 5.0], [-1.0, 1.0], [20.0, None]) == (20.0, 0)


def test_bad_centre() -> None:
    with pytest.raises(ModelError, match="payload centre"):
        horizontal_arm().max_payload([0.0, 0.0], (0, 0))
