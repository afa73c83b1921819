"""Snapping a derived D-H table's near values (issue 30, point 8)."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from acdm.kinematics.chain import fk
from acdm.kinematics.dh_snap import NEAR_TOL, snap_near
from acdm.kinematics.dh_table import MDHRow, MDHTable

TARGETS = (0.0, math.pi / 2, -math.pi / 2, math.pi, -math.pi)


def test_near_values_snap_and_the_note_says_what_and_the_cost() -> None:
    table = MDHTable((MDHRow(0.0, 0.0, 0.0, 0.4), MDHRow(math.pi / 2 - 4e-9, 0.05, 0.0, -5e-9),
                      MDHRow(0.0, 0.455, -math.pi + 3e-9, 0.0)), np.eye(4), np.eye(4), "m")
    snapped = snap_near(table)
    assert [(r.alpha, r.a, r.theta, r.d) for r in snapped.rows] == [
        (0.0, 0.0, 0.0, 0.4), (math.pi / 2, 0.05, 0.0, 0.0), (0.0, 0.455, math.pi, 0.0)]
    (note,) = snapped.notes
    assert "alpha_1 = 1.570796323 to pi/2" in note and "d_2 = -5e-09 to 0" in note
    assert "theta_3 = -3.141592651 to pi" in note
    cost = float(note.split("by up to ")[1].split(" m")[0])
    assert 1e-9 < cost < 1e-7  # the snapped table is a (slightly) different robot, said so
    assert "note: values within 1e-08" in snapped.to_text()
    assert snapped.to_dict()["notes"] == [note]


def test_far_values_and_exact_ones_are_kept_without_a_note() -> None:
    table = MDHTable((MDHRow(1.5708, 2e-8, math.pi / 2, 0.0),), np.eye(4), np.eye(4), "m")
    assert snap_near(table) is table
    assert "notes" not in table.to_dict()


def test_base_and_tool_snap_to_quarter_turns() -> None:
    base = np.eye(4)
    c, s = math.cos(math.pi / 2 + 3e-9), math.sin(math.pi / 2 + 3e-9)
    base[:3, :3] = [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]
    base[:3, 3] = [4e-9, 0.0, 0.7]
    snapped = snap_near(MDHTable((MDHRow(0.0, 0.0, 0.0, 0.0),), base, np.eye(4), "m"))
    expected = np.array([[0.0, -1, 0, 0], [1, 0, 0, 0], [0, 0, 1, 0.7], [0, 0, 0, 1]])
    assert np.array_equal(snapped.base, expected)
    assert "base rotation" in snapped.notes[0] and "base x = 4e-09 m to 0" in snapped.notes[0]


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(st.sampled_from(TARGETS), st.floats(-NEAR_TOL, NEAR_TOL),
                          st.floats(-1.0, 1.0), st.floats(-NEAR_TOL, NEAR_TOL)),
                min_size=1, max_size=6))
def test_every_snapped_value_is_a_target_and_fk_moves_little(
        rows: list[tuple[float, float, float, float]]) -> None:
    table = MDHTable(tuple(MDHRow(t + e, a, 0.0, d) for t, e, a, d in rows), np.eye(4),
                     np.eye(4), "m")
    snapped = snap_near(table)
    for r, (t, _, a, _) in zip(snapped.rows, rows, strict=True):
        assert r.alpha == t or (abs(t) == math.pi and r.alpha == math.pi)
        assert r.d == 0.0 and (r.a == a or abs(a) <= NEAR_TOL)
    q = np.random.default_rng(1).uniform(-3, 3, (5, len(rows)))
    err = np.abs(fk(snapped.to_chain(), q) - fk(table.to_chain(), q)).max()
    assert err <= 20 * NEAR_TOL * len(rows)
