"""Poses of module frames: a translation and fixed-axis roll-pitch-yaw, exact.

A pose maps coordinates in the posed frame to its parent frame, ``p_parent = R·p +
xyz`` with ``R = Rz(yaw) · Ry(pitch) · Rx(roll)``; lengths in the owner's length unit,
angles in rad. (Split from :mod:`acdm.catalog.types`, which re-exports these names.)
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction
from typing import TYPE_CHECKING

from acdm.errors import CatalogError
from acdm.exact import Real, RealLike

if TYPE_CHECKING:
    import numpy as np
    import numpy.typing as npt

__all__ = ["Pose", "Vec3", "matrix_to_rpy"]

Vec3 = tuple[Real, Real, Real]

def _fail(message: str, name: str = "") -> CatalogError:
    return CatalogError(message, path="<catalog>", key_path=("modules", name) if name else ())


def _vec3(values: Sequence[RealLike], what: str) -> Vec3:
    if len(values) != 3:
        raise _fail(f"{what} needs 3 values, got {len(values)}")
    try:
        x, y, z = (Real.of(v) for v in values)
    except (TypeError, ValueError) as exc:
        raise _fail(f"{what}: {exc}") from None
    return x, y, z


_ZERO3: Vec3 = (Real(0), Real(0), Real(0))


def matrix_to_rpy(R: npt.NDArray[np.float64]) -> tuple[float, float, float]:
    """Fixed-axis roll, pitch, yaw of a rotation (``R = Rz(y)·Ry(p)·Rx(r)``), accurate
    also at and near gimbal lock (roll is taken from the rotation left after yaw and
    pitch, so the three angles rebuild ``R`` to rounding).

    >>> import numpy as np
    >>> R = Pose((0, 0, 0), (0.3, 1.5707963267948966, -1.0)).as_matrix()[:3, :3]
    >>> r, p, y = matrix_to_rpy(R)
    >>> bool(np.allclose(Pose((0, 0, 0), (r, p, y)).as_matrix()[:3, :3], R, atol=1e-15))
    True
    """
    import numpy as np

    cp = math.hypot(float(R[0, 0]), float(R[1, 0]))
    pitch = math.atan2(-float(R[2, 0]), cp)
    yaw = math.atan2(float(R[1, 0]), float(R[0, 0])) if cp > 1e-300 else 0.0
    cy, sy, c, s = math.cos(yaw), math.sin(yaw), math.cos(pitch), math.sin(pitch)
    Rzy = np.array([[cy * c, -sy, cy * s], [sy * c, cy, sy * s], [-s, 0.0, c]])
    M = Rzy.T @ R
    roll = math.atan2(float(M[2, 1]), float(M[1, 1]))
    return roll, pitch, yaw


def _angle(value: float) -> Real:
    """An angle (rad) as an exact value; within 1e-15 of a multiple of π/2 it is taken
    as that multiple (the float a quarter turn is written as)."""
    quarter = round(value / (math.pi / 2))
    if abs(value - quarter * math.pi / 2) < 1e-15:
        return Real(pi=Fraction(quarter, 2))
    return Real.of(value)


@dataclass(frozen=True)
class Pose:
    """A rigid placement: translation ``xyz``, then fixed-axis roll-pitch-yaw ``rpy``.

    The rotation is ``R = Rz(yaw) · Ry(pitch) · Rx(roll)``; the transform maps
    coordinates in the posed frame to the parent frame: ``p_parent = R·p + xyz``.

    Attributes:
        xyz: Origin of the posed frame in the parent frame (length unit), exact.
        rpy: Roll, pitch, yaw (rad), exact.

    >>> Pose((0, 0, 293), (0, 0, 0)).as_matrix()[:3, 3].tolist()
    [0.0, 0.0, 293.0]
    """

    xyz: Vec3 = _ZERO3
    rpy: Vec3 = _ZERO3

    def __post_init__(self) -> None:
        object.__setattr__(self, "xyz", _vec3(self.xyz, "pose xyz"))
        object.__setattr__(self, "rpy", _vec3(self.rpy, "pose rpy"))

    def as_matrix(self) -> npt.NDArray[np.float64]:
        """The 4×4 homogeneous transform (floats)."""
        import numpy as np

        roll, pitch, yaw = (float(a) for a in self.rpy)
        cr, sr, cp, sp, cy, sy = (math.cos(roll), math.sin(roll), math.cos(pitch),
                                  math.sin(pitch), math.cos(yaw), math.sin(yaw))
        out = np.eye(4)
        out[:3, :3] = [[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                       [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                       [-sp, cp * sr, cp * cr]]
        out[:3, 3] = [float(v) for v in self.xyz]
        return out

    @classmethod
    def from_matrix(cls, T: npt.ArrayLike) -> Pose:
        """The pose of a 4×4 rigid transform (floats, taken as the decimals they print as).

        >>> import numpy as np
        >>> p = Pose.from_matrix(Pose((1, 2, 3), (0.1, 1.5707963267948966, -0.4)).as_matrix())
        >>> bool(np.allclose(p.as_matrix()[:3, :3], Pose((0, 0, 0), (0.1, np.pi / 2, -0.4))
        ...      .as_matrix()[:3, :3], atol=1e-15)), [float(v) for v in p.xyz]
        (True, [1.0, 2.0, 3.0])
        """
        import numpy as np

        M = np.asarray(T, dtype=np.float64)
        r, p, y = matrix_to_rpy(M[:3, :3])
        return cls(tuple(Real.of(float(v)) for v in M[:3, 3]),  # type: ignore[arg-type]
                   (_angle(r), _angle(p), _angle(y)))

    def scaled(self, factor: Fraction) -> Pose:
        """The same pose with the translation multiplied by ``factor`` (unit change)."""
        x, y, z = self.xyz
        return Pose((x * factor, y * factor, z * factor), self.rpy)
