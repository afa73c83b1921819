"""Loops inside legs and closed sums in series: the Delta with real parallelograms, two
stacked 3-RPR stages, an arm with a 2-DOF parallel wrist — against closed forms that use
only the geometry in the example files."""

from __future__ import annotations

import math

import numpy as np
import pytest

from tests.parallel.helpers import delta_fk, delta_ik, pose, robot, rotz

DELTA = "delta-parallelograms"


@pytest.mark.parametrize(("theta", "starts"), [((0.3, -0.1, 0.2), 100), ((0.5, 0.4, -0.2), 25)])
def test_delta_fk_is_the_trilateration_from_100_random_starts(theta: tuple[float, ...],
                                                              starts: int) -> None:
    r = robot(DELTA)
    res = r.fkine(theta, seeds=starts, seed=3)
    assert res.success and res.starts == starts + 1 and res.residual <= 1e-9
    points = delta_fk(np.array(theta), DELTA)
    assert np.abs(res.platform[:3, 3] - points[0]).max() <= 1e-9  # the lower one
    for mode in res.modes:  # every valid mode: a trilateration point, orientation kept
        assert min(np.abs(mode.platform[:3, 3] - p).max() for p in points) <= 1e-9
        assert np.abs(mode.platform[:3, :3] - np.eye(3)).max() <= 1e-12
    # the crossed parallelograms some starts reach break the ±90° ranges: reported apart
    assert res.rejected and all(m.violations for m in res.rejected)
    assert all("outside [-1.571, 1.571]" in m.violations[0] for m in res.rejected)


def test_delta_mobility_three_by_rank_and_only_translations() -> None:
    r = robot(DELTA)
    mob = r.mobility()
    assert mob.rank is not None and mob.rank.mobility == 3 and mob.rank.platform_dof == 3
    # 21 joints, three planar loops (the parallelograms) and two spatial ones: the count
    # of an overconstrained mechanism, which the rank corrects
    assert mob.grubler.mobility == 21 - 3 * 3 - 6 * 2 and mob.grubler.loops == 5
    J = r.jacobians().platform
    assert J.shape == (6, 3) and np.abs(J[3:]).max() <= 1e-9
    assert not r.singularities().singular


@pytest.mark.parametrize("p", [(0.0, 0.0, -450.0), (80.0, -40.0, -500.0), (-60, 90, -420)])
def test_delta_ik_matches_the_classic_closed_form(p: tuple[float, ...]) -> None:
    r = robot(DELTA)
    T = np.eye(4)
    T[:3, 3] = p
    ik = r.ikine(T, frame="platform")
    assert ik.success, ik.reason
    for value, (a, b) in zip(ik.q_actuated, delta_ik(np.array(p, dtype=float), DELTA),
                             strict=True):
        assert min(abs(math.remainder(value - a, 2 * math.pi)),
                   abs(math.remainder(value - b, 2 * math.pi))) <= 1e-9
    back = r.fkine(ik.q_actuated, q0=ik.q, seeds=0)
    assert np.abs(back.platform - T).max() <= 1e-9


def _planar(x: float, y: float, phi: float) -> np.ndarray:
    return pose(rotz(phi), [x, y, 0.0])


def _stage_lengths(T: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.linalg.norm(T[:2, 3] + b @ T[:2, :2].T - a, axis=1)


A1 = np.array([[0.0, 0.0], [400.0, 0.0], [200.0, 346.41]])
B1 = np.array([[-50.0, -28.8675], [50.0, -28.8675], [0.0, 57.735]])
A2 = np.array([[-60.0, -40.0], [60.0, -40.0], [0.0, 60.0]])
B2 = np.array([[-20.0, -11.547], [20.0, -11.547], [0.0, 23.094]])


def test_stacked_stages_compose() -> None:
    r = robot("stacked-3rpr")
    middle = _planar(195, 120, 0.3)
    top = middle @ _planar(8, -5, 0.25)
    lengths = np.concatenate([_stage_lengths(middle, A1, B1),
                              _stage_lengths(np.linalg.inv(middle) @ top, A2, B2)])
    res = r.fkine(lengths, seeds=0)
    assert res.success and res.residual <= 1e-9
    assert np.abs(res.platforms["L10"] - middle).max() <= 1e-9
    assert np.abs(res.platform - top).max() <= 1e-9 and np.abs(res.pose - top).max() <= 1e-9
    mob = r.mobility()
    assert mob.grubler.mobility == mob.rank.mobility == 6  # type: ignore[union-attr]
    # IK of the top platform: six actuators for a planar pose (redundant): least-norm
    # from the reference; FK of the answer gives the target back
    target = _planar(215, 110, 0.5)
    ik = r.ikine(target)
    assert ik.success, ik.reason
    back = r.fkine(ik.q_actuated, q0=ik.q, seeds=0)
    assert np.abs(back.platform - target).max() <= 1e-8


WRIST = "arm-parallel-wrist"
LEG_BASES = np.array([[-100.0, 0.0, 40.0], [-100.0, 40.0, 0.0]])
LEG_TOPS = np.array([[50.0, 0.0, 40.0], [50.0, 40.0, 0.0]])


def _tip(q1: float, q3: float) -> np.ndarray:
    """The forearm tip frame of the 2-R arm (R1 about z, 300 up, R3 about the
    horizontal axis, 250 along the forearm), written out."""
    c1, s1, c3, s3 = math.cos(q1), math.sin(q1), math.cos(q3), math.sin(q3)
    R1 = np.array([[c1, -s1, 0], [s1, c1, 0], [0, 0, 1.0]])
    elbow = R1 @ np.array([[1.0, 0, 0], [0, 0, -1], [0, 1, 0]])  # α = π/2
    R = elbow @ np.array([[c3, -s3, 0], [s3, c3, 0], [0, 0, 1.0]])
    return pose(R, np.array([0, 0, 300.0]) + R @ np.array([250.0, 0, 0]))


def test_parallel_wrist_on_the_arm() -> None:
    r = robot(WRIST)
    assert r.actuated == ("R1", "R3", "D9", "D15")
    res = r.fkine([0.4, -0.6, 160.0, 140.0], seeds=0)
    assert res.success and res.residual <= 1e-9
    tip = _tip(0.4, -0.6)
    plate = res.platform
    assert np.abs(plate[:3, 3] - tip[:3, 3]).max() <= 1e-9  # pivots on the U's centre
    world_bases = LEG_BASES @ tip[:3, :3].T + tip[:3, 3]
    world_tops = LEG_TOPS @ plate[:3, :3].T + plate[:3, 3]
    assert np.abs(np.linalg.norm(world_tops - world_bases, axis=1) - [160, 140]).max() <= 1e-9
    assert np.abs(res.pose - plate @ pose(np.eye(3), [80, 0, 0])).max() <= 1e-9
    mob = r.mobility()
    assert mob.grubler.mobility == mob.rank.mobility == 4  # type: ignore[union-attr]
    assert mob.rank.platform_dof == 2  # type: ignore[union-attr]  # pan and tilt
    # IK of the tool: the arm stays (it carries the wrist); the wrist points the tool
    target = res.pose
    ik = r.ikine(target, q0=r.home().q + np.where(np.isin(r.joint_names, ["R1", "R3"]),
                                                 [0.4 if n == "R1" else -0.6
                                                  for n in r.joint_names], 0.0))
    assert ik.success, ik.reason
    assert np.abs(ik.q_actuated - [0.4, -0.6, 160.0, 140.0]).max() <= 1e-7


def _tilt(plate: np.ndarray) -> float:
    """Angle (deg) between the plate's x and the forearm's (the cone axis), arm at 0."""
    return math.degrees(math.acos(float(np.clip(plate[:3, :3][:, 0] @ _tip(0, 0)[:3, 0],
                                                -1, 1))))


def test_wrist_limits_reject_assemblies_beyond_them() -> None:
    r = robot(WRIST)
    short = r.fkine([0.0, 0.0, 95.0, 150.0], seeds=4)  # D9 below its 100 mm stroke
    assert not short.success and "D9 = 95 mm outside [100, 200]" in short.reason
    tilted = r.fkine([0.0, 0.0, 110.0, 150.0], seeds=4)  # tilts the plate beyond 40°
    assert not tilted.success and tilted.rejected
    assert all(_tilt(m.platform) > 40 for m in tilted.rejected)
    assert "R5 × R6 tilts" in tilted.reason and "beyond its cone of 40°" in tilted.reason
    ok = r.fkine([0.0, 0.0, 120.0, 150.0], seeds=4)  # within: only the modes inside
    assert ok.success and all(_tilt(m.platform) <= 40 for m in ok.modes)
    assert all(_tilt(m.platform) > 40 for m in ok.rejected)


def test_wrist_ik_refuses_a_target_reached_only_outside_the_limits() -> None:
    r = robot(WRIST)
    outside = r.fkine([0.0, 0.0, 95.0, 150.0], seeds=4).rejected[0]  # D9 below its stroke
    q0 = r.home().q
    T = r.mechanism.poses(r.mechanism.assembly(outside.q))[1]["L19"]
    ik = r.ikine(T, q0=q0)
    assert not ik.success and "only outside its joint limits" in ik.reason
    assert "D9 = 95 mm outside [100, 200]" in ik.reason


def test_a_closed_sum_inside_a_tree_branch() -> None:
    from acdm.io.robot_file import load_description
    from acdm.robots.closed import ParallelRobot
    from tests.parallel.helpers import leg_lengths, raw

    src = raw("planar-3rpr")
    data = {**src, "name": "tree-with-a-parallel-branch",
            "expression": "L20 · ((R1 · D2 · R3 + R4 · D5 · R6 + R7 · D8 · R9) · L10 · R11 · "
                          "L12 + R13 · L14)",
            "modules": {**src["modules"], "L20": {"dh": {}}, "R11": {"dh": {}},
                        "L12": {"dh": {"a": 80}}, "R13": {"dh": {}}, "L14": {"dh": {"a": 60}}}}
    r = ParallelRobot(load_description(data))
    assert set(r.end_effectors) == {"L12", "L14"} and r.platforms == ("L10",)
    flat = robot("planar-3rpr")
    T = _planar(195, 120, 0.3)
    values = dict(zip(("D2", "D5", "D8"), leg_lengths("planar-3rpr", T), strict=True))
    values.update(R11=0.5, R13=-0.4)
    res = r.fkine([values[n] for n in r.actuated], seeds=0)
    assert res.success and np.abs(res.platform - T).max() <= 1e-9
    assert np.abs(res.tool["L14"] - pose(rotz(-0.4), [0, 0, 0]) @ pose(np.eye(3), [60, 0, 0])
                  ).max() <= 1e-9
    assert np.abs(res.tool["L12"] - T @ pose(rotz(0.5), [0, 0, 0])
                  @ pose(np.eye(3), [80, 0, 0])).max() <= 1e-9
    mob = r.mobility()
    assert mob.rank is not None and mob.rank.mobility == flat.dof + 2 == mob.grubler.mobility


def test_symbolic_loops_of_two_stages_vanish_at_an_assembly() -> None:
    r = robot("stacked-3rpr")
    res = r.home()
    sym = r.symbolic()
    assert set(sym.platforms) == {"L10", "L20"} and len(sym.legs) == 6
    values = {s: res.q[j] + float(off)
              for s, off, j in zip(sym.symbols, sym.offsets, sym.joints, strict=True)}
    for name, (_, symbols) in sym.platforms.items():
        T = res.platforms[name]
        rpy = (math.atan2(T[2, 1], T[2, 2]), -math.asin(T[2, 0]), math.atan2(T[1, 0], T[0, 0]))
        values.update(zip(symbols, [*T[:3, 3], *rpy], strict=True))
    assert max(abs(float(e.subs(values))) for e in sym.equations) <= 1e-9
