"""Plan, time and cost one motion of the IMPROV arm through goals around a pillar, as a
CoBRA task solver would, and check the sampled motion against the real pillar."""

from __future__ import annotations

from pathlib import Path

import numpy as np

import acdm
from acdm.catalog.parts import Shape, translation
from acdm.description.obstacles import Obstacle
from acdm.dynamics import rne
from acdm.motion import MotionLimits, MotionSamples, parse_cost, plan_through, time_parameterise
from acdm.motion.drives import drives_of
from acdm.motion.planning import collision_free, segment_is_free

ROOT = Path(__file__).resolve().parents[2]


def _pillar(grow_mm: float) -> Obstacle:
    size = (300 + 2 * grow_mm, 300 + 2 * grow_mm, 1400 + 2 * grow_mm)
    return Obstacle("pillar", Shape("box", size, translation(650, 0, 700)), "mm")


def test_goals_around_a_pillar_planned_timed_and_costed() -> None:
    robot = acdm.load(ROOT / "examples" / "improv-6dof.yaml")
    grown = robot.collision_model((_pillar(15.0),))
    real = robot.collision_model((_pillar(0.0),))

    free, free_real = collision_free(grown), collision_free(real)

    goals = np.array([[-1.2, 1.2, 0.0, 0.8, 0.0, 0.5], [1.2, 1.2, 0.0, 0.8, 0.0, 0.5],
                      [0.0, 0.3, 0.0, 0.3, 0.0, 0.0]])
    drives = drives_of(robot.description)
    limits = MotionLimits.from_joint_limits(robot.limits,
                                            acceleration=drives.max_acceleration)
    paths = plan_through(goals, limits.lower, limits.upper, free, seed=2)
    assert paths[0].planner == "RRTConnect"

    def torques(q: np.ndarray, dq: np.ndarray, ddq: np.ndarray) -> np.ndarray:
        return np.asarray(rne(robot.bodies, q, dq, ddq))

    dt = 0.01
    motion = time_parameterise([p.waypoints for p in paths], limits, dt, tau=torques,
                               drives=drives, is_free=free, pauses=0.1)
    assert motion.check.ok
    for seg, goal in zip(motion.segments, goals[1:], strict=True):
        assert np.allclose(motion.q[seg.end], goal)
    # the sampled motion, and the straight joint steps between its samples, miss the pillar
    assert all(segment_is_free(a, b, free_real, 2e-3)
               for a, b in zip(motion.q[:-1], motion.q[1:], strict=True))
    assert motion.tau is not None and motion.tau_drive is not None
    tau_drive = drives.torques(motion.tau, motion.dq, motion.ddq)
    assert np.allclose(tau_drive, motion.tau_drive)
    assert np.all(np.abs(tau_drive) <= limits.torque)
    samples = MotionSamples(t=motion.t, q=motion.q, dq=motion.dq, tau_link=motion.tau,
                            tau_drive=tau_drive, joints=robot.dof,
                            modules=len(robot.description.instances))
    cost = parse_cost("cyc,mechEnergy_0.01,qDist_0.1")
    values = cost.values(samples)
    assert values["cyc"] == motion.duration
    assert values["qDist"] >= sum(np.abs(np.diff(goals, axis=0)).sum(axis=1)) - 1e-9
    assert values["mechEnergy"] > 0
    assert cost.evaluate(samples) == (values["cyc"] + 0.01 * values["mechEnergy"]
                                      + 0.1 * values["qDist"])
