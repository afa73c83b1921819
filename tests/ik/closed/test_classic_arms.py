"""The classic arms of examples/arms/ (ABB IRB 6640, Stäubli TX2-60, FANUC CRX-10iA,
Kinova Gen3 with a joint held), written from their published data, and two IMPROV
assemblies of the search families (examples/improv-two-*.yaml): the family each
reports, every solution's pose, the solution set against ik_geo's and against the
union of 10,000 numeric solves per target (frozen by tools/make_classic_arm_unions.py),
and singular targets (the wrist aligned, the wrist centre over axis 1)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import brentq

import acdm
from acdm.ik.closed.every import ikine_all
from acdm.ik.closed.partial import plan, task_solutions
from acdm.ik.closed.screws import screw_chain
from acdm.ik.context import IKContext
from acdm.robot import Robot
from tests.cli.conftest import run_cli

ROOT = Path(__file__).resolve().parents[3]
ARMS = ROOT / "examples" / "arms"
UNIONS = json.loads((Path(__file__).parent / "data" / "classic_arm_unions.json")
                    .read_text(encoding="utf-8"))
PI = np.pi
FAMILIES = {"abb-irb6640": "spherical + two parallel",
            "staubli-tx2-60": "spherical + two parallel",
            "fanuc-crx-10ia": "two parallel",
            "kinova-gen3": "not 6R",
            "improv-two-parallel": "two parallel",
            "improv-two-intersecting": "two intersecting"}
GEN3_FIXED = {2: 0.4}


def path(name: str) -> Path:
    return (ARMS.parent if name.startswith("improv") else ARMS) / f"{name}.yaml"


def load(name: str) -> Robot:
    robot = acdm.load(path(name))
    assert isinstance(robot, Robot)
    return robot


def gap(a: np.ndarray, b: np.ndarray) -> float:
    """Largest joint difference modulo whole turns (rad)."""
    return float(np.max(np.abs(np.angle(np.exp(1j * (np.asarray(a) - b))))))


def solve(robot: Robot, name: str, T: np.ndarray, q0: np.ndarray | None = None,
          ik: IKContext | None = None):  # type: ignore[no-untyped-def]
    fixed = GEN3_FIXED if name == "kinova-gen3" else None
    if ik is None:
        return robot.ikine_all(T, q0, fixed=fixed) if fixed else robot.ikine_all(T, q0)
    return task_solutions(ik, T, q0, fixed=fixed) if fixed else ikine_all(ik, T, q0)


def assert_poses(robot: Robot, s, T: np.ndarray) -> None:  # type: ignore[no-untyped-def]
    """Every exact solution's pose is ``T`` to 1e-9 of the reach (and 1e-9 in R)."""
    reach = robot.ik_context.branch().length_scale
    assert np.all(np.isfinite(s.q))
    for x in s.q[s.exact]:
        F = robot.fkine(x)
        assert np.linalg.norm(F[:3, 3] - T[:3, 3]) <= 1e-9 * reach
        assert np.abs(F[:3, :3] - T[:3, :3]).max() <= 1e-9


@pytest.mark.parametrize("name", sorted(FAMILIES))
def test_acdm_model_reports_the_family(name: str) -> None:
    run = run_cli("model", str(path(name)))
    assert run.code == 0
    assert f"IK family: {FAMILIES[name]} (" in run.out
    assert load(name).ik_structure().family == FAMILIES[name]


def test_the_gen3_with_a_joint_held_is_a_closed_family() -> None:
    robot = load("kinova-gen3")
    s = screw_chain(robot.model.chain())
    for j in (2, 3):  # joint 3 or joint 4 held (0-based 2, 3)
        p = plan(s, "pose", {j: 0.4})
        assert p.family == "spherical + two intersecting" and p.closed and not p.reverse
    assert robot.ik_structure().spherical_wrist


def test_the_irb6640_file_is_ik_geos_irb6640() -> None:
    """The file's kinematics equal IK-Geo's own IRB 6640 (metres, tool rotation
    identity at q = 0): an independent reading of ABB's data."""
    ik_geo = pytest.importorskip("ik_geo")
    theirs = ik_geo.Robot.irb6640()
    robot = load("abb-irb6640")
    R0 = robot.fkine(np.zeros(6))[:3, :3]
    for q in np.random.default_rng(5).uniform(-PI, PI, (20, 6)):
        T = robot.fkine(q)
        R, p = theirs.forward_kinematics(q.tolist())
        assert np.abs(T[:3, 3] / 1000.0 - np.array(p)).max() <= 1e-12
        assert np.abs(T[:3, :3] @ R0.T - np.array(R).T).max() <= 1e-12  # R: column by column


@pytest.mark.parametrize("name", sorted(UNIONS["arms"]))
def test_the_solution_set_is_the_union_of_10000_numeric_solves(name: str) -> None:
    """With the file's ranges, the exact solutions (modulo whole turns) are exactly the
    distinct converged numeric solves from 10,000 random starts, and include the
    generating joint values; every pose is the target's."""
    robot = load(name)
    for row in UNIONS["arms"][name]:
        q = np.array(row["q"])
        T = robot.fkine(q)
        s = solve(robot, name, T, q)
        assert_poses(robot, s, T)
        ours = s.q[s.exact]
        assert gap(ours[0], q) <= 1e-7  # nearest to q0 = the generating values
        theirs = np.array(row["solutions"])
        assert len(theirs) >= 2
        for x in theirs:
            assert min(gap(x, y) for y in ours) <= 1e-6
        for y in ours:
            assert min(gap(x, y) for x in theirs) <= 1e-6
        lo, hi = robot.qlim
        assert np.all((s.q >= lo - 1e-12) & (s.q <= hi + 1e-12))


@pytest.mark.parametrize("name", ["abb-irb6640", "staubli-tx2-60", "kinova-gen3"])
def test_the_closed_arms_agree_with_ik_geo(name: str) -> None:
    from tests.ik.closed.test_against_ik_geo import ik_geo_robot

    robot = load(name)
    ik = IKContext(robot.model, np.array([[-PI] * robot.dof, [PI] * robot.dof]))
    s = screw_chain(robot.model.chain())
    fixed = GEN3_FIXED if name == "kinova-gen3" else {}
    p = plan(s, "pose", fixed)
    theirs = ik_geo_robot(p.chain, p.family)
    free = [j for j in range(robot.dof) if j not in fixed]
    rng = np.random.default_rng(8)
    compared = 0
    for _ in range(15):
        q = rng.uniform(-PI, PI, robot.dof)
        for j, v in fixed.items():
            q[j] = v
        T = robot.fkine(q)
        R = T[:3, :3] @ p.chain.M[:3, :3].T
        geo = [np.array(x) for x, ls in theirs.get_ik(R.T, T[:3, 3]) if not ls]
        sol = solve(robot, name, T, q, ik)
        assert_poses(robot, sol, T)
        ours = sol.q[sol.exact][:, free]
        assert len(geo) == len(ours) >= 2
        for x in geo:
            assert min(gap(x, y) for y in ours) <= 1e-7
        for y in ours:
            assert min(gap(x, y) for x in geo) <= 1e-7
        compared += len(ours)
    assert compared >= 60


def test_an_improv_search_arm_against_ik_geos_search() -> None:
    """ik_geo's searches return unrefined roots, and fewer: each of them, polished, is
    one of acdm's within 1e-7 rad (the other way round: the frozen numeric union).
    (improv-two-parallel is not compared: ik_geo 1.0.3's two_parallel solver panics on
    it, a Rust ``Option::unwrap()`` on ``None``, pyo3's PanicException.)"""
    pytest.importorskip("ik_geo")
    from tests.ik.closed.test_search_families import compare_with_ik_geo

    assert compare_with_ik_geo(load("improv-two-intersecting"), 2, 10) >= 1


def test_the_crx_against_ik_geos_search() -> None:
    """ik_geo's 2 ∥ 3 search returns unrefined roots, and fewer: each of them, polished,
    is one of acdm's within 1e-7 rad (the other way round is the numeric union's test)."""
    pytest.importorskip("ik_geo")
    from tests.ik.closed.test_search_families import compare_with_ik_geo

    assert compare_with_ik_geo(load("fanuc-crx-10ia"), 3, 9) >= 3


def test_the_crx_search_finds_every_numeric_solution() -> None:
    """The CRX's subproblem 6 has solutions only in windows of q1 a few degrees wide,
    each holding up to 4 roots (two on one branch between a sample and the fold), and
    its partial solutions move faster than the links follow: the 1D search found 1 of
    these 8 before it refined the steps whose ends do not link
    (acdm.ik.closed.search._refined)."""
    robot = load("fanuc-crx-10ia")
    ik = IKContext(robot.model, np.array([[-PI] * 6, [PI] * 6]))
    T = robot.fkine(np.random.default_rng(9).uniform(-PI, PI, 6))
    ours = ikine_all(ik, T).q
    starts = np.random.default_rng(1).uniform(-PI, PI, (2000, 6))
    r = robot.ikine_batch(np.broadcast_to(T, (2000, 4, 4)).copy(), starts, restarts=0,
                          workers=1)
    assert r.success.sum() > 100
    for x in r.q[r.success]:
        assert min(gap(x, y) for y in ours) <= 1e-6


def wrist_centre(robot: Robot, q: np.ndarray, flange: float) -> np.ndarray:
    T = robot.fkine(q)
    out: np.ndarray = T[:3, 3] - flange * T[:3, 2]
    return out


def assert_singular(robot: Robot, name: str, q: np.ndarray, near: float = 1e-6) -> None:
    """At the singular ``q``: finite, flagged, exact poses, ``q`` found within ``near``."""
    T = robot.fkine(q)
    assert np.linalg.svd(robot.jacob0(q), compute_uv=False)[-1] < 1e-7 * np.linalg.norm(
        robot.jacob0(q))
    s = solve(robot, name, T, q)
    assert len(s) >= 1 and np.all(np.isfinite(s.q)) and np.all(np.isfinite(s.err_pos))
    assert s.singular.any() and s.exact.any()
    assert_poses(robot, s, T)
    assert min(gap(x, q) for x in s.q[s.exact]) <= near


@pytest.mark.parametrize("name", ["abb-irb6640", "staubli-tx2-60"])
def test_the_wrist_aligned_is_finite_and_flagged(name: str) -> None:
    robot = load(name)
    q = np.array([0.3, 0.2, -0.5, 0.4, 0.0, -0.2])  # q5 = 0: axes 4 and 6 in line
    assert_singular(robot, name, q)


def test_the_crx_elbow_stretched_is_finite_and_flagged() -> None:
    """The CRX has no aligned-wrist singularity (axes 4 and 6 are parallel at q5 = 0
    but 150 mm apart); its arm stretched (q3 = −π/2 in this table) is one."""
    robot = load("fanuc-crx-10ia")
    # a double root of the search: the pose pins q only to second order there, and the
    # refined root (its pose exact to 1e-9 of the reach) lies 3.3e-3 rad from q
    assert_singular(robot, "fanuc-crx-10ia", np.array([0.3, 0.2, -PI / 2, 0.4, 0.7, -0.2]),
                    near=1e-2)


def test_the_gen3_wrist_aligned_is_finite_and_flagged() -> None:
    robot = load("kinova-gen3")
    q = np.array([0.3, 0.5, 0.4, 0.9, 0.2, 0.0, -0.4])  # q6 = 0: axes 5 and 7 in line
    T = robot.fkine(q)
    s = robot.ikine_all(T, q, fixed=GEN3_FIXED)
    assert s.singular.any() and np.all(np.isfinite(s.q))
    assert_poses(robot, s, T)
    assert min(gap(x, q) for x in s.q[s.exact]) <= 1e-6


def test_the_irb6640_wrist_centre_over_axis_1_is_finite_and_flagged() -> None:
    robot = load("abb-irb6640")
    q = np.array([0.3, -1.0, 0.0, 0.4, 0.7, -0.2])

    def x(q3: float) -> float:  # the wrist centre's distance from axis 1, signed
        q[2] = q3
        return float(wrist_centre(robot, q, 200.0) @ np.array([np.cos(0.3), np.sin(0.3), 0]))

    q[2] = brentq(x, -0.5, 1.2, xtol=1e-15)
    assert np.linalg.norm(wrist_centre(robot, q, 200.0)[:2]) < 1e-9
    assert_singular(robot, "abb-irb6640", q)


def test_the_gen3_wrist_centre_over_axis_1_is_finite_and_flagged() -> None:
    """The Gen3 (joint 3 held) with its wrist centre (167.4 mm back along the flange
    axis) on axis 1, found by moving joints 2 and 4: joint 1 is then free."""
    from scipy.optimize import fsolve

    robot = load("kinova-gen3")
    q = np.array([0.3, 0.5, 0.4, 0.9, 0.2, 0.7, -0.4])

    def off_axis(v: np.ndarray) -> np.ndarray:
        q[1], q[3] = v
        out: np.ndarray = wrist_centre(robot, q, 167.4)[:2]  # axis 1 is the base z axis
        return out

    q[1], q[3] = fsolve(off_axis, [0.5, 0.9], xtol=1e-14)
    assert np.linalg.norm(off_axis(q[[1, 3]])) < 1e-9
    T = robot.fkine(q)
    s = robot.ikine_all(T, q, fixed=GEN3_FIXED)
    assert s.singular.any() and np.all(np.isfinite(s.q)) and np.all(np.isfinite(s.err_pos))
    assert_poses(robot, s, T)
    assert min(gap(x, q) for x in s.q[s.exact]) <= 1e-6


def test_the_paper_robot_target_the_unrefined_search_missed() -> None:
    """The paper robot (±π) on a target where the 1D search without refinement of its
    unlinked steps found 1 of 8 solutions: now all of them, the same set as a union
    of 500 numeric solves."""
    robot = acdm.load(ROOT / "examples" / "paper-6dof.yaml")
    assert isinstance(robot, Robot)
    ik = IKContext(robot.model, np.array([[-PI] * 6, [PI] * 6]))
    T = robot.fkine(np.random.default_rng(3).uniform(-PI, PI, (4, 6))[3])
    s = ikine_all(ik, T)
    ours = s.q[s.exact]
    starts = np.random.default_rng(4).uniform(-PI, PI, (500, 6))
    r = robot.ikine_batch(np.broadcast_to(T, (500, 4, 4)).copy(), starts, restarts=0,
                          workers=1)
    found = r.q[r.success]
    assert len(found) > 50
    for x in found:
        assert min(gap(x, y) for y in ours) <= 1e-6
    for y in ours:
        assert min(gap(x, y) for x in found) <= 1e-6
    assert len({tuple(np.round(np.angle(np.exp(1j * y)), 6)) for y in ours}) == 8


def test_the_crx_faceplate_and_coupled_joint_3() -> None:
    """At q = 0 the CRX's tool frame is FANUC's faceplate frame: 540 mm up the upper
    arm, the forearm and the 160 mm flange along x, the 150 mm offset along −y, z out of
    the faceplate (+x, away from the wrist). q3 is J2 + J3: its range holds every sum of
    the data sheet's J2 (±180°) and J3 (±285°) ranges."""
    robot = load("fanuc-crx-10ia")
    T = robot.fkine(np.zeros(6))
    assert np.allclose(T[:3, 3], [700.0, -150.0, 540.0], atol=1e-9)
    assert np.allclose(T[:3, 2], [1.0, 0.0, 0.0], atol=1e-12)
    lo, hi = np.asarray(robot.qlim)
    j2, j3 = np.deg2rad(180.0), np.deg2rad(285.0)
    assert lo[1] <= -j2 and hi[1] >= j2
    assert lo[2] <= -(j2 + j3) + 1e-12 and hi[2] >= j2 + j3 - 1e-12
