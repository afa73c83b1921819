"""Reusable field types for user files (acdm.catalog.fields)."""

from __future__ import annotations

import math
from fractions import Fraction

import pydantic
import pytest
from hypothesis import given
from hypothesis import strategies as st

from acdm.catalog import Pose
from acdm.catalog.fields import (
    AngleField,
    AngleRangeField,
    LengthField,
    LinearSpeed,
    LinearSpeedField,
    NameField,
    PoseSpec,
    PositiveFloat,
    PositiveLengthField,
    RotarySpeedField,
    SurfaceCodeField,
)
from acdm.exact import Real


def adapter(tp: object) -> pydantic.TypeAdapter[object]:
    return pydantic.TypeAdapter(tp)


def invalid(tp: object, value: object) -> str:
    with pytest.raises(pydantic.ValidationError) as info:
        adapter(tp).validate_python(value)
    return str(info.value.errors()[0]["msg"])


@pytest.mark.parametrize(("value", "expected"), [
    (0, Real()), (1.5, Real(Fraction(3, 2))), ("pi/2", Real(pi=Fraction(1, 2))),
    ("-pi/4", Real(pi=Fraction(-1, 4))), ("90 deg", Real(pi=Fraction(1, 2))),
    ("30°", Real(pi=Fraction(1, 6))), ("1 rad", Real(1)), (Real(pi=1), Real(pi=1)),
])
def test_angle_field(value: object, expected: Real) -> None:
    assert adapter(AngleField).validate_python(value) == expected


@pytest.mark.parametrize(("value", "fragment"), [
    (True, "true/false"), (None, "null"), ([1], "a list"), (math.nan, "non-finite"),
    ("cos(1)", "unknown name 'cos'"), ("1 +", "column 4"), ("pi*pi", "not exact"),
])
def test_angle_field_errors(value: object, fragment: str) -> None:
    assert fragment in invalid(AngleField, value)


def test_length_fields() -> None:
    assert adapter(LengthField).validate_python("420") == 420
    assert adapter(LengthField).validate_python(-3) == -3
    assert "only allowed in an angle" in invalid(LengthField, "90 deg")
    assert "positive length" in invalid(PositiveLengthField, 0)
    assert adapter(PositiveLengthField).validate_python("1/2") == Fraction(1, 2)


def test_range_field() -> None:
    assert adapter(AngleRangeField).validate_python(["-170 deg", "170 deg"]) == (
        Real(pi=Fraction(-17, 18)), Real(pi=Fraction(17, 18)))
    assert "lower limit 1 is above upper limit -1" in invalid(AngleRangeField, [1, -1])
    assert "list of 2 values" in invalid(AngleRangeField, [1, 2, 3])


def test_numbers_are_not_read_from_strings() -> None:
    assert adapter(PositiveFloat).validate_python(3) == 3.0
    assert "the string '13'" in invalid(PositiveFloat, "13")
    assert "true/false" in invalid(PositiveFloat, True)
    assert "positive" in invalid(PositiveFloat, -1.0)
    assert "got the non-finite inf" in invalid(PositiveFloat, math.inf)


@pytest.mark.parametrize(("value", "rad_per_s"), [
    ("30 rpm", math.pi), ("30rpm", math.pi), ("3.1 rad/s", 3.1), ("180 deg/s", math.pi),
    ("90 °/s", math.pi / 2), (2.5, 2.5), ("2pi", 2 * math.pi), ("pi/2 rad/s", math.pi / 2),
])
def test_rotary_speed(value: object, rad_per_s: float) -> None:
    assert adapter(RotarySpeedField).validate_python(value) == pytest.approx(rad_per_s,
                                                                             rel=1e-15)


@pytest.mark.parametrize(("value", "fragment"), [
    ("1 m/s", "linear speed"), ("fast", "unknown name 'fast'"), (0, "positive"),
    ("-3 rpm", "positive"), ("3 rpms", "unknown name 'rpms'"),
])
def test_rotary_speed_errors(value: object, fragment: str) -> None:
    assert fragment in invalid(RotarySpeedField, value)


def test_linear_speed() -> None:
    speed = adapter(LinearSpeedField).validate_python("0.5 m/s")
    assert speed == LinearSpeed(0.5, "m/s")
    assert speed.per_second("mm") == 500.0 and speed.per_second("m") == 0.5
    bare = adapter(LinearSpeedField).validate_python(20)
    assert bare.per_second("cm") == 20.0
    assert adapter(LinearSpeedField).validate_python("250 mm/s").per_second("cm") == 25.0
    assert "rotary speed" in invalid(LinearSpeedField, "30 rpm")


def test_surface_code_and_name() -> None:
    assert adapter(SurfaceCodeField).validate_python(2) == 2
    assert adapter(SurfaceCodeField).validate_python("12") == 12  # a JSON key
    for bad in (-1, True, "x", "1.5", 1.0):
        assert "surface code" in invalid(SurfaceCodeField, bad)
    assert adapter(NameField).validate_python("Type-4_b") == "Type-4_b"
    for bad in ("4Type", "a b", "", 3, "x" * 65):
        assert "a name must" in invalid(NameField, bad)


def test_pose_spec() -> None:
    spec = PoseSpec.model_validate({"xyz": [90, 0, "270"], "rpy": [0, "pi/2", "-90 deg"]})
    assert spec.to_pose() == Pose((90, 0, 270), (0, Real(pi=Fraction(1, 2)),
                                                 Real(pi=Fraction(-1, 2))))
    assert PoseSpec.model_validate({}).to_pose() == Pose()
    with pytest.raises(pydantic.ValidationError, match="item 2 of"):
        PoseSpec.model_validate({"rpy": [0, "x", 0]})
    with pytest.raises(pydantic.ValidationError, match="list of 3 values"):
        PoseSpec.model_validate({"xyz": [0, 0]})
    with pytest.raises(pydantic.ValidationError, match="Extra inputs"):
        PoseSpec.model_validate({"xyz": [0, 0, 0], "quat": [1, 0, 0, 0]})


@given(st.fractions(-10**6, 10**6, max_denominator=1000), st.integers(-720, 720))
def test_angle_values_are_exact(f: Fraction, degrees: int) -> None:
    a = adapter(AngleField)
    assert a.validate_python(f"{f}*pi") == Real(pi=f)
    assert a.validate_python(f"{degrees} deg") == Real(pi=Fraction(degrees, 180))
