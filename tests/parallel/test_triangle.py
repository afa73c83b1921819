"""The five-bar's modes by the circle–circle intersection (acdm.parallel.triangle):
against the coupler points computed independently (tests.parallel.helpers), the
configurations closing the loops before any Newton step."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from acdm.parallel.constraints import loop_equations
from acdm.parallel.triangle import starts, triangle
from tests.parallel.helpers import five_bar_points, raw, robot

angle = st.floats(-math.pi, math.pi)


@settings(max_examples=25, deadline=None, derandomize=True)
@given(angle, angle)
def test_circle_circle_configurations_close_the_loops(t1: float, t2: float) -> None:
    r = robot("five-bar")
    mech = r.mechanism
    m = mech.model
    tri = triangle(m, mech.reference)
    assert tri is not None
    q = np.zeros(m.n_joints)
    q[list(m.actuated_joints)] = [t1, t2]
    points = five_bar_points(t1, t2)
    found = starts(m, tri, mech.reference, q)
    assert len(found) == len(points)
    for qs, X in found:  # exact before any polishing step
        eq = loop_equations(m, qs, X)
        assert max(eq.err_pos, eq.err_rot) <= 1e-9
        assert min(np.abs(X[0][:2, 3] - p).max() for p in points) <= 1e-9
    fk = r.fkine([t1, t2], modes="all", seeds=0)
    assert fk.search == "circle-circle"
    assert len(fk.modes) + len(fk.rejected) == len(points)


def test_other_structures_are_left_to_the_general_search() -> None:
    from acdm.io.robot_file import load_description
    from acdm.robots.closed import ParallelRobot

    for name in ("delta", "planar-3rpr", "stewart-6ups", "arm-parallel-wrist"):
        mech = robot(name).mechanism
        assert triangle(mech.model, mech.reference) is None
    # the five-bar driven at its elbows: passive R1, R5, R6 do not end their legs
    data = {**raw("five-bar"), "actuated": ["R3", "R8"]}
    r = ParallelRobot(load_description(data))
    assert triangle(r.mechanism.model, r.mechanism.reference) is None
    q = r.mechanism.reference.q[list(r.mechanism.model.actuated_joints)]
    fk = r.fkine(q, modes="all")
    assert fk.search == "multi-start" and fk.success
