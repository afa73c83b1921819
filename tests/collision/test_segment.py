"""The path check is sound: never "free" where a dense sampling of the segment finds a
collision; and it is useful: most segments whose samples are all free are proven free."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import acdm
from acdm.catalog.parts import Shape, translation
from acdm.description.obstacles import Obstacle
from acdm.errors import ModelError
from acdm.robot import Robot

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def load(name: str) -> Robot:
    robot = acdm.load(EXAMPLES / f"{name}.yaml")
    assert isinstance(robot, Robot)
    return robot


@pytest.mark.parametrize("name, obstacle", [("improv-6dof", False), ("primitives-5dof", False),
                                            ("paper-6dof", True)])
def test_never_free_where_samples_collide(name: str, obstacle: bool) -> None:
    robot = load(name)
    extra = [Obstacle("post", Shape("cylinder", (60.0, 2000.0), translation(450, 0, 0)), "mm")]
    cm = robot.collision_model(extra if obstacle else ())
    rng = np.random.default_rng(11)
    lo, hi = robot.qlim
    Q = rng.uniform(lo, hi, (600, robot.dof))
    starts = Q[~cm.collides(Q)]
    s = np.linspace(0.0, 1.0, 400)[:, None]
    counts = {"free": 0, "hit": 0, "free_samples": 0}
    for k, qa in enumerate(starts[:40]):  # short steps, and long ones to a random end
        qb = (np.clip(qa + rng.normal(size=robot.dof) * 0.6, lo, hi) if k % 2 else
              rng.uniform(lo, hi))
        samples = np.ascontiguousarray(qa + s * (qb - qa))
        sampled_hit = bool(cm.collides(samples).any())
        proven = cm.segment_free(qa, qb)
        if sampled_hit:
            counts["hit"] += 1
            assert not proven, f"free but a sample collides: {qa.tolist()} -> {qb.tolist()}"
        else:
            counts["free_samples"] += 1
            counts["free"] += proven
    assert counts["hit"] >= 3  # the test sees colliding segments
    assert counts["free"] >= 0.6 * counts["free_samples"] > 0


def test_a_segment_through_an_obstacle_is_not_free() -> None:
    """A thin plate across the tool's path: turning the base by ±0.5 rad sweeps the tool
    through it while both ends are clear."""
    robot = load("paper-6dof")
    rng = np.random.default_rng(2)
    lo, hi = robot.qlim
    for q in rng.uniform(lo, hi, (200, 6)):
        tool = robot.fkine(q)[:3, 3]
        if np.hypot(tool[0], tool[1]) > 400 and not robot.in_collision(q):
            break
    u = np.array([tool[0], tool[1], 0.0]) / np.hypot(tool[0], tool[1])
    T = np.eye(4)
    T[:3, :3] = np.column_stack([u, [-u[1], u[0], 0.0], [0.0, 0.0, 1.0]])
    T[:3, 3] = tool
    plate = Obstacle("plate", Shape("box", (200.0, 4.0, 200.0), T), "mm")
    cm = robot.collision_model([plate])
    turn = np.array([0.5, 0, 0, 0, 0, 0])
    qa, qb = q - turn, q + turn
    assert not cm.collides(np.stack([qa, qb])).any() and cm.collides(q[None])[0]
    assert not cm.segment_free(qa, qb)
    assert cm.segment_free(qb, qb + turn * 0.1)


def test_bad_input_is_refused() -> None:
    cm = load("paper-6dof").collision_model()
    with pytest.raises(ModelError, match="two joint vectors"):
        cm.segment_free(np.zeros((2, 6)), np.zeros(6))
    with pytest.raises(ModelError, match="clearance"):
        cm.segment_free(np.zeros(6), np.zeros(6), clearance=0.0)
    with pytest.raises(ModelError, match="6 joint values"):
        cm.segment_free(np.zeros(5), np.zeros(6))
