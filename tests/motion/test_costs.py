"""Task costs equal Timor's on the same trajectories (frozen by tools/make_cost_refs.py
in Timor's venv), with acdm's own torques; cost strings read without eval."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import acdm
from acdm.dynamics import rne
from acdm.errors import ModelError, ParseError
from acdm.motion.costs import COSTS, CostTerm, MotionSamples, mechanical_energy, parse_cost
from acdm.motion.drives import drive_torques, drives_of

ROOT = Path(__file__).resolve().parents[2]
REFS = json.loads((ROOT / "tests" / "data" / "motion_cost_refs.json").read_text("utf-8"))
ROBOT = acdm.load(ROOT / REFS["robot"])


def _samples(tr: dict[str, object]) -> tuple[MotionSamples, np.ndarray, np.ndarray]:
    t, q, dq, ddq = (np.array(tr[k], dtype=np.float64) for k in ("t", "q", "dq", "ddq"))
    tau_link = rne(ROBOT.bodies, q, dq, ddq, gravity=REFS["gravity"])
    tau_drive = drives_of(ROBOT.description).torques(tau_link, dq, ddq)
    n_modules = len(ROBOT.description.instances)
    samples = MotionSamples(t=t, q=q, dq=dq, tau_link=tau_link, tau_drive=tau_drive,
                            mass=float(sum(i.module_type.mass.mass_kg
                                           for i in ROBOT.description.instances
                                           if i.module_type is not None)),
                            joints=ROBOT.dof, modules=n_modules)
    return samples, tau_link, tau_drive


@pytest.mark.parametrize("index", range(len(REFS["trajectories"])))
def test_torques_equal_timors(index: int) -> None:
    """acdm's RNEA and Timor's drive model give Timor's torques (so the energies below
    are computed from acdm's own numbers, not from Timor's)."""
    tr = REFS["trajectories"][index]
    _, tau_link, tau_drive = _samples(tr)
    assert np.allclose(tau_link, tr["tau_link"], rtol=1e-9, atol=1e-9)
    assert np.allclose(tau_drive, tr["tau_drive"], rtol=1e-9, atol=1e-9)
    assert not np.allclose(tau_drive, tau_link, atol=0.1)  # rotor inertia + friction count


@pytest.mark.parametrize("index", range(len(REFS["trajectories"])))
def test_costs_equal_timors(index: int) -> None:
    tr = REFS["trajectories"][index]
    samples, _, _ = _samples(tr)
    assert samples.mass == pytest.approx(tr["mass"])
    for text, ref in tr["costs"].items():
        cost = parse_cost(text)
        assert cost.evaluate(samples) == pytest.approx(ref["value"], rel=1e-9, abs=1e-12), text
        assert cost.descriptor() == ref["descriptor"]


def test_energy_is_the_absolute_total_power() -> None:
    """Timor's definition: |Σ_j τ_j q̇_j|, left rectangles (the last sample not counted);
    a joint braking offsets one driving."""
    t = np.array([0.0, 1.0, 3.0])
    dq = np.array([[1.0, 1.0], [1.0, 1.0], [5.0, 5.0]])
    tau = np.array([[2.0, -2.0], [3.0, 1.0], [9.0, 9.0]])
    assert mechanical_energy(t, dq, tau) == pytest.approx(0.0 * 1 + 4.0 * 2)


def test_swing_has_power_of_both_signs() -> None:
    """The frozen swing motion exercises the absolute value (its power changes sign)."""
    tr = REFS["trajectories"][1]
    power = np.einsum("ij,ij->i", np.array(tr["tau_drive"]), np.array(tr["dq"]))
    assert power.min() < 0 < power.max()


def test_number_of_modules_and_the_algebraic_form() -> None:
    samples, _, _ = _samples(REFS["trajectories"][0])
    cost = parse_cost("2*numberOfModules - 0.5 * cycleTime + numJ*3")
    assert cost.terms == (CostTerm("numModules", 2.0), CostTerm("cyc", -0.5),
                          CostTerm("numJ", 3.0))
    assert cost.evaluate(samples) == pytest.approx(2 * 7 - 0.5 * 2.0 + 3 * 6)
    assert parse_cost("cyc_-1.5, qDist").terms == (CostTerm("cyc", -1.5), CostTerm("qDist"))


def test_missing_inputs_are_named() -> None:
    samples = MotionSamples(t=np.array([0.0, 1.0]), q=np.zeros((2, 1)))
    with pytest.raises(ModelError, match=r"mechEnergy.*tau_drive"):
        parse_cost("mechEnergy").evaluate(samples)
    with pytest.raises(ModelError, match="fulfillN"):
        parse_cost("fulfillN").evaluate(samples)


@pytest.mark.parametrize("text, column", [("cyc,", 5), ("cycTime", 1), ("cyc qDist", 5),
                                          ("0.5 cyc", 5), ("cyc_", 5), ("cyc;", 4),
                                          ("__import__('os')", 11), ("cyc_1e999", 5)])
def test_bad_cost_strings(text: str, column: int) -> None:
    with pytest.raises(ParseError) as info:
        parse_cost(text)
    assert info.value.column == column


@given(st.lists(st.tuples(st.sampled_from(sorted(COSTS)),
                          st.floats(-100, 100, allow_nan=False).map(lambda w: round(w, 3))),
                min_size=1, max_size=5))
def test_descriptor_round_trip(terms: list[tuple[str, float]]) -> None:
    """Timor's string of a cost reads back as the same terms (sorted)."""
    text = ",".join(f"{name}_{weight}" for name, weight in terms)
    cost = parse_cost(text)
    assert sorted((t.name, t.weight) for t in cost.terms) == sorted(terms)
    again = parse_cost(cost.descriptor())
    assert sorted((t.name, t.weight) for t in again.terms) == sorted(terms)


def test_drive_torques_shapes() -> None:
    with pytest.raises(ModelError, match="one shape"):
        drive_torques(np.zeros((2, 3)), np.zeros((2, 3)), np.zeros((3, 3)))


@given(st.one_of(st.text(max_size=30), st.text(
    alphabet=st.sampled_from(list("cyqDistmehEnrgJ_0123456789.,+-* eE()")), max_size=30)))
def test_any_text_parses_or_is_a_parse_error(text: str) -> None:
    """Whatever the text, a cost function or a ParseError with a column in the text."""
    try:
        cost = parse_cost(text)
    except ParseError as error:
        assert error.column is not None and 1 <= error.column <= len(text) + 1
    else:
        assert all(t.name in COSTS for t in cost.terms)
