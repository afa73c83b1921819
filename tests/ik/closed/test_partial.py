"""The task forms of ikine_all (acdm.ik.closed.partial): position-only on 3R arms and
on a spherical wrist's centre, the 5-DOF pointing task, and a 7R arm with a joint
held fixed. Each exact solution's forward kinematics meets the task within 1e-9 of the
reach, the generating joint values are found, a numeric union from many starts finds
nothing more, and the cases without a closed form fall back, flagged approximate."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from acdm.errors import ModelError
from acdm.ik.closed.every import ikine_all
from acdm.ik.closed.fallback import numeric_union
from acdm.ik.closed.partial import plan, task_errors
from acdm.ik.closed.position import position_ik
from acdm.ik.closed.reduce import fix_joints, idle_tail, screws_of_kernel
from acdm.ik.closed.screws import screw_chain
from acdm.ik.context import IKContext
from acdm.io.robot_file import load_description
from acdm.kinematics.compiled import compiled_model
from acdm.robot import Robot
from tests.ik.closed.families import dh_robot

PI = np.pi
H = PI / 2

#: A Kinova-Gen3-like 7R arm (modified D-H rows (alpha, a, d, theta), mm): spherical
#: shoulder, elbow, spherical wrist, with Gen3's offsets along joints 2 and 4's own axes.
GEN3 = [(0.0, 0.0, 284.8, 0.0), (H, 0.0, -11.8, 0.0), (-H, 0.0, 421.0, 0.0),
        (H, 0.0, -12.8, 0.0), (-H, 0.0, 314.3, 0.0), (H, 0.0, 0.0, 0.0),
        (-H, 0.0, 0.0, 0.0)]

#: 3R position arms, one per relation of acdm.ik.closed.position (rows as above).
ARMS_3R = {
    "1 ∩ 2": [(0.0, 0.0, 300.0, 0.0), (H, 0.0, 40.0, 0.3), (0.0, 350.0, 0.0, 0.0)],
    "2 ∥ 3": [(0.0, 0.0, 300.0, 0.0), (H, 120.0, 40.0, 0.3), (0.0, 350.0, 0.0, 0.0)],
    "2 ∩ 3": [(0.0, 0.0, 300.0, 0.0), (H, 150.0, 0.0, 0.0), (-0.9, 0.0, 60.0, 0.2)],
    "1 ∥ 2": [(0.0, 0.0, 300.0, 0.0), (0.0, 250.0, 30.0, 0.0), (-H, 200.0, 70.0, 0.1)],
}


def tool_robot(name: str, rows: list[tuple[float, float, float, float]],
               tool: dict[str, list[float]]) -> Robot:
    """A robot of D-H modules with a tool pose (``xyz`` mm and ``rpy`` rad)."""
    modules = {f"R{i + 1}": {"dh": {"alpha": a, "a": b, "d": d, "theta": th}}
               for i, (a, b, d, th) in enumerate(rows)}
    return Robot(load_description({"name": name, "units": {"length": "mm"},
                                   "expression": " · ".join(modules), "modules": modules,
                                   "tool": tool}))


#: A 5R arm for the pointing task: axes 4 ∩ 5, the tool's z axis ⊥ axis 5 through
#: their meeting point (90 mm out); ``OFF`` moves the tool axis 25 mm off it.
ROWS_5R = [(0.0, 0.0, 300.0, 0.0), (-H, 0.0, 0.0, 0.0), (0.0, 400.0, 100.0, 0.0),
           (-H, 30.0, 380.0, 0.0), (H, 0.0, 0.0, 0.0)]
TOOL_5R = {"xyz": [0.0, 90.0, 0.0], "rpy": [-H, 0.0, 0.0]}
OFF_5R = {"xyz": [25.0, 90.0, 0.0], "rpy": [-H, 0.0, 0.0]}


def full_range(robot: Robot) -> IKContext:
    return IKContext(robot.model, np.array([[-PI] * robot.dof, [PI] * robot.dof]))


def angle_gap(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.max(np.abs(np.angle(np.exp(1j * (a - b))))))


def distinct(q: np.ndarray) -> int:
    """How many rows differ modulo whole turns (±π ranges hold both ends of a turn)."""
    kept: list[np.ndarray] = []
    for x in q:
        if all(angle_gap(x, y) > 1e-9 for y in kept):
            kept.append(x)
    return len(kept)


def assert_meets(robot: Robot, ik: IKContext, s, T: np.ndarray, kind: str) -> None:
    """Every exact solution meets the task to 1e-9 of the reach (its own FK)."""
    reach = ik.branch().length_scale
    assert np.all(np.isfinite(s.q))
    for x in s.q[s.exact]:
        F = robot.fkine(x)
        ep, er = task_errors(F[None], T, kind)  # type: ignore[arg-type]
        assert ep[0] <= 1e-9 * reach and er[0] <= 1e-9


@pytest.mark.parametrize("case", list(ARMS_3R))
def test_position_3r_every_relation(case: str) -> None:
    robot = dh_robot(case, ARMS_3R[case], tool=(80.0, 0.0, 60.0))
    ik = full_range(robot)
    rng = np.random.default_rng(1)
    counts = []
    for _ in range(12):
        q = rng.uniform(-PI, PI, 3)
        T = robot.fkine(q)
        s = ikine_all(ik, T, q, mask=[1, 1, 1, 0, 0, 0])
        assert s.method == "closed form" and s.family == f"position: {case}"
        assert s.task == "position" and distinct(s.q) <= 4
        assert_meets(robot, ik, s, T, "position")
        assert min(angle_gap(x, q) for x in s.q[s.exact]) <= 1e-7
        counts.append(s.count_exact)
    # up to 4 (two circles × two); on these samples the 2 ∩ 3 arm reaches 2 at most
    assert max(counts) == (2 if case == "2 ∩ 3" else 4)


def test_position_finds_every_numeric_solution() -> None:
    robot = dh_robot("elbow", ARMS_3R["2 ∥ 3"], tool=(80.0, 0.0, 60.0))
    ik = full_range(robot)
    q = np.array([0.4, -0.7, 1.1])
    T = robot.fkine(q)
    closed = ikine_all(ik, T, mask=[1, 1, 1, 0, 0, 0])
    s = screw_chain(robot.model.chain(robot.end_effectors[0]))
    found = numeric_union(s, T, "position", -PI * np.ones(3), PI * np.ones(3), 60, 5)
    assert found
    for x in found:
        assert min(angle_gap(x, y) for y in closed.q) <= 1e-6


def test_no_closed_form_falls_back_flagged_approximate() -> None:
    # three skew axes that neither meet nor are parallel: subproblem 5 (a quartic;
    # acdm.ik.closed.position3r, tested further in test_position_forms.py)
    rows = [(0.0, 0.0, 300.0, 0.0), (1.0, 120.0, 40.0, 0.3), (0.7, 350.0, 50.0, 0.0)]
    skew = dh_robot("skew", rows, tool=(80.0, 0.0, 60.0))
    q = np.array([0.4, -0.7, 1.1])
    s = ikine_all(full_range(skew), skew.fkine(q), q, mask=[1, 1, 1, 0, 0, 0])
    assert s.method == "closed form" and s.family == "position: general 3R (subproblem 5)"
    assert s.exact.all() and min(angle_gap(x, q) for x in s.q) <= 1e-7
    # R D R with skew R axes: no closed form here, the numeric union
    modules = {"R1": {"dh": {"d": 300.0}}, "D2": {"dh": {"alpha": 1.0, "a": 120.0}},
               "R3": {"dh": {"alpha": 0.7, "a": 350.0, "d": 50.0}}}
    robot = Robot(load_description({"name": "rdr", "units": {"length": "mm"},
                                    "expression": "R1 · D2 · R3", "modules": modules,
                                    "tool": {"xyz": [80.0, 0.0, 60.0]}}))
    ik = IKContext(robot.model, np.array([[-PI, -500.0, -PI], [PI, 500.0, PI]]))
    q = np.array([0.4, 70.0, 1.1])
    T = robot.fkine(q)
    s = ikine_all(ik, T, q, mask=[1, 1, 1, 0, 0, 0], starts=24)
    assert s.method == "numeric" and s.family == "position: no closed form"
    assert not s.exact.any() and len(s) >= 1
    assert min(np.abs(x - q).max() for x in s.q) <= 1e-6
    for x in s.q:
        assert np.linalg.norm(robot.fkine(x)[:3, 3] - T[:3, 3]) <= 1e-6 * 800


def test_spherical_wrist_centre_leaves_the_wrist_free() -> None:
    rows = [(0.0, 0.0, 300.0, 0.0), (-H, 0.0, 0.0, 0.0), (0.0, 400.0, 100.0, 0.0),
            (-H, 30.0, 380.0, 0.0), (H, 0.0, 0.0, 0.0), (-H, 0.0, 0.0, 0.0)]
    robot = dh_robot("wrist centre", rows, tool=(0.0, 0.0, 0.0))
    ik = full_range(robot)
    q = np.array([0.3, -0.5, 0.8, 1.0, 0.6, -0.4])
    T = robot.fkine(q)
    s = ikine_all(ik, T, np.zeros(6), mask=[1, 1, 1, 0, 0, 0])
    assert s.method == "closed form" and s.idle == (3, 4, 5)
    assert np.all(s.q[:, 3:] == 0.0) and s.count_exact == 4
    assert_meets(robot, ik, s, T, "position")
    assert min(angle_gap(x[:3], q[:3]) for x in s.q) <= 1e-7
    # with the tool beyond the wrist the wrist moves the point: fix it, or be told
    robot2 = dh_robot("wrist tool", rows, tool=(0.0, 0.0, 120.0))
    ik2 = full_range(robot2)
    T2 = robot2.fkine(q)
    with pytest.raises(ModelError, match=r"joints \[0, 1, 2, 3, 4\].*hold 2 of them"):
        ikine_all(ik2, T2, mask=[1, 1, 1, 0, 0, 0])
    s2 = ikine_all(ik2, T2, q, mask=[1, 1, 1, 0, 0, 0], fixed={3: 1.0, 4: 0.6})
    assert s2.method == "closed form" and s2.idle == (5,)
    assert_meets(robot2, ik2, s2, T2, "position")
    assert min(angle_gap(x, q) for x in s2.q[s2.exact]) <= 1e-7


@settings(max_examples=25, deadline=None)
@given(st.lists(st.floats(-3.1, 3.1), min_size=5, max_size=5))
@example([0.0, 0.5, 1.5, 0.0, 1.02e-9])  # the wrist aligned to 1e-9 rad (hypothesis found it)
def test_pointing_5r_property(q: list[float]) -> None:
    robot = _POINTING.setdefault("robot", tool_robot("5R", ROWS_5R, TOOL_5R))
    assert isinstance(robot, Robot)
    ik = _POINTING.setdefault("ik", full_range(robot))
    assert isinstance(ik, IKContext)
    x = np.array(q)
    T = robot.fkine(x)
    s = ikine_all(ik, T, x, pointing=True)
    assert s.method == "closed form" and s.task == "pointing" and distinct(s.q) <= 8
    assert_meets(robot, ik, s, T, "pointing")
    # With the wrist near aligned (q5 near 0 or pi) the tool axis fixes q4 only to about
    # (pose tolerance) / |sin q5|: there the solution must still meet the pose (above),
    # and the other four joints must come back; q4 is compared elsewhere.
    cols = [0, 1, 2, 3, 4] if abs(np.sin(x[4])) > 1e-4 else [0, 1, 2, 4]
    assert min(angle_gap(y[cols], x[cols]) for y in s.q[s.exact]) <= 1e-6


_POINTING: dict[str, object] = {}


def test_pointing_numbers() -> None:
    robot = tool_robot("5R", ROWS_5R, TOOL_5R)
    ik = full_range(robot)
    q = np.array([0.3, -0.5, 0.8, 1.0, 0.6])
    T = robot.fkine(q)
    s = ikine_all(ik, T, q, pointing=True)
    assert s.count_exact == 8 and s.family == "pointing: 1 ∩ 2; 4 ∩ 5 on the tool axis"
    s6 = screw_chain(robot.model.chain(robot.end_effectors[0]))
    for x in numeric_union(s6, T, "pointing", -PI * np.ones(5), PI * np.ones(5), 40, 2):
        assert min(angle_gap(x, y) for y in s.q) <= 1e-6
    # an offset tool (its axis misses the wrist centre, crosses axis 5): the tool axis
    # as a sixth joint makes a "two parallel" 6R chain, IK-Geo's 1D search
    # (acdm.ik.closed.pointing5, tested further in test_pointing_forms.py)
    off = tool_robot("5R off", ROWS_5R, OFF_5R)
    ik_off = full_range(off)
    s_off = ikine_all(ik_off, off.fkine(q), q, pointing=True)
    assert s_off.method == "search" and s_off.exact.all() and s_off.count_exact == 8
    assert s_off.family == "pointing: the tool axis as joint 6: two parallel"
    with pytest.raises(ModelError, match="either mask or pointing"):
        ikine_all(ik, T, mask=[1, 1, 1, 0, 0, 0], pointing=True)
    with pytest.raises(ModelError, match="position only"):
        ikine_all(ik, T, mask=[1, 1, 0, 0, 0, 0])


def test_gen3_like_7r_with_a_joint_fixed() -> None:
    robot = dh_robot("gen3-like", GEN3, tool=(0.0, 0.0, 167.4))
    ik = full_range(robot)
    rng = np.random.default_rng(7)
    for fixed_joint, family in ((2, "spherical + two intersecting"),
                                (3, "spherical + two intersecting")):
        counts = []
        for _ in range(6):
            q = rng.uniform(-PI, PI, 7)
            T = robot.fkine(q)
            s = ikine_all(ik, T, q, fixed={fixed_joint: float(q[fixed_joint])})
            assert s.method == "closed form" and s.family == family
            assert np.all(s.q[:, fixed_joint] == q[fixed_joint])
            assert_meets(robot, ik, s, T, "pose")
            assert min(angle_gap(x, q) for x in s.q[s.exact]) <= 1e-7
            counts.append(s.count_exact)
        assert max(counts) == 8
    with pytest.raises(ModelError, match="joints \\[0, 1, 2, 3, 4, 5, 6\\]"):
        ikine_all(ik, robot.fkine(np.zeros(7)), mask=[1, 1, 1, 1, 1, 1], fixed={})
    with pytest.raises(ModelError, match="outside its range"):
        ikine_all(ik, robot.fkine(np.zeros(7)), fixed={2: 4.0})
    with pytest.raises(ModelError, match="not a joint"):
        ikine_all(ik, robot.fkine(np.zeros(7)), fixed={9: 0.0})


def test_sampled_redundant_joint_union() -> None:
    """A sampled set of the redundant joint: each value's solutions hold it fixed."""
    robot = dh_robot("gen3-like", GEN3, tool=(0.0, 0.0, 167.4))
    ik = full_range(robot)
    q = np.array([0.2, 0.5, -0.3, 1.2, 0.4, -0.8, 0.3])
    T = robot.fkine(q)
    total = 0
    for v in np.linspace(-1.0, 1.0, 5):
        s = ikine_all(ik, T, q, fixed={2: float(v)})
        assert_meets(robot, ik, s, T, "pose")
        total += s.count_exact
    assert total >= 5


@settings(max_examples=30, deadline=None)
@given(st.lists(st.floats(-3.0, 3.0), min_size=7, max_size=7), st.integers(0, 6))
def test_fix_joints_keeps_the_forward_kinematics(q: list[float], k: int) -> None:
    robot = _GEN3.setdefault("robot", dh_robot("gen3-like", GEN3, tool=(10, 20, 167.4)))
    assert isinstance(robot, Robot)
    s = screw_chain(robot.model.chain(robot.end_effectors[0]))
    x = np.array(q)
    reduced = fix_joints(s, {k: x[k]})
    assert np.allclose(reduced.fk(np.delete(x, k)), robot.fkine(x), atol=1e-9 * 1300)


_GEN3: dict[str, object] = {}


def test_idle_tail_and_kernel_screws() -> None:
    rows = [(0.0, 0.0, 300.0, 0.0), (-H, 0.0, 0.0, 0.0), (0.0, 400.0, 100.0, 0.0),
            (-H, 30.0, 380.0, 0.0), (H, 0.0, 0.0, 0.0), (-H, 0.0, 0.0, 0.0)]
    centre = screw_chain(dh_robot("c", rows, (0, 0, 0)).model.chain("R6"))
    flange = screw_chain(dh_robot("f", rows, (0, 0, 80)).model.chain("R6"))
    assert idle_tail(centre) == 3 and idle_tail(flange) == 1
    assert idle_tail(flange, pointing=True) == 1
    assert idle_tail(screw_chain(dh_robot("s", rows, (0, 30, 80)).model.chain("R6"))) == 0
    robot = dh_robot("f", rows, (0, 0, 80))
    k = compiled_model(robot.model).branches[0]
    ks = screws_of_kernel(k.consts, k.kinds)
    assert np.allclose(ks.axes, flange.axes) and np.allclose(ks.points, flange.points)
    assert np.allclose(ks.M, flange.M)
    p = plan(flange, "pose", {})
    assert p.closed and p.family == "spherical + two parallel"


def test_position_solver_direct_degenerate_is_finite() -> None:
    # the target on axis 1 (the point over the base): q1 is free, flagged, finite
    robot = dh_robot("elbow", ARMS_3R["1 ∩ 2"], tool=(0.0, 0.0, 0.0))
    s = screw_chain(robot.model.chain(robot.end_effectors[0]))
    out = position_ik(s, s.M[:3, 3], np.array([0.0, 0.0, 500.0]), np.zeros(3))
    assert out and all(np.all(np.isfinite(q)) for q, _, _ in out)
