"""Target poses from text: RPY, quaternions in both orders, matrices, clear errors."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from acdm.errors import AcdmWarning, ModelError, ParseError
from acdm.io.pose_input import parse_numbers, pose_from_text, quaternion_matrix
from acdm.kinematics import is_rotation, rot_axis, rotx, roty, rotz
from tests.kinematics.strategies import unit_vectors


def _text(values) -> str:  # type: ignore[no-untyped-def]
    """Numbers as text, rounded to 1e-15 (the exact reader refuses magnitudes or
    denominators beyond 1e300, e.g. ``1e-300``)."""
    return " ".join(repr(round(float(v), 15) + 0.0) for v in values)


@given(st.tuples(*[st.floats(-math.pi, math.pi)] * 3))
def test_rpy_is_rz_ry_rx(angles: tuple[float, float, float]) -> None:
    roll, pitch, yaw = angles
    T = pose_from_text(xyz="1 2 3", rpy=_text(angles))
    np.testing.assert_allclose(T, np.diag([1.0, 1, 1, 1]) @ _translation(1, 2, 3)
                               @ rotz(yaw) @ roty(pitch) @ rotx(roll), atol=1e-14)


def _translation(x: float, y: float, z: float) -> np.ndarray:
    T = np.eye(4)
    T[:3, 3] = [x, y, z]
    return T


@given(unit_vectors(), st.floats(-math.pi, math.pi))
def test_quaternion_orders_agree_with_axis_angle(axis: tuple[float, float, float],
                                                  angle: float) -> None:
    k = np.array(axis)
    w, (x, y, z) = math.cos(angle / 2), math.sin(angle / 2) * k
    a = pose_from_text(xyz="0 0 0", quat=_text([w, x, y, z]), quat_order="wxyz")
    b = pose_from_text(xyz="0 0 0", quat=_text([x, y, z, w]), quat_order="xyzw")
    np.testing.assert_allclose(a, b, atol=1e-15)
    np.testing.assert_allclose(a[:3, :3], rot_axis(k, angle)[:3, :3], atol=1e-12)


def test_exact_expressions_and_degrees() -> None:
    a = pose_from_text(xyz="0, -111, 1394", rpy="0, pi/2, -pi/4")
    b = pose_from_text(xyz="0 -111 1394", rpy="0 90 -45", degrees=True)
    c = pose_from_text(xyz="0 -111 1394", rpy="0 90deg -0.7853981633974483rad", degrees=True)
    np.testing.assert_allclose(a, b, atol=1e-15)
    np.testing.assert_allclose(a, c, atol=1e-15)
    assert pose_from_text(xyz="0 0 0")[:3, :3].tolist() == np.eye(3).tolist()


def test_non_unit_quaternion_is_normalised_with_a_warning() -> None:
    with pytest.warns(AcdmWarning, match="normalised"):
        T = pose_from_text(xyz="0 0 0", quat="2 0 0 2")
    np.testing.assert_allclose(T[:3, :3], rotz(math.pi / 2)[:3, :3], atol=1e-15)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        quaternion_matrix([1.0, 0.0, 0.0, 0.0])  # unit: no warning
    with pytest.raises(ModelError, match="norm"):
        pose_from_text(xyz="0 0 0", quat="0 0 0 0")
    with pytest.raises(ModelError, match="order"):
        quaternion_matrix([1.0, 0, 0, 0], "zyxw")


def test_matrix_input() -> None:
    R = rot_axis((0.6, 0.0, 0.8), 0.7)
    R[:3, 3] = [10, 20, 30]
    text = "; ".join(" ".join(repr(float(v)) for v in row) for row in R)
    np.testing.assert_allclose(pose_from_text(matrix=text), R, atol=1e-15)
    rounded = "; ".join(" ".join(f"{v:.7f}" for v in row) for row in R)
    with pytest.warns(AcdmWarning, match="re-orthonormalised"):
        T = pose_from_text(matrix=rounded)
    assert is_rotation(T, tol=1e-12)
    np.testing.assert_allclose(T, R, atol=1e-6)


@pytest.mark.parametrize(("kwargs", "error", "match"), [
    ({"xyz": "1 2"}, ParseError, "needs 3 numbers, got 2"),
    ({"xyz": "1 2 3", "rpy": "0 0 0 0"}, ParseError, "needs 3 numbers, got 4"),
    ({"xyz": "1 2 3", "quat": "1 0 0"}, ParseError, "needs 4 numbers"),
    ({"matrix": "1 0 0 0"}, ParseError, "needs 16 numbers"),
    ({"xyz": "1 two 3"}, ParseError, "value 2 \\('two'\\) is not a number"),
    ({"xyz": "1 2 3", "rpy": "0 0 cos(1)"}, ParseError, "value 3"),
    ({"rpy": "0 0 0"}, ModelError, "needs a position"),
    ({"xyz": "0 0 0", "rpy": "0 0 0", "quat": "1 0 0 0"}, ModelError, "rotation once"),
    ({"xyz": "0 0 0", "matrix": " ".join(["0"] * 16)}, ModelError, "not both"),
    ({"matrix": "2 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1"}, ModelError, "not a rotation"),
    ({"matrix": "1 0 0 0 0 1 0 0 0 0 -1 0 0 0 0 1"}, ModelError, "det"),
    ({"matrix": "1 0 0 0 0 1 0 0 0 0 1 0 0 0 1 1"}, ModelError, "last row"),
])
def test_bad_text(kwargs: dict[str, str], error: type[Exception], match: str) -> None:
    with pytest.raises(error, match=match):
        pose_from_text(**kwargs)


def test_parse_error_points_at_the_bad_value() -> None:
    with pytest.raises(ParseError) as info:
        parse_numbers("1, 2, x3", 3, "--xyz")
    assert info.value.line == 1 and info.value.column == 7
    assert "^" in str(info.value)
