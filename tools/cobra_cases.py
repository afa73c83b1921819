"""The cases of tools/make_cobra_verdicts.py: tasks of acdm's own (written here) and the
solutions, valid and broken, for them and for the sample tasks. Runs in Timor's
environment (called by make_cobra_verdicts.py)."""

from __future__ import annotations

import itertools
import json
from pathlib import Path
from typing import Any

import numpy as np

RNG = np.random.default_rng(7)
EYE = np.eye(4)
HEADER = {"version": "2022", "author": ["acdm"], "affiliation": ["acdm"],
          "email": ["acdm@example.org"], "date": "2026-12-25", "tags": ["acdm", "unitTest"],
          "timeStepSize": 0.01, "gravity": [0, 0, -9.81]}

QS = np.array([0.0, 0.3, 0.0, 0.6, 0.0, 0.3])
QA = np.array([0.3, 0.6, 0.2, 1.0, -0.4, 0.5])
QB = np.array([-0.2, 0.8, -0.2, 0.9, 0.2, -0.1])
QC = np.array([0.0, 0.4, 0.0, 1.2, 0.0, 0.3])


def pose(T: np.ndarray, **projections: list[float]) -> dict[str, Any]:
    out: dict[str, Any] = {"nominal": np.round(T, 15).tolist()}
    if projections:
        out["toleranceProjection"] = list(projections)
        out["tolerance"] = list(projections.values())
    return out


def write(data: Path, task_id: str, body: dict[str, Any]) -> None:
    path = data / f"{task_id}.json"
    path.parent.mkdir(parents=True, exist_ok=True)
    task = {"header": {"ID": task_id, "taskName": task_id.split("/")[-1], **HEADER},
            "obstacles": [], **body}
    path.write_text(json.dumps(task, indent=1) + "\n", encoding="utf-8")


def durations(points: list[np.ndarray], speed: float = 1.1, acc: float = 4.0) -> list[float]:
    """Per segment: long enough for |dq| ≤ speed and |ddq| ≤ acc (quintic), ≥ 0.5 s, a
    multiple of 0.1 s."""
    out = []
    for a, b in itertools.pairwise(points):
        d = float(np.max(np.abs(b - a)))
        T = max(0.5, 1.875 * d / speed, (5.774 * d / acc) ** 0.5)
        out.append(float(np.ceil(T * 10) / 10))
    return out


def robust(check: Any, q: np.ndarray, n: int = 12, spread: float = 0.03) -> bool:
    """Whether ``check`` holds at q and at n perturbations of it (no borderline case)."""
    return bool(check(q)) and all(check(q + RNG.uniform(-spread, spread, 6)) for _ in range(n))


def find(check: Any, around: np.ndarray, spread: float, tries: int = 4000) -> np.ndarray:
    for _ in range(tries):
        q = np.clip(around + RNG.uniform(-spread, spread, 6), -2.8, 2.8)
        if robust(check, q):
            return q
    raise RuntimeError("no configuration found")


def write_tasks(data: Path, fk: Any) -> None:
    """acdm/goals, acdm/base, acdm/obstacle, acdm/floor, acdm/speed."""
    seg = 1.0
    qB_qC = [QB + (QC - QB) * s for s in (0.0, 0.5, 1.0)]  # quintic midpoint = linear midpoint
    write(data, "acdm/goals", {
        "obstacles": [],
        "constraints": [{"type": "joint", "parts": ["q", "dq", "ddq", "tau"]},
                        {"type": "selfCollisionFree"}, {"type": "allGoalsFulfilled"},
                        {"type": "allGoalsFulfilledInOrder", "order": ["1", "2", "3"]},
                        {"type": "basePlacement", "pose": pose(EYE, r_sph=[0, 0.001])}],
        "goals": [
            {"ID": "1", "type": "at", "goalPose": pose(fk(QA), x=[-0.01, 0.01],
                                                       y=[-0.01, 0.01], z=[-0.02, 0.02],
                                                       Theta_R=[0, 0.05])},
            {"ID": "2", "type": "reach", "goalPose": {
                **pose(fk(QB), r_cyl=[0, 0.01], z=[-0.01, 0.01], N_x=[-0.05, 0.05],
                       N_y=[-0.05, 0.05], N_z=[-0.05, 0.05]),
                "toleranceFrame": ["world"] * 5}},
            {"ID": "3", "type": "pause", "duration": 0.5},
            {"ID": "4", "type": "follow", "trajectory": {
                "pose": [pose(fk(q), r_sph=[0, 0.005], Theta_R=[0, 0.02]) for q in qB_qC],
                "t": [0.0, seg / 2, seg]}},
            {"ID": "5", "type": "at", "goalPose": pose(
                fk(QC) @ _shift(-0.03, 0.0, -0.03), r_sph=[0.03, 0.06], theta=[0.5, 1.1],
                phi_sph=[-0.3, 0.3], phi_cyl=[-0.3, 0.3])},
            {"ID": "6", "type": "returnTo", "returnToGoal": "1"},
            {"ID": "7", "type": "follow", "trajectory": {
                "pose": [pose(fk(QC + (QA - QC) * s), r_sph=[0, 0.005]) for s in (0, .5, 1)]}},
        ]})
    nominal = _shift(0.5, 0.5, 0.0)
    write(data, "acdm/base", {
        "constraints": [{"type": "joint", "parts": ["q", "dq", "tau"]},
                        {"type": "allGoalsFulfilled"},
                        {"type": "basePlacement", "pose": pose(
                            nominal, x=[-0.02, 0.02], y=[-0.02, 0.02], z=[-0.001, 0.001],
                            Theta_R=[0, 0.05])}],
        "goals": [{"ID": "1", "type": "at", "goalPose": pose(nominal @ fk(QA),
                                                             r_sph=[0, 0.1])}]})
    write(data, "acdm/obstacle", {
        "obstacles": [
            {"ID": "box", "name": "box", "collision": [
                {"type": "box", "parameters": {"x": 0.3, "y": 0.3, "z": 0.3},
                 "pose": _shift(-0.55, 0.0, 0.5).tolist()}]},
            {"ID": "post", "collision": [
                {"type": "cylinder", "parameters": {"r": 0.05, "z": 1.0},
                 "pose": _shift(0.0, 0.7, 0.5).tolist()}]},
            {"ID": "ball", "collision": [
                {"type": "sphere", "parameters": {"r": 0.1},
                 "pose": _shift(0.0, -0.7, 0.8).tolist()}]}],
        "constraints": [{"type": "joint", "parts": ["q", "dq", "tau"]},
                        {"type": "selfCollisionFree"}, {"type": "collisionFree"},
                        {"type": "allGoalsFulfilled"}],
        "goals": [{"ID": "1", "type": "reach", "goalPose": pose(fk(QB), r_sph=[0, 0.01],
                                                                 Theta_R=[0, 0.05])}]})
    write(data, "acdm/floor", {
        "obstacles": [{"ID": "stone", "collision": [
            {"type": "sphere", "parameters": {"r": 0.04}, "pose": _shift(0, 0, 0.02).tolist()}]}],
        "constraints": [{"type": "collisionFree"}], "goals": []})
    write(data, "acdm/speed", {
        "constraints": [{"type": "joint", "parts": ["q", "dq"]},
                        {"type": "endEffector", "v_max": 0.3,
                         "pose": pose(EYE, z=[0.2, 5.0])}],
        "goals": [{"ID": "1", "type": "at", "goalPose": pose(fk(QB), r_sph=[0, 0.01]),
                   "constraints": [{"type": "joint", "parts": ["tau"]}]}]})


def _shift(x: float, y: float, z: float) -> np.ndarray:
    T = np.eye(4)
    T[:3, 3] = (x, y, z)
    return T


def build(mk: Any, robot: Any, ik: Any, motion: Any) -> None:
    arm = robot(EYE)

    def fk(q: np.ndarray) -> np.ndarray:
        return np.asarray(arm.robot.fk(q).homogeneous)

    def self_hit(q: np.ndarray) -> bool:
        return bool(arm.robot.has_self_collision(q))

    write_tasks(mk.data, fk)
    _own_cases(mk, motion, self_hit)
    _sample_cases(mk, robot, ik, motion)


def coarse(motion: Any) -> Any:
    """``motion`` sampled every 0.05 s (tasks without a pause goal need no finer steps;
    it keeps the data small)."""
    return lambda points, durations: motion(points, durations, 0.05)


def _hold(q: np.ndarray) -> np.ndarray:
    return q.copy()


def _goals_motion(motion: Any, T12: float = 1.0, pause_drift: bool = False,
                  back_to: np.ndarray | None = None) -> tuple[Any, ...]:
    pts = [QS, QA, QB]
    durs = [1.0, T12]
    if pause_drift:
        pts += [QB + np.array([0, 0, 0, 0.002, 0, 0]), QB]
        durs += [0.3, 0.2]
    else:
        pts += [_hold(QB)]
        durs += [0.5]
    pts += [QC, QA if back_to is None else back_to]
    durs += [1.0, 1.0]
    t, q, dq, ddq, reached = motion(pts, durs)
    r = reached
    k = 1 if not pause_drift else 2
    g2t = {"1": r[1], "2": r[2], "3": r[2 + k], "4": r[3 + k], "5": r[3 + k], "6": r[4 + k],
           "7": r[4 + k]}
    return t, q, dq, ddq, g2t


def _own_cases(mk: Any, motion: Any, self_hit: Any) -> None:
    t, q, dq, ddq, g2t = _goals_motion(motion)
    mk.case("goals_valid", "acdm/goals", EYE, t, q, dq, ddq, g2t, "cyc,qDist_0.5", True)
    mk.case("goals_fulfill", "acdm/goals", EYE, t, q, dq, ddq, g2t, "fulfillN,fulfillP_2",
            True)
    mk.case("goals_follow_late", "acdm/goals", EYE, t, q, dq, ddq,
            {**g2t, "4": round(g2t["4"] - 0.2, 10)}, "fulfillN", False)
    mk.case("goals_order", "acdm/goals", EYE, t, q, dq, ddq,
            {**g2t, "1": g2t["2"], "2": g2t["1"]}, "cyc", False)
    mk.case("goals_base_off", "acdm/goals", _shift(0.0, 0.0, 0.01), t, q, dq, ddq, g2t,
            "cyc", False)
    t, q, dq, ddq, g2t = _goals_motion(motion, pause_drift=True)
    mk.case("goals_pause_moves", "acdm/goals", EYE, t, q, dq, ddq, g2t, "qDist", False)
    t, q, dq, ddq, g2t = _goals_motion(motion, back_to=QA + np.array([0, 0, 0, 0, 0, 0.01]))
    mk.case("goals_return_elsewhere", "acdm/goals", EYE, t, q, dq, ddq, g2t, "fulfillP",
            False)
    t, q, dq, ddq, g2t = prepend(wiggle(QS, 2, 0.05, 10.0, 63), _goals_motion(motion),
                                 _goals_motion(motion)[4])
    # 5 rad/s² against the modules' 2.618: Timor 1.1.1 gives its robots no acceleration
    # limits (the database's are not read), so the part ddq of a joint constraint holds
    mk.case("goals_ddq_unlimited", "acdm/goals", EYE, t, q, dq, ddq, g2t, "linkMechEnergy",
            True)

    _fine, motion = motion, coarse(motion)
    nominal = _shift(0.5, 0.5, 0.0)
    t, q, dq, ddq, r = motion([QS, QA], [2.0])
    for name, base, ok in (("base_valid", nominal @ _shift(0.005, -0.005, 0.0), True),
                           ("base_off", nominal @ _shift(0.05, 0.0, 0.0), False),
                           ("base_turned", nominal @ _rot_z(0.1), False)):
        mk.case(name, "acdm/base", base, t, q, dq, ddq, {"1": r[1]}, "mechEnergy", ok)

    t, q, dq, ddq, r = motion([QS, QB], [2.0])
    mk.case("obstacle_valid", "acdm/obstacle", EYE, t, q, dq, ddq, {"1": r[1]}, "effort", True)
    task = mk.task("acdm/obstacle")
    arm = mk.robot(EYE)

    def obstacle_hit(qq: np.ndarray) -> bool:
        arm.robot.update_configuration(qq)
        return bool(arm.robot.has_collisions(task)) and not arm.robot.has_self_collision(qq)

    qx = find(obstacle_hit, np.array([2.6, 0.9, 0.0, 0.6, 0.0, 0.3]), 0.5)
    pts = [QS, qx, QB]
    t, q, dq, ddq, r = motion(pts, durations(pts))
    mk.case("obstacle_hit", "acdm/obstacle", EYE, t, q, dq, ddq, {"1": r[2]}, "effort", False)
    t, q, dq, ddq, r = motion([QS, QS], [1.0])
    mk.case("floor_base_hit", "acdm/floor", EYE, t, q, dq, ddq, {}, "numJ", False)
    mk.case("floor_base_clear", "acdm/floor", _shift(0.0, 0.0, 0.3), t, q, dq, ddq, {},
            "numJ", True)

    slow = motion([QS, QB], [5.0])
    fast = motion([QS, QB], [1.0])
    for name, (t, q, dq, ddq, r), ok in (("speed_valid", slow, True),
                                         ("speed_too_fast", fast, False)):
        mk.case(name, "acdm/speed", EYE, t, q, dq, ddq, {"1": r[1]}, "mass", ok)

    qsc = find(self_hit, np.array([-0.69, 0.02, -2.7, -0.04, 2.5, -1.24]), 0.15)
    pts = [QS, qsc, QB]
    t, q, dq, ddq, r = motion(pts, durations(pts))
    mk.case("obstacle_self_hit", "acdm/obstacle", EYE, t, q, dq, ddq, {"1": r[2]}, "cyc",
            False)


def wiggle(q0: np.ndarray, joint: int, amp: float, w: float, n: int
           ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """n steps of q0 with joint ``joint`` oscillating as ``amp · sin(w t)``."""
    ts = np.arange(n) * 0.01
    q, dq, ddq = np.tile(q0, (n, 1)), np.zeros((n, 6)), np.zeros((n, 6))
    q[:, joint] += amp * np.sin(w * ts)
    dq[:, joint] = amp * w * np.cos(w * ts)
    ddq[:, joint] = -amp * w * w * np.sin(w * ts)
    return q, dq, ddq


def prepend(head: tuple[np.ndarray, ...], body: tuple[Any, ...], g2t: dict[str, float]
            ) -> tuple[Any, ...]:
    """``head`` (q, dq, ddq) before the motion ``body`` (t, q, dq, ddq), goal times moved."""
    q, dq, ddq = (np.vstack((h, b)) for h, b in zip(head, body[1:4], strict=True))
    shift = head[0].shape[0] * 0.01
    return (np.arange(q.shape[0]) * 0.01, q, dq, ddq,
            {k: round(v + shift, 10) for k, v in g2t.items()})


def _rot_z(a: float) -> np.ndarray:
    T = np.eye(4)
    T[:2, :2] = [[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]]
    return T


def _sample_cases(mk: Any, robot: Any, ik: Any, motion: Any) -> None:
    fine, motion = motion, coarse(motion)
    # simple/Empty: no goals
    t, q, dq, ddq, _ = motion([QS, QS], [1.0])
    mk.case("empty_valid", "simple/Empty", EYE, t, q, dq, ddq, {}, "numJ", True)
    pts = [QS, QS + np.array([1.0, 0, 0, 0, 0, 0])]
    t, q, dq, ddq, _ = motion(pts, [1.2])  # peak speed 1.5625 rad/s > 1.2566
    mk.case("empty_dq", "simple/Empty", EYE, t, q, dq, ddq, {}, "mass", False)

    # simple/PTP_1: goals 1 (at) and 2 (reach) are 1.41 m apart with the tool upright;
    # the IMPROV arm cannot reach both from one base (Timor's IK finds no solution), so
    # every PTP_1 case misses its goals; the broken ones fail a joint limit as well
    base = _shift(1.5, 1.5, 2.75)
    q1, q2 = QA, QB
    pts = [QS, q1, q2]
    t, q, dq, ddq, r = motion(pts, durations(pts))
    g2t = {"1": r[1], "2": r[2]}
    mk.case("ptp1_goals_missed", "simple/PTP_1", base, t, q, dq, ddq, g2t, "cyc", False)
    mk.case("ptp1_goal_absent", "simple/PTP_1", base, t, q, dq, ddq, {"2": r[2]}, "fulfillN",
            False)
    over = q1.copy()
    over[5] = 3.05
    pts_q = [QS, over, q1, q2]
    t, q, dq, ddq, r = motion(pts_q, durations(pts_q))
    mk.case("ptp1_q_limit", "simple/PTP_1", base, t, q, dq, ddq, {"1": r[2], "2": r[3]},
            "qDist", False)
    fast = [round(1.875 * float(np.max(np.abs(b - a))) / 1.5, 2)
            for a, b in itertools.pairwise(pts)]
    t, q, dq, ddq, r = motion(pts, fast)
    if np.max(np.abs(dq)) < 1.2566 * 1.05:
        raise SystemExit("ptp1_dq: not fast enough")
    mk.case("ptp1_dq_limit", "simple/PTP_1", base, t, q, dq, ddq, {"1": r[1], "2": r[2]},
            "cyc", False)
    # a fast small oscillation of the shoulder before the motion: the rotor inertia
    # (gear² · I_m · ddq) alone is 67 N·m at 50 rad/s², with |dq| = 1 rad/s
    body = fine(pts, durations(pts))
    t, q, dq, ddq, g2t_w = prepend(wiggle(QS, 1, 0.02, 50.0, 63), body,
                                   {"1": body[4][1], "2": body[4][2]})
    mk.case("ptp1_tau_limit", "simple/PTP_1", base, t, q, dq, ddq, g2t_w, "mechEnergy", False)

    # simple/PTP_3: three reach goals beside a CNC machine (a mesh), goals 1 and 2 in order
    arm = robot(EYE)
    down = {"r_sph": [0.0, 0.002], "Theta_R": [0.0, 0.004]}
    G1 = np.array([[-1, 0, 0, -0.4], [0, 1, 0, 0], [0, 0, -1, 0.25], [0, 0, 0, 1.0]])
    G2 = np.array([[-1, 0, 0, 0], [0, 1, 0, 0.5], [0, 0, -1, 0.25], [0, 0, 0, 1.0]])
    task = mk.task("simple/PTP_3")

    def clear(qq: np.ndarray) -> bool:
        arm.robot.update_configuration(qq)
        return not arm.robot.has_collisions(task)

    p1 = ik(arm, G1, down, QA, lambda qq: robust(clear, qq, 6, 0.01))
    p2 = ik(arm, G2, down, p1, lambda qq: robust(clear, qq, 6, 0.01))
    if not (clear(p1) and clear(p2)):
        raise SystemExit("PTP_3 goal configurations collide")
    pts = [QS, p1, p2, p1]
    t, q, dq, ddq, r = motion(pts, durations(pts))
    g2t = {"1": r[1], "2": r[2], "3": r[3]}
    mk.case("ptp3_valid", "simple/PTP_3", EYE, t, q, dq, ddq, g2t, "mechEnergy", True)
    pts_o = [QS, p2, p1, p1]
    t, q, dq, ddq, r = motion(pts_o, durations(pts_o))
    mk.case("ptp3_order", "simple/PTP_3", EYE, t, q, dq, ddq, {"2": r[1], "1": r[2], "3": r[3]},
            "cyc", False)

    def machine_hit(qq: np.ndarray) -> bool:
        arm.robot.update_configuration(qq)
        return bool(arm.robot.has_collisions(task)) and not arm.robot.has_self_collision(qq)

    qm = find(machine_hit, p2, 0.9)
    pts_m = [QS, p1, qm, p2, p1]
    t, q, dq, ddq, r = motion(pts_m, durations(pts_m))
    mk.case("ptp3_machine_hit", "simple/PTP_3", EYE, t, q, dq, ddq,
            {"1": r[1], "2": r[3], "3": r[4]}, "effort", False)
    _traj_cases(mk, robot, ik)


def _traj_cases(mk: Any, robot: Any, ik: Any) -> None:
    """simple/traj_1: follow 1000 poses along a 0.5 m line (1 mm, 0.001 rad), untimed.
    The motion visits every third pose (0.5 mm apart at most from any pose)."""
    base = _shift(-0.25, 0.1, 0.0)
    arm = robot(base)
    xs = np.linspace(0.0, -0.5, 1000)[::3]
    xs = np.append(xs, -0.5) if xs[-1] != -0.5 else xs
    tight = {"r_sph": [0.0, 1e-6], "Theta_R": [0.0, 1e-6]}
    qs = [ik(arm, _shift(xs[0], 0.5, 0.5), tight, np.zeros(6))]
    for x in xs[1:]:
        qs.append(ik(arm, _shift(x, 0.5, 0.5), tight, qs[-1]))
    q = np.array(qs)
    t = np.round(np.arange(q.shape[0]) * 0.01, 10)
    dq = np.gradient(q, t, axis=0)
    ddq = np.gradient(dq, t, axis=0)
    mk.case("traj_valid", "simple/traj_1", base, t, q, dq, ddq, {"1": float(t[-1])}, "qDist",
            True)
    # a path missed (a gap in the motion) cannot be frozen: Timor 1.1.1 fails with a
    # TypeError computing the torques of a task whose untimed follow goal is missed
    # (Follow.get_time_range_goal with no duration); the same motion 5 times faster
    # still follows the path but over the joint speed limit
    fast = np.round(t / 5, 10)
    mk.case("traj_fast", "simple/traj_1", base, fast, q, dq * 5, ddq * 25,
            {"1": float(fast[-1])}, "qDist", False)
