"""Tolerated poses: the projections against their definitions; a nominal pose accepts
itself; world-frame tolerances turn with the nominal pose."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from acdm.tasks.tolerance import PROJECTIONS, Projection, ToleratedPose

vectors = st.lists(st.floats(-1, 1, allow_nan=False), min_size=3, max_size=3)


def _pose(rotvec: list[float], p: list[float]) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3] = Rotation.from_rotvec(rotvec).as_matrix()
    T[:3, 3] = p
    return T


@settings(max_examples=50)
@given(vectors, vectors, vectors, vectors)
def test_projections_of_the_deviation(r0: list[float], p0: list[float], r1: list[float],
                                      p1: list[float]) -> None:
    N, T = _pose(r0, p0), _pose(r1, p1)
    every = ToleratedPose.of(N, {k: PROJECTIONS[k] for k in PROJECTIONS})
    assert every.accepts(T) and every.accepts(N)  # the widest intervals accept anything
    values = dict(zip(PROJECTIONS, every.values(T), strict=True))
    delta = np.linalg.inv(N) @ T
    x, y, z = delta[:3, 3]
    assert np.allclose([values["x"], values["y"], values["z"]], [x, y, z], atol=1e-12)
    assert math.isclose(values["r_sph"], math.sqrt(x * x + y * y + z * z), abs_tol=1e-12)
    assert math.isclose(values["r_cyl"], math.hypot(x, y), abs_tol=1e-12)
    angle = Rotation.from_matrix(delta[:3, :3]).magnitude()
    assert math.isclose(values["Theta_R"], angle, abs_tol=1e-9)
    if math.sqrt(x * x + y * y + z * z) > 1e-6:
        back = values["r_sph"] * np.array([
            math.sin(values["theta"]) * math.cos(values["phi_sph"]),
            math.sin(values["theta"]) * math.sin(values["phi_sph"]), math.cos(values["theta"])])
        assert np.allclose(back, [x, y, z], atol=1e-9)
    tight = ToleratedPose.of(N, {"r_sph": (0.0, 1e-9), "Theta_R": (0.0, 1e-9)})
    assert tight.accepts(N)
    assert tight.accepts(T) == (np.linalg.norm([x, y, z]) <= 1e-9 and angle <= 1e-9)


def test_world_frame_turns_with_the_nominal_pose() -> None:
    N = _pose([0, 0, math.pi / 2], [1, 2, 3])  # nominal x axis = world y axis
    T = N.copy()
    T[:3, 3] += [0.0, 0.05, 0.0]  # 5 cm along world y = nominal x
    nominal = ToleratedPose(tuple(map(tuple, N)), (Projection("x", 0.04, 0.06),))
    world = ToleratedPose(tuple(map(tuple, N)), (Projection("y", 0.04, 0.06, "world"),))
    assert nominal.accepts(T) and world.accepts(T)
    assert nominal.violated(N) == ("x",)
