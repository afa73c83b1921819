"""Reusable pydantic field types for user files (catalogs and robot files).

Numbers that are angles or lengths accept a YAML/JSON number or a string read by
the safe reader :func:`acdm.exact.parse_real` (``pi/2``, ``-3*pi/4``, ``90 deg``,
``420``) and become exact :class:`~acdm.exact.Real` values. Other numbers (masses,
torques) accept numbers only: a string is an error, never silently converted.
``true``/``false`` and non-finite numbers are errors everywhere.

>>> from pydantic import TypeAdapter
>>> TypeAdapter(AngleField).validate_python("90 deg")
Real('pi/2')
>>> PoseSpec.model_validate({"xyz": [0, 0, 420], "rpy": [0, "pi/2", 0]}).to_pose().rpy[1]
Real('pi/2')
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable
from dataclasses import dataclass
from fractions import Fraction
from typing import Annotated

from pydantic import BaseModel, ConfigDict, PlainValidator
from pydantic_core import PydanticCustomError

from acdm.catalog.types import LENGTH_UNITS, Pose, Vec3, metres_per
from acdm.errors import ParseError, quote
from acdm.exact import Real, input_problem, parse_input

__all__ = [
    "AngleField",
    "AngleRangeField",
    "AngleVec3",
    "ExactField",
    "ExactVec3",
    "FiniteFloat",
    "LengthField",
    "LengthRangeField",
    "LengthVec3",
    "LinearSpeed",
    "LinearSpeedField",
    "NameField",
    "NonNegativeFloat",
    "NonNegativeLengthField",
    "PoseSpec",
    "PositiveFloat",
    "PositiveInt",
    "PositiveLengthField",
    "PositiveLengthVec3",
    "RotarySpeedField",
    "StrictModel",
    "SurfaceCodeField",
    "read_exact",
    "read_float",
]

_SYNTAX = ("numbers and pi with + - * / and parentheses, e.g. 420, 0.5, pi/2, -3*pi/4")


def field_error(message: str) -> PydanticCustomError:
    """A pydantic error carrying ``message`` verbatim (type ``acdm_value``)."""
    return PydanticCustomError("acdm_value", "{message}", {"message": message})


def _shown(value: object) -> str:
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "true/false"
    if isinstance(value, str):
        return f"the string {value[:60]!r}"
    if isinstance(value, list | tuple):
        return "a list"
    if isinstance(value, dict):
        return "a mapping"
    return repr(value)[:60]


def read_exact(value: object, *, angle: bool = False, what: str = "a number") -> Real:
    """Read a number or a safe-reader expression as an exact real (pydantic error on bad input).

    >>> read_exact("2pi/3"), read_exact(0.25), read_exact("45 deg", angle=True)
    (Real('2*pi/3'), Real('1/4'), Real('pi/4'))
    """
    if isinstance(value, Real):
        return value
    if isinstance(value, float) and not math.isfinite(value):
        raise field_error(f"expected {what}, got the non-finite {quote(value)}")
    if isinstance(value, int | Fraction | float) and not isinstance(value, bool):
        problem = input_problem(value)
        if problem is not None:
            raise field_error(f"expected {what}, {problem}")
        return Real(value) if not isinstance(value, float) else Real.of(value)
    if isinstance(value, str):
        try:
            return parse_input(value, angle=angle)
        except ParseError as exc:
            units = "; a unit deg, ° or rad may follow (no unit: rad)" if angle else ""
            raise field_error(f"cannot read {value[:60]!r} as {what}: {exc.message} "
                              f"(column {exc.column}); write {_SYNTAX}{units}") from None
    raise field_error(f"expected {what}, got {_shown(value)}")


def read_float(value: object, *, what: str = "a number") -> float:
    """Read a YAML/JSON number (not a string, not true/false) as a finite float."""
    if isinstance(value, int | float) and not isinstance(value, bool):
        problem = input_problem(value)
        if problem is None:
            return float(value)
        if isinstance(value, float) and not math.isfinite(value):
            problem = f"got the non-finite {value!r}"
        raise field_error(f"expected {what}, {problem}")
    raise field_error(f"expected {what}, got {_shown(value)}")


def _checked(read: Callable[[object], Real], test: Callable[[Real], bool], rule: str
             ) -> Callable[[object], Real]:
    def validate(value: object) -> Real:
        result = read(value)
        if not test(result):
            raise field_error(f"must be {rule}, got {result}")
        return result
    return validate


def _angle(value: object) -> Real:
    return read_exact(value, angle=True, what="an angle")


def _length(value: object) -> Real:
    return read_exact(value, what="a length")


def _exact(value: object) -> Real:
    return read_exact(value)


_positive_length = _checked(_length, lambda r: r > 0, "a positive length")
_non_negative_length = _checked(_length, lambda r: r >= 0, "a length ≥ 0")


def _sequence(read: Callable[[object], Real], n: int, names: str
              ) -> Callable[[object], tuple[Real, ...]]:
    def validate(value: object) -> tuple[Real, ...]:
        if not isinstance(value, list | tuple) or len(value) != n:
            count = f" of {len(value)}" if isinstance(value, list | tuple) else ""
            raise field_error(f"expected a list of {n} values {names}, got {_shown(value)}"
                              f"{count}")
        out = []
        for i, item in enumerate(value):
            try:
                out.append(read(item))
            except PydanticCustomError as exc:
                raise field_error(f"item {i + 1} of {names}: {exc.message()}") from None
        return tuple(out)
    return validate


def _ordered(read: Callable[[object], Real]) -> Callable[[object], tuple[Real, ...]]:
    pair = _sequence(read, 2, "[lower, upper]")

    def validate(value: object) -> tuple[Real, ...]:
        lower, upper = pair(value)
        if lower > upper:
            raise field_error(f"lower limit {lower} is above upper limit {upper}")
        return lower, upper
    return validate


def _positive_float(value: object) -> float:
    number = read_float(value, what="a positive number")
    if number <= 0:
        raise field_error(f"must be a positive number, got {quote(number)}")
    return number


def _non_negative_float(value: object) -> float:
    number = read_float(value, what="a number ≥ 0")
    if number < 0:
        raise field_error(f"must be a number ≥ 0, got {quote(number)}")
    return number


def _positive_int(value: object) -> int:
    if isinstance(value, int) and not isinstance(value, bool) and value > 0:
        return value
    raise field_error(f"expected a positive integer, got {_shown(value)}")


def _surface_code(value: object) -> int:
    if isinstance(value, str) and value.isascii() and value.isdigit() and len(value) < 10:
        return int(value)  # JSON keys are strings
    if isinstance(value, int) and not isinstance(value, bool) and value >= 0:
        return value
    raise field_error(f"a surface code must be an integer ≥ 0, got {_shown(value)}")


_NAME = re.compile(r"[A-Za-z][A-Za-z0-9_\-]{0,63}")


def _name(value: object) -> str:
    if isinstance(value, str) and _NAME.fullmatch(value):
        return value
    raise field_error(f"a name must start with a letter and hold only letters, digits, "
                      f"'_' and '-' (at most 64 characters), got {_shown(value)}")


_ROTARY_UNITS = {"rpm": Real(pi=Fraction(1, 30)), "rad/s": Real(1),
                 "deg/s": Real(pi=Fraction(1, 180)), "°/s": Real(pi=Fraction(1, 180))}
_SPEED = re.compile(r"\s*(.*?)\s*(rpm|rad/s|deg/s|°/s|mm/s|cm/s|m/s)\s*")


def _rotary_speed(value: object) -> float:
    number, unit = value, "rad/s"
    if isinstance(value, str) and (m := _SPEED.fullmatch(value)):
        number, unit = m.group(1), m.group(2)
        if unit not in _ROTARY_UNITS:
            raise field_error(f"{quote(unit)} is a linear speed; a rotary speed takes rpm, "
                              "rad/s or deg/s")
    speed = float(read_exact(number, what="a speed (rpm, rad/s or deg/s; bare: rad/s)")
                  * _ROTARY_UNITS[unit])
    if speed <= 0:
        raise field_error(f"a speed must be positive, got {quote(value)}")
    return speed


@dataclass(frozen=True)
class LinearSpeed:
    """A linear speed as written: ``value`` in ``unit`` (``None``: file length unit per s)."""

    value: float
    unit: str | None = None

    def per_second(self, length_unit: str) -> float:
        """The speed in ``length_unit`` per second.

        >>> LinearSpeed(0.5, "m/s").per_second("mm")
        500.0
        """
        if self.unit is None:
            return self.value
        return self.value * float(metres_per(self.unit.removesuffix("/s"))
                                  / metres_per(length_unit))


def _linear_speed(value: object) -> LinearSpeed:
    number: object = value
    unit: str | None = None
    if isinstance(value, str) and (m := _SPEED.fullmatch(value)):
        number, unit = m.group(1), m.group(2)
        if unit.removesuffix("/s") not in LENGTH_UNITS:
            raise field_error(f"{quote(unit)} is a rotary speed; a linear speed takes mm/s, "
                              "cm/s or m/s (bare: length unit per second)")
    speed = float(read_exact(number, what="a speed (mm/s, cm/s or m/s; bare: length unit/s)"))
    if speed <= 0:
        raise field_error(f"a speed must be positive, got {quote(value)}")
    return LinearSpeed(speed, unit)


#: An angle in rad (exact): a number or ``pi/2``, ``-45 deg``, ``30°``, ``1.2 rad``.
AngleField = Annotated[Real, PlainValidator(_angle)]
#: A length in the file's length unit (exact).
LengthField = Annotated[Real, PlainValidator(_length)]
#: A length > 0.
PositiveLengthField = Annotated[Real, PlainValidator(_positive_length)]
#: A length ≥ 0.
NonNegativeLengthField = Annotated[Real, PlainValidator(_non_negative_length)]
#: A plain exact number (no unit), e.g. an axis component.
ExactField = Annotated[Real, PlainValidator(_exact)]
#: ``[x, y, z]`` lengths.
LengthVec3 = Annotated[Vec3, PlainValidator(_sequence(_length, 3, "[x, y, z]"))]
#: ``[x, y, z]`` positive lengths (sizes).
PositiveLengthVec3 = Annotated[Vec3, PlainValidator(_sequence(_positive_length, 3,
                                                              "[x, y, z]"))]
#: ``[roll, pitch, yaw]`` angles.
AngleVec3 = Annotated[Vec3, PlainValidator(_sequence(_angle, 3, "[roll, pitch, yaw]"))]
#: ``[x, y, z]`` plain numbers.
ExactVec3 = Annotated[Vec3, PlainValidator(_sequence(_exact, 3, "[x, y, z]"))]
#: ``[lower, upper]`` angles, lower ≤ upper.
AngleRangeField = Annotated[tuple[Real, Real], PlainValidator(_ordered(_angle))]
#: ``[lower, upper]`` lengths, lower ≤ upper.
LengthRangeField = Annotated[tuple[Real, Real], PlainValidator(_ordered(_length))]
#: A finite number (not a string).
FiniteFloat = Annotated[float, PlainValidator(read_float)]
#: A number > 0 (not a string).
PositiveFloat = Annotated[float, PlainValidator(_positive_float)]
#: A number ≥ 0 (not a string).
NonNegativeFloat = Annotated[float, PlainValidator(_non_negative_float)]
#: An integer > 0.
PositiveInt = Annotated[int, PlainValidator(_positive_int)]
#: A surface code: an integer ≥ 0 (or, as a JSON key, its decimal string).
SurfaceCodeField = Annotated[int, PlainValidator(_surface_code)]
#: A module or type name: a letter, then letters, digits, ``_`` or ``-``.
NameField = Annotated[str, PlainValidator(_name)]
#: A rotary speed in rad/s: ``35 rpm``, ``3.1 rad/s``, ``180 deg/s`` or a number (rad/s).
RotarySpeedField = Annotated[float, PlainValidator(_rotary_speed)]
#: A linear speed: ``0.5 m/s``, ``500 mm/s`` or a number (length unit per second).
LinearSpeedField = Annotated[LinearSpeed, PlainValidator(_linear_speed)]

_ZERO3: Vec3 = (Real(0), Real(0), Real(0))


class StrictModel(BaseModel):
    """Base of file schemas: unknown keys are errors, instances are frozen."""

    model_config = ConfigDict(extra="forbid", frozen=True)


class PoseSpec(StrictModel):
    """``{xyz: [x, y, z], rpy: [roll, pitch, yaw]}``; both optional (default zeros).

    Lengths in the file's length unit, angles in rad unless a unit is written;
    ``R = Rz(yaw)·Ry(pitch)·Rx(roll)``.
    """

    xyz: LengthVec3 = _ZERO3
    rpy: AngleVec3 = _ZERO3

    def to_pose(self) -> Pose:
        """The exact :class:`~acdm.catalog.types.Pose`."""
        return Pose(self.xyz, self.rpy)
