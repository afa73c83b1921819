"""Poses inside a tolerance (acdm.tasks.targets): every pose candidate_poses proposes is
accepted, for random tolerances of every projection family, in the nominal and the
world frame, with intervals that contain the nominal and ones that exclude it."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from acdm.tasks.targets import candidate_poses, orientation_free
from acdm.tasks.tolerance import PROJECTIONS, Frame, Projection, ToleratedPose

Interval = tuple[float, float]
#: The narrowest interval drawn (m or rad): thinner regions may legitimately yield fewer
#: proposals than asked for.
WIDTH = 0.05


@st.composite
def intervals(draw: st.DrawFn, name: str, within: Interval | None = None) -> Interval:
    """An interval inside ``within`` (default: the projection's own span, infinite ends
    replaced by ±2 m), at least :data:`WIDTH` wide; it may exclude 0."""
    lo, hi = within or PROJECTIONS[name]
    lo, hi = max(lo, -2.0), min(hi, 2.0)
    a = draw(st.floats(lo, hi - WIDTH))
    b = draw(st.floats(a + WIDTH, hi))
    return a, b


@st.composite
def translations(draw: st.DrawFn) -> dict[str, Interval]:
    family = draw(st.sampled_from([("x", "y", "z"), ("r_cyl", "phi_cyl", "z"),
                                   ("r_sph", "theta", "phi_sph")]))
    names = draw(st.lists(st.sampled_from(family), min_size=1, max_size=3, unique=True))
    return {n: draw(intervals(n)) for n in names}


@st.composite
def rotations(draw: st.DrawFn) -> dict[str, Interval]:
    kind = draw(st.sampled_from(["none", "Theta_R", "N", "N+Theta_R"]))
    out: dict[str, Interval] = {}
    if kind in ("N", "N+Theta_R"):  # a box that lies inside the ball of radius π
        names = draw(st.lists(st.sampled_from(["N_x", "N_y", "N_z"]), min_size=1,
                              max_size=3, unique=True))
        out = {n: draw(intervals(n, (-1.5, 1.5))) for n in names}
    if kind == "Theta_R":
        out["Theta_R"] = draw(intervals("Theta_R"))
    if kind == "N+Theta_R":  # a bound every rotation vector of the box keeps
        out["Theta_R"] = (0.0, draw(st.floats(2.7, math.pi)))
    return out


@st.composite
def nominals(draw: st.DrawFn) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3] = Rotation.from_rotvec(draw(st.lists(st.floats(-3, 3), min_size=3,
                                                   max_size=3))).as_matrix()
    T[:3, 3] = draw(st.lists(st.floats(-1, 1), min_size=3, max_size=3))
    return T


@st.composite
def tolerances(draw: st.DrawFn) -> ToleratedPose:
    frame: Frame = draw(st.sampled_from(["nominal", "world"]))
    projections = {**draw(translations()), **draw(rotations())}
    rows = tuple(tuple(float(v) for v in r) for r in draw(nominals()))
    return ToleratedPose(rows, tuple(Projection(k, lo, hi, frame)
                                     for k, (lo, hi) in projections.items()))


@settings(max_examples=200, deadline=None)
@given(tolerances(), st.integers(0, 2**31), st.integers(1, 4))
def test_every_candidate_is_accepted(pose: ToleratedPose, seed: int, count: int) -> None:
    poses = candidate_poses(pose, np.random.default_rng(seed), count)
    assert len(poses) == count
    for T in poses:
        assert pose.accepts(T), pose.violated(T)
        assert np.allclose(T[:3, :3] @ T[:3, :3].T, np.eye(3)) and np.array_equal(
            T[3], [0, 0, 0, 1])
    nominal = pose.matrix()
    if pose.accepts(nominal):  # the nominal first, when the tolerance takes it
        assert np.array_equal(poses[0], nominal)


@settings(max_examples=50, deadline=None)
@given(tolerances(), st.integers(0, 2**31))
def test_the_candidates_are_distinct(pose: ToleratedPose, seed: int) -> None:
    poses = candidate_poses(pose, np.random.default_rng(seed), 4)
    assert not any(np.array_equal(a, b) for i, a in enumerate(poses) for b in poses[i + 1:])


def test_no_pose_when_the_region_is_empty() -> None:
    empty = ToleratedPose.of(np.eye(4), {"r_sph": (0.0, 0.1), "x": (0.3, 0.4)})
    assert candidate_poses(empty, np.random.default_rng(0), 3) == []


@settings(max_examples=100, deadline=None)
@given(tolerances(), st.lists(st.floats(-3, 3), min_size=3, max_size=3))
def test_a_free_orientation_takes_every_rotation(pose: ToleratedPose, turn: list[float]
                                                 ) -> None:
    """Where orientation_free holds, an accepted pose turned in any way about its own
    position is still accepted."""
    T = candidate_poses(pose, np.random.default_rng(0), 1)[0]
    turned = T.copy()
    turned[:3, :3] = T[:3, :3] @ Rotation.from_rotvec(turn).as_matrix()
    assert pose.accepts(turned) or not orientation_free(pose)


def test_orientation_free() -> None:
    T = np.eye(4)
    assert orientation_free(ToleratedPose.of(T, {}))
    assert orientation_free(ToleratedPose.of(T, {"x": (-0.1, 0.1), "r_sph": (0, 1)}))
    for name in ("Theta_R", "N_x", "N_y", "N_z"):
        pose = ToleratedPose.of(T, {"x": (-0.1, 0.1), name: (0.0, 0.3)})
        assert not orientation_free(pose)
        half_turn = T.copy()
        axis = np.array([1.0, 1.0, 1.0]) / math.sqrt(3.0)
        half_turn[:3, :3] = Rotation.from_rotvec(math.pi * axis).as_matrix()
        assert pose.accepts(T) and not pose.accepts(half_turn)
