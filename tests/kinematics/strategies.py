"""Hypothesis strategies: random serial chains rich in parallel, intersecting and
coincident axes (axis-aligned directions, zero or integer offsets, right angles)."""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np
from hypothesis import strategies as st

from acdm.exact import Real
from acdm.kinematics import MDH, Chain, Fixed, FixedMatrix, Prismatic, Revolute, Step, pose

ALIGNED = [(1, 0, 0), (0, 1, 0), (0, 0, 1), (-1, 0, 0), (0, -1, 0), (0, 0, -1)]
RIGHT = [0, Real(pi=Fraction(1, 2)), Real(pi=Fraction(-1, 2)), Real(pi=1), math.pi / 2]


@st.composite
def unit_vectors(draw: st.DrawFn) -> tuple[float, float, float]:
    """A unit vector of generic direction (floats)."""
    v = np.array(draw(st.tuples(*[st.floats(-1, 1)] * 3)))
    if np.linalg.norm(v) < 0.2:
        v = np.array([0.3, -0.5, 0.8])
    v = v / np.linalg.norm(v)
    return (float(v[0]), float(v[1]), float(v[2]))


axes = st.one_of(st.sampled_from(ALIGNED), st.sampled_from(ALIGNED), unit_vectors())
lengths = st.one_of(st.just(0), st.integers(-300, 300), st.floats(-500, 500))
angles = st.one_of(st.sampled_from(RIGHT), st.floats(-math.pi, math.pi))
points = st.one_of(st.just((0, 0, 0)), st.tuples(lengths, lengths, lengths))


def _aligned_point(axis: tuple[float, float, float], t: float) -> tuple[float, float, float]:
    return (axis[0] * t, axis[1] * t, axis[2] * t)


fixed_steps = st.one_of(
    st.builds(Fixed, xyz=points, rpy=st.tuples(angles, angles, angles)),
    st.builds(Fixed, xyz=points),
    st.builds(Fixed, rpy=st.tuples(angles, angles, angles)),
    st.builds(lambda xyz, r: FixedMatrix.from_array(pose(xyz, r)), points,
              st.tuples(angles, angles, angles)),
)
joint_steps = st.one_of(
    st.builds(Revolute, axis=axes, point=points),
    st.builds(lambda a, t: Revolute(axis=a, point=_aligned_point(a, t)),
              st.sampled_from(ALIGNED), st.integers(-100, 100)),
    st.builds(Prismatic, axis=axes),
    st.builds(MDH, alpha=angles, a=lengths, theta=angles, d=lengths,
              joint=st.sampled_from(["R", "D"])),
)


@st.composite
def chains(draw: st.DrawFn, min_joints: int = 1, max_joints: int = 8) -> Chain:
    """A serial chain with ``min_joints``–``max_joints`` joints and random fixed steps."""
    steps: list[Step] = []
    for _ in range(draw(st.integers(min_joints, max_joints))):
        steps += draw(st.lists(fixed_steps, max_size=2))
        steps.append(draw(joint_steps))
    steps += draw(st.lists(fixed_steps, max_size=2))
    return Chain(tuple(steps))


def random_q(chain: Chain, seed: int, n: int) -> np.ndarray:
    """``(n, dof)`` joint values: rad in [-π, π] for R, [-500, 500] for D."""
    rng = np.random.default_rng(seed)
    q = rng.uniform(-math.pi, math.pi, (n, chain.dof))
    for j, kind in enumerate(chain.kinds):
        if kind == "D":
            q[:, j] *= 500 / math.pi
    return q
