"""Position-only IK of three joints without the special axis relations of
acdm.ik.closed.position: three skew R axes by subproblem 5 (position3r.py) and
arrangements with slides (position_prismatic.py), alone and as the first three
joints of a 5-DOF pointing arm. Every exact solution meets the target to 1e-9 of the
reach, the generating joint values are found, and the solution set equals the union
of numeric solves from many starts (both ways)."""

from __future__ import annotations

from typing import Any

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from acdm.ik import api
from acdm.ik.closed.every import ikine_all
from acdm.ik.closed.fallback import numeric_union
from acdm.ik.closed.partial import task_errors
from acdm.ik.closed.position3r import general_3r_ik
from acdm.ik.closed.position_prismatic import negated, prismatic_position_ik
from acdm.ik.closed.screws import screw_chain
from acdm.ik.context import IKContext
from acdm.io.robot_file import load_description
from acdm.robot import Robot

PI = np.pi
H = PI / 2
STROKE = 600.0
POSITION = [1, 1, 1, 0, 0, 0]


def robot_of(rows: list[tuple[str, float, float, float, float]],
             tool: dict[str, list[float]]) -> Robot:
    """A robot of D-H modules: rows ``(kind, alpha, a, d, theta)`` (mm, rad)."""
    modules = {f"{k}{i + 1}": {"dh": {"alpha": al, "a": a, "d": d, "theta": th}}
               for i, (k, al, a, d, th) in enumerate(rows)}
    return Robot(load_description({"name": "arm", "units": {"length": "mm"},
                                   "expression": " · ".join(modules), "modules": modules,
                                   "tool": tool}))


def context(robot: Robot) -> IKContext:
    """±π for R joints, ±STROKE mm for D joints."""
    lim = np.array([PI if r else STROKE for r in robot.ik_context.revolute])
    return IKContext(robot.model, np.array([-lim, lim]))


def gap(a: np.ndarray, b: np.ndarray, revolute: np.ndarray) -> float:
    """Largest joint difference, R joints modulo whole turns."""
    d = np.asarray(a, dtype=np.float64) - b
    d = np.where(revolute, np.angle(np.exp(1j * d)), d)
    return float(np.max(np.abs(d)))


def check(robot: Robot, ik: IKContext, q: np.ndarray, kind: str = "position",
          **task: Any) -> tuple[Any, np.ndarray]:
    """Solve the task at ``fkine(q)``; assert the contract; return the solutions and
    the exact rows."""
    T = robot.fkine(q)
    s = ikine_all(ik, T, q, **task)
    reach = ik.branch().length_scale
    assert s.method == "closed form" and s.task == kind
    assert np.all(np.isfinite(s.q))
    exact = s.q[s.exact]
    F = np.array([robot.fkine(x) for x in exact]).reshape(-1, 4, 4)
    ep, er = task_errors(F, T, kind)  # type: ignore[arg-type]
    assert np.all(ep <= 1e-9 * reach) and np.all(er <= 1e-9)
    assert min(gap(x, q, ik.revolute) for x in exact) <= 1e-7
    return s, exact


def assert_union(robot: Robot, ik: IKContext, q: np.ndarray, exact: np.ndarray, kind: str,
                 starts: int, solved: list[int]) -> None:
    """The numeric union from ``starts`` random starts (not the closed forms: acdm's
    damped least squares for a position, masked; scipy's least squares on the chain
    for pointing) is ``exact`` (joints ``solved``), both ways."""
    lo, hi = ik.branch().lower, ik.branch().upper
    T = robot.fkine(q)
    if kind == "position":
        x0 = np.random.default_rng(3).uniform(lo, hi, (starts, len(lo)))
        r = api.ikine_batch(ik, np.broadcast_to(T, (starts, 4, 4)).copy(), x0,
                            mask=POSITION, restarts=0, workers=1)
        found = list(r.q[r.success])
    else:
        s = screw_chain(robot.model.chain(robot.end_effectors[0]))
        found = numeric_union(s, T, kind, lo, hi, starts, 3)  # type: ignore[arg-type]
    assert len(found) > starts // 10
    rev = ik.revolute[solved]
    for x in found:
        assert min(gap(x[solved], y[solved], rev) for y in exact) <= 1e-6
    for y in exact:
        assert min(gap(x[solved], y[solved], rev) for x in found) <= 1e-6


def skew_rows(rng: np.random.Generator) -> list[tuple[str, float, float, float, float]]:
    """Three R rows with twists away from 0 and ±π and nonzero lengths: skew axes."""
    rows = [("R", 0.0, 0.0, 300.0, 0.0)]
    for _ in range(2):
        rows.append(("R", float(rng.choice([-1, 1]) * rng.uniform(0.3, PI - 0.3)),
                     float(rng.uniform(50, 400)), float(rng.uniform(-200, 200)),
                     float(rng.uniform(-PI, PI))))
    return rows


SKEW: dict[str, Any] = {}


@settings(max_examples=30, deadline=None)
@given(st.integers(0, 10_000), st.lists(st.floats(-3.1, 3.1), min_size=3, max_size=3))
def test_general_3r_property(seed: int, q: list[float]) -> None:
    rng = np.random.default_rng(seed)
    robot = robot_of(skew_rows(rng), {"xyz": rng.uniform(-100, 100, 3).tolist()})
    ik = context(robot)
    s, exact = check(robot, ik, np.array(q), mask=POSITION)
    assert s.family == "position: general 3R (subproblem 5)"
    assert 1 <= len(exact) <= 4


def test_general_3r_equals_the_numeric_union() -> None:
    rng = np.random.default_rng(0)
    counts = []
    for _ in range(4):
        robot = robot_of(skew_rows(rng), {"xyz": rng.uniform(-100, 100, 3).tolist()})
        ik = context(robot)
        q = rng.uniform(-PI, PI, 3)
        _, exact = check(robot, ik, q, mask=POSITION)
        assert_union(robot, ik, q, exact, "position", 1000, [0, 1, 2])
        counts.append(len(exact))
    assert max(counts) == 4


def test_general_3r_out_of_reach_is_finite_and_flagged() -> None:
    robot = robot_of(skew_rows(np.random.default_rng(2)), {"xyz": [50.0, 0.0, 0.0]})
    T = np.eye(4)
    T[:3, 3] = [5000.0, 0.0, 0.0]
    s = ikine_all(context(robot), T, mask=POSITION)
    assert len(s) >= 1 and not s.exact.any() and np.all(np.isfinite(s.q))
    assert np.all(s.err_pos > 3000.0)
    # the solver itself: one least-squares candidate, flagged
    c = screw_chain(robot.model.chain(robot.end_effectors[0]))
    sols = general_3r_ik(c, c.M[:3, 3], T[:3, 3], np.zeros(3))
    assert sols and not any(e for _, e, _ in sols)


#: One arm per arrangement with slides: (rows, tool, expected family, joint values).
PRISMATIC: dict[str, tuple[list[tuple[str, float, float, float, float]], list[float],
                           np.ndarray]] = {
    # a Cartesian gantry, its x slide tilted
    "D D D": ([("D", 0.0, 0.0, 0.0, 0.0), ("D", -H, 100.0, 0.0, H),
               ("D", -1.2, 50.0, 0.0, 0.3)], [30.0, 20.0, 40.0], np.array([150, -80, 220.0])),
    # a cylindrical arm: turn, lift, reach
    "R D D": ([("R", 0.0, 0.0, 0.0, 0.0), ("D", 0.0, 80.0, 0.0, 0.0),
               ("D", -H, 0.0, 0.0, 0.0)], [0.0, 40.0, 60.0], np.array([0.8, 120, 250.0])),
    # a Stanford-type arm: shoulder axes meeting, then the boom slides
    "R R D, 1 ∩ 2": ([("R", 0.0, 0.0, 400.0, 0.0), ("R", -H, 0.0, 0.0, 0.0),
                      ("D", H, 0.0, 0.0, 0.0)], [0.0, 30.0, 100.0],
                     np.array([0.7, -1.1, 180.0])),
    # a SCARA-type arm: two vertical axes, a vertical slide
    "R R D, 1 ∥ 2": ([("R", 0.0, 0.0, 300.0, 0.0), ("R", 0.0, 350.0, 0.0, 0.0),
                      ("D", 0.2, 300.0, 0.0, 0.0)], [20.0, 0.0, 80.0],
                     np.array([0.6, -1.3, 120.0])),
}


def test_every_arrangement_with_slides_equals_the_numeric_union() -> None:
    for case, (rows, tool, q) in PRISMATIC.items():
        robot = robot_of(rows, {"xyz": tool})
        ik = context(robot)
        s, exact = check(robot, ik, q, mask=POSITION)
        assert s.family == f"position: {case}", case
        assert_union(robot, ik, q, exact, "position", 1000, [0, 1, 2])
        assert len(exact) == {"D D D": 1, "R D D": 2, "R R D, 1 ∩ 2": 4,
                              "R R D, 1 ∥ 2": 2}[case]


def test_a_5_dof_arm_with_a_slide_points_its_tool() -> None:
    """A cylindrical arm (turn, lift, reach) with a wrist of two R joints (a roll about
    the boom, a pitch) whose axes meet on the tool axis: the wrist centre by the R D D
    form, the wrist by subproblem 2 (acdm.ik.closed.pointing)."""
    rows = PRISMATIC["R D D"][0] + [("R", 0.0, 0.0, 0.0, 0.0), ("R", -H, 0.0, 0.0, 0.0)]
    robot = robot_of(rows, {"xyz": [90.0, 0.0, 0.0], "rpy": [0.0, H, 0.0]})
    ik = context(robot)
    rng = np.random.default_rng(6)
    counts = []
    for _ in range(3):
        q = np.concatenate((rng.uniform(-PI, PI, 1), rng.uniform(50, 300, 2),
                            rng.uniform(-PI, PI, 2)))
        s, exact = check(robot, ik, q, "pointing", pointing=True)
        assert s.family == "pointing: R D D; 4 ∩ 5 on the tool axis"
        assert_union(robot, ik, q, exact, "pointing", 60, [0, 1, 2, 3, 4])
        counts.append(len(exact))
    assert max(counts) == 4  # two for the arm, two for the wrist


@given(st.floats(-PI, PI, allow_nan=False))
def test_joint_1_turned_back_stays_in_the_half_open_turn(t: float) -> None:
    """The slides' forms solve joint 1 turned the other way; ``−t`` is written in
    (−π, π] (``t = π`` gives π, not −π) and is ``−t`` modulo a whole turn."""
    v = negated(t)
    assert -PI < v <= PI
    assert abs(np.angle(np.exp(1j * (v + t)))) <= 1e-12
    if t == PI:
        assert v == PI


def test_joint_1_at_a_half_turn_is_reported_in_range() -> None:
    """Targets made with q1 = ±π: every solution's q1 is in (−π, π]."""
    for case in ("R D D", "R R D, 1 ∩ 2"):
        rows, tool, q = PRISMATIC[case]
        robot = robot_of(rows, {"xyz": tool})
        c = screw_chain(robot.model.chain(robot.end_effectors[0]))
        for q1 in (PI, -PI, np.nextafter(PI, 0.0)):
            T = robot.fkine(np.array([q1, *q[1:]]))
            sols = prismatic_position_ik(c, case, c.M[:3, 3], T[:3, 3], np.zeros(3))
            assert sols, case
            assert all(-PI < float(x[0]) <= PI for x, _, _ in sols), (case, sols)
