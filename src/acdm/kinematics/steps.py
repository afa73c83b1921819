"""The pieces of a serial chain: frozen, hashable data, evaluated by :func:`step_matrix`.

Each step is a transform from the frame before it to the frame after it, in the
robot's length unit and rad, expressed in the frame before it. Joint steps take one
joint value ``q`` (rad for R, length unit for D).

>>> step_matrix(Fixed(xyz=(0, 0, 420)), None)[:3, 3].tolist()
[0.0, 0.0, 420.0]
>>> step_matrix(Prismatic(axis=(1, 0, 0)), 2.5)[:3, 3].tolist()
[2.5, 0.0, 0.0]
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Literal, TypeAlias

import numpy as np
from numpy.typing import ArrayLike

from acdm.errors import ModelError, quote
from acdm.kinematics.backend import NUMPY, Backend, Scalar, is_scalar
from acdm.kinematics.transforms import is_rotation, mdh, pose, rot_axis, trans

__all__ = [
    "MDH",
    "Fixed",
    "FixedMatrix",
    "JointKind",
    "Prismatic",
    "Revolute",
    "Step",
    "joint_kind",
    "step_matrix",
]

JointKind: TypeAlias = Literal["R", "D"]
Vec3: TypeAlias = tuple[Scalar, Scalar, Scalar]

AXIS_TOL = 1e-9
"""A joint axis must have norm 1 within this (numpy evaluation re-normalises it)."""


def _scalar(value: object, what: str) -> Scalar:
    if isinstance(value, np.floating | np.integer):
        value = value.item()
    if not is_scalar(value):
        raise ModelError(f"{what} must be a number, got {quote(value)}")
    if not math.isfinite(float(value)):
        raise ModelError(f"{what} must be finite, got {quote(value)}")
    return value


def _vec3(value: object, what: str) -> Vec3:
    if isinstance(value, str) or not isinstance(value, Sequence | np.ndarray):
        raise ModelError(f"{what} must be 3 numbers, got {quote(value)}")
    items = list(value)
    if len(items) != 3:
        raise ModelError(f"{what} must be 3 numbers, got {len(items)}")
    x, y, z = (_scalar(v, f"{what}[{i}]") for i, v in enumerate(items))
    return (x, y, z)


def _unit_axis(value: object, what: str) -> Vec3:
    axis = _vec3(value, what)
    norm = math.sqrt(sum(float(v) ** 2 for v in axis))
    if abs(norm - 1.0) > AXIS_TOL:
        raise ModelError(f"{what} must be a unit vector, got {quote(axis)} with norm {norm:.12g}")
    return axis


@dataclass(frozen=True)
class Fixed:
    """A constant pose ``trans(xyz) · rpy(rpy)`` (length unit; fixed-axis roll-pitch-yaw, rad)."""

    xyz: Vec3 = (0, 0, 0)
    rpy: Vec3 = (0, 0, 0)

    def __post_init__(self) -> None:
        object.__setattr__(self, "xyz", _vec3(self.xyz, "Fixed.xyz"))
        object.__setattr__(self, "rpy", _vec3(self.rpy, "Fixed.rpy"))


@dataclass(frozen=True)
class FixedMatrix:
    """A constant numeric rigid transform, stored as a 4×4 tuple of floats.

    Its rotation part must be orthonormal to 1e-9 and its last row ``0 0 0 1``.
    """

    matrix: tuple[tuple[float, ...], ...]

    def __post_init__(self) -> None:
        try:
            M = np.array(self.matrix, dtype=np.float64)
        except (TypeError, ValueError):
            raise ModelError(
                f"FixedMatrix.matrix must be 4×4 numbers, got {quote(self.matrix)}") from None
        if M.shape != (4, 4) or not np.all(np.isfinite(M)):
            raise ModelError(f"FixedMatrix.matrix must be 4×4 finite numbers, got shape {M.shape}")
        if not np.array_equal(M[3], [0.0, 0.0, 0.0, 1.0]) or not is_rotation(M, tol=1e-9):
            raise ModelError("FixedMatrix.matrix must be a rigid transform: orthonormal rotation "
                             "(to 1e-9, det +1) and last row 0 0 0 1")
        object.__setattr__(self, "matrix", tuple(tuple(float(v) for v in row) for row in M))

    @classmethod
    def from_array(cls, T: ArrayLike) -> FixedMatrix:
        """A step from a 4×4 array.

        >>> FixedMatrix.from_array(np.eye(4)).matrix[3]
        (0.0, 0.0, 0.0, 1.0)
        """
        return cls(tuple(tuple(row) for row in np.asarray(T, dtype=np.float64).tolist()))


@dataclass(frozen=True)
class Revolute:
    """Rotation by ``q`` (rad) about the line through ``point`` with unit direction ``axis``."""

    axis: Vec3 = (0, 0, 1)
    point: Vec3 = (0, 0, 0)

    def __post_init__(self) -> None:
        object.__setattr__(self, "axis", _unit_axis(self.axis, "Revolute.axis"))
        object.__setattr__(self, "point", _vec3(self.point, "Revolute.point"))


@dataclass(frozen=True)
class Prismatic:
    """Translation by ``q · axis`` (length unit) along the unit direction ``axis``."""

    axis: Vec3 = (0, 0, 1)

    def __post_init__(self) -> None:
        object.__setattr__(self, "axis", _unit_axis(self.axis, "Prismatic.axis"))


@dataclass(frozen=True)
class MDH:
    """A modified (Craig) D-H link: ``RotX(alpha)·TransX(a)·RotZ(theta)·TransZ(d)``.

    For ``joint="R"`` the joint value adds to ``theta`` (which is then the offset), for
    ``"D"`` to ``d``; ``None`` makes a constant link. Angles rad, lengths length unit.
    """

    alpha: Scalar
    a: Scalar
    theta: Scalar
    d: Scalar
    joint: JointKind | None = "R"

    def __post_init__(self) -> None:
        for name in ("alpha", "a", "theta", "d"):
            object.__setattr__(self, name, _scalar(getattr(self, name), f"MDH.{name}"))
        if self.joint not in ("R", "D", None):
            raise ModelError(f"MDH.joint must be 'R', 'D' or None, got {quote(self.joint)}")


Step: TypeAlias = Fixed | FixedMatrix | Revolute | Prismatic | MDH
STEP_TYPES = (Fixed, FixedMatrix, Revolute, Prismatic, MDH)


def joint_kind(step: Step) -> JointKind | None:
    """``"R"``, ``"D"`` or ``None`` (a constant step).

    >>> joint_kind(Revolute()), joint_kind(MDH(0, 0, 0, 1, joint="D")), joint_kind(Fixed())
    ('R', 'D', None)
    """
    if isinstance(step, Revolute):
        return "R"
    if isinstance(step, Prismatic):
        return "D"
    if isinstance(step, MDH):
        return step.joint
    return None


def step_matrix(step: Step, q: Any, backend: Backend = NUMPY) -> Any:
    """The transform of one step at joint value ``q``.

    Args:
        step: The step.
        q: Joint value (rad for R, length unit for D): a float, an ``(N,)`` array
            (numpy; gives ``(N, 4, 4)``) or a sympy expression. Ignored by constant steps.
        backend: :data:`~acdm.kinematics.backend.NUMPY` or ``SYMPY``.

    Raises:
        ModelError: ``q`` is ``None`` for a joint step.

    >>> import sympy
    >>> from acdm.kinematics.backend import SYMPY
    >>> step_matrix(MDH(0, 0, 0, 420), sympy.Symbol("q"), SYMPY)[2, 3]
    420
    """
    b = backend
    kind = joint_kind(step)
    if kind is not None and q is None:
        raise ModelError(f"{type(step).__name__} is a joint step and needs a joint value")
    if isinstance(step, Fixed):
        return pose(step.xyz, step.rpy, b)
    if isinstance(step, FixedMatrix):
        return b.matrix(step.matrix)
    if isinstance(step, Revolute):
        return rot_axis(step.axis, q, b, point=step.point)
    if isinstance(step, Prismatic):
        k = [b.const(v) for v in step.axis]
        if not b.exact:
            norm = math.sqrt(sum(float(v) ** 2 for v in k))
            k = [v / norm for v in k]
        q = b.const(q)
        return trans(k[0] * q, k[1] * q, k[2] * q, b)
    if isinstance(step, MDH):
        theta, d = b.const(step.theta), b.const(step.d)
        if kind == "R":
            theta = theta + b.const(q)
        elif kind == "D":
            d = d + b.const(q)
        return mdh(step.alpha, step.a, theta, d, b)
    valid = ", ".join(t.__name__ for t in STEP_TYPES)
    raise ModelError(f"not a chain step: {quote(step)} (valid: {valid})")
