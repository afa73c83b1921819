"""Pose errors: rotation vectors at every angle, and the twist they define."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from acdm.ik.error import masked_errors, pose_error, rotation_vector
from acdm.kinematics import rot_axis, trans
from tests.kinematics.strategies import unit_vectors


@settings(max_examples=300)
@given(unit_vectors(), st.one_of(st.floats(0, np.pi), st.sampled_from(
    [0.0, 1e-12, 1e-8, np.pi / 2, 2 * np.pi / 3, np.pi - 1e-6, np.pi - 1e-10, np.pi])))
def test_rotation_vector_inverts_rot_axis(axis: tuple[float, float, float], angle: float) -> None:
    k = np.array(axis)
    w = rotation_vector(rot_axis(k, angle)[None])[0]
    if angle < np.pi - 1e-6:
        np.testing.assert_allclose(w, angle * k, atol=1e-9)
    else:  # at π the sign of the axis is arbitrary
        assert abs(np.linalg.norm(w) - angle) < 1e-9
        assert abs(abs(w @ k) - angle) < 1e-6
    # exp of the vector gives the rotation back
    if np.linalg.norm(w) > 0:
        back = rot_axis(w / np.linalg.norm(w), np.linalg.norm(w))
        np.testing.assert_allclose(back[:3, :3], rot_axis(k, angle)[:3, :3], atol=1e-9)
    else:
        assert angle < 1e-150  # norm() underflows for tinier vectors


def test_small_angles_keep_full_relative_precision() -> None:
    k = np.array([0.0, 0.6, 0.8])
    w = rotation_vector(rot_axis(k, 1e-9)[None])[0]
    np.testing.assert_allclose(w, 1e-9 * k, rtol=1e-6)


def test_pose_error_and_mask() -> None:
    T = np.eye(4)[None]
    target = (trans(3, 4, 12) @ rot_axis((0, 0, 1), 0.25))[None]
    e = pose_error(T, target)
    np.testing.assert_allclose(e[0], [3, 4, 12, 0, 0, 0.25], atol=1e-15)
    ep, er = masked_errors(e, np.array([1, 1, 0, 0, 0, 1.0]))
    assert ep[0] == 5.0 and abs(er[0] - 0.25) < 1e-15
    ep, er = masked_errors(e, np.array([0, 0, 0, 1, 1, 0.0]))
    assert ep[0] == 0.0 and er[0] == 0.0
