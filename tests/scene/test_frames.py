"""Every step frame of the scene comes from the compiled chain: equal to the compiled FK
of the chain up to that frame and to the robot's tool pose to 1e-12, and to the
generic chain FK to rounding."""

from __future__ import annotations

from functools import cache
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import acdm
from acdm.errors import ModelError
from acdm.kinematics import Chain
from acdm.kinematics.chain import fk_all
from acdm.kinematics.compiled import compile_chain, step_offsets
from acdm.kinematics.shapes import PlacedShape
from acdm.robots.serial import Robot
from acdm.scene.frames import BranchFrames, shape_poses, step_frames
from acdm.scene.robot import robot_scene
from tests.kinematics.strategies import chains, random_q

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
#: Serial robots and a tree; boxes, CoBRA meshes, explicit D-H, a linear axis.
NAMES = ("arm-6dof", "improv-6dof", "paper-6dof", "torso-two-arms", "scara-4dof",
         "primitives-5dof", "redundant-7dof")


@cache
def _robot(name: str) -> Robot:
    robot = acdm.load(EXAMPLES / f"{name}.yaml")
    assert isinstance(robot, Robot)
    return robot


def _q(robot: Robot, seed: int) -> np.ndarray:
    """Joint values inside the joint ranges (both ends included)."""
    lo, hi = (np.array(v, dtype=np.float64) for v in robot.qlim)
    lo, hi = np.maximum(lo, -np.pi), np.minimum(hi, np.pi)
    return np.random.default_rng(seed).uniform(lo, hi)


@settings(max_examples=40, deadline=None)
@given(st.sampled_from(NAMES), st.integers(0, 2**32 - 1))
def test_shapes_are_where_the_compiled_chain_puts_them(name: str, seed: int) -> None:
    robot = _robot(name)
    q = _q(robot, seed)
    scene = robot_scene(robot, q)
    visual = robot.shape_model.visual()
    assert [s.placed for s in scene.shapes] == list(visual) and visual
    for s in scene.shapes:
        chain = robot.model.chain(s.placed.branch)
        prefix = compile_chain(Chain(chain.steps[:s.placed.frame]))  # the compiled FK
        q_branch = q[list(robot.model.joints(s.placed.branch))][:prefix.n]
        expected = prefix.end(q_branch) @ s.placed.shape.matrix()
        assert np.abs(s.pose - expected).max() <= 1e-12
    frames = step_frames(robot.model, q)
    for b, F in enumerate(frames):  # the last frame is the tool pose of the FK kernels
        tool = robot.fkine(q, b, check_limits="ignore")
        assert np.abs(F[-1] - tool).max() <= 1e-12
        assert np.abs(scene.frames[-len(frames) + b] - tool).max() <= 1e-12


@settings(max_examples=40, deadline=None)
@given(chains(), st.integers(0, 2**32 - 1))
def test_step_frames_equal_the_generic_fk_of_every_step(chain: Chain, seed: int) -> None:
    q = random_q(chain, seed, 1)[0]
    frames = BranchFrames(compile_chain(chain), *step_offsets(chain)).at(q)
    ref = fk_all(chain, q)
    assert frames.shape == ref.shape == (len(chain.steps) + 1, 4, 4)
    size = max(1.0, float(np.abs(ref[:, :3, 3]).max()))
    assert np.abs(frames[:, :3, 3] - ref[:, :3, 3]).max() <= 1e-12 * size
    assert np.abs(frames[:, :3, :3] - ref[:, :3, :3]).max() <= 1e-12
    end = compile_chain(chain).end(q)
    assert np.abs(frames[-1] - end).max() <= 1e-12 * size


def test_a_shape_on_no_branch_is_refused() -> None:
    robot = _robot("arm-6dof")
    shape = robot.shape_model.visual()[0]
    stray = PlacedShape(shape.shape, "visual", shape.instance, shape.module_type, shape.body,
                        shape.link, shape.segment, shape.moving, -1, -1)
    with pytest.raises(ModelError, match="on no branch"):
        shape_poses(robot.model, [stray], np.zeros(6))
    good = shape_poses(robot.model, [shape], np.zeros(6))
    assert np.array_equal(good[0], robot_scene(robot).shapes[0].pose)
