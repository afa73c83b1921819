"""Target poses written as text (for ``acdm ik``): position plus a rotation given as
roll-pitch-yaw angles, a quaternion, or a whole 4×4 matrix.

Numbers are separated by spaces, commas or semicolons; each is read by the safe reader
:func:`acdm.exact.parse_real`, so ``pi/2`` and ``-3*pi/4`` work (no spaces inside one
number). Angles are rad unless ``degrees=True`` or the value carries its own unit
(``90deg``, ``90°``, ``1.2rad``).

- RPY: fixed-axis roll-pitch-yaw, ``R = Rz(yaw)·Ry(pitch)·Rx(roll)``, given in the
  order ``roll pitch yaw``.
- Quaternion: order ``wxyz`` (scalar first) or ``xyzw`` (scalar last), named by the
  caller. A quaternion whose norm differs from 1 by more than :data:`UNIT_TOL` is
  normalised with an :class:`~acdm.errors.AcdmWarning`; one of norm below
  :data:`ZERO_NORM` is rejected.
- Matrix: 16 numbers, row by row; the last row must be ``0 0 0 1``. A rotation part
  off orthonormal by at most :data:`MATRIX_TOL` (``max |RᵀR − I|``, e.g. from rounded
  decimals) is replaced by the nearest rotation, with a warning when the change is
  above :data:`UNIT_TOL`; more than that, or a reflection, is rejected.

>>> pose_from_text(xyz="0 -111 1394", rpy="0 0 0")[:3, 3].tolist()
[0.0, -111.0, 1394.0]
>>> bool(np.allclose(pose_from_text(xyz="0 0 0", rpy="0 0 90", degrees=True)[:2, :2],
...                  [[0, -1], [1, 0]]))
True
"""

from __future__ import annotations

import math
import re
import warnings

import numpy as np
from numpy.typing import NDArray

from acdm.errors import AcdmWarning, ModelError, ParseError, quote
from acdm.exact import parse_input
from acdm.kinematics.transforms import rpy as rpy_matrix

__all__ = [
    "MATRIX_TOL",
    "QUAT_ORDERS",
    "UNIT_TOL",
    "ZERO_NORM",
    "parse_numbers",
    "pose_from_text",
    "quaternion_matrix",
]

QUAT_ORDERS = ("wxyz", "xyzw")
UNIT_TOL = 1e-9
ZERO_NORM = 1e-12
MATRIX_TOL = 1e-6
_TOKEN = re.compile(r"[^\s,;]+")
_UNIT = re.compile(r"(deg|°|rad)\s*$")


def parse_numbers(text: str, count: int, what: str, *, angle: bool = False,
                  degrees: bool = False) -> list[float]:
    """Exactly ``count`` numbers from ``text``.

    Args:
        text: The numbers, separated by spaces, commas or semicolons.
        count: How many are needed.
        what: Name used in messages (e.g. ``"--rpy"``).
        angle: The numbers are angles (a unit may follow each; result in rad).
        degrees: Angles without their own unit are degrees.

    Raises:
        ParseError: a value that is not a number (with its column), or the wrong count.

    >>> parse_numbers("pi/2, 0 1", 3, "--xyz")
    [1.5707963267948966, 0.0, 1.0]
    >>> parse_numbers("1 2", 3, "--xyz")
    Traceback (most recent call last):
    ...
    acdm.errors.ParseError: --xyz needs 3 numbers, got 2: '1 2'
    expected one of: 3 numbers separated by spaces or commas
    """
    if not isinstance(text, str):
        raise ModelError(f"{what} must be text, got {type(text).__name__}")
    tokens = list(_TOKEN.finditer(text))
    if len(tokens) != count:
        raise ParseError(f"{what} needs {count} numbers, got {len(tokens)}: {quote(text)}",
                         expected=(f"{count} numbers separated by spaces or commas",))
    values = []
    for k, m in enumerate(tokens):
        item = m.group(0)
        try:
            v = float(parse_input(item, angle=angle))
        except ParseError as exc:
            raise ParseError(f"{what} value {k + 1} ({quote(item)}) is not a number: {exc.message}",
                             source=text, line=1, column=m.start() + 1 + (exc.column or 1) - 1,
                             expected=exc.expected) from None
        if angle and degrees and not _UNIT.search(item):
            v = math.radians(v)
        values.append(v)
    return values


def quaternion_matrix(quat: list[float], order: str = "wxyz") -> NDArray[np.float64]:
    """The 3×3 rotation of a quaternion (normalised, see the module text).

    Raises:
        ModelError: an unknown order or a (near) zero quaternion.

    >>> quaternion_matrix([0.0, 0.0, 0.0, 1.0], "xyzw").round(12).tolist()
    [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]
    """
    if order not in QUAT_ORDERS:
        raise ModelError(f"quaternion order must be one of {', '.join(QUAT_ORDERS)}, got "
                         f"{quote(order)}")
    if len(quat) != 4:
        raise ModelError(f"a quaternion has 4 numbers, got {len(quat)}")
    w, x, y, z = quat if order == "wxyz" else (quat[3], quat[0], quat[1], quat[2])
    norm = math.sqrt(w * w + x * x + y * y + z * z)
    if not math.isfinite(norm) or norm < ZERO_NORM:
        raise ModelError(f"quaternion {quat} ({order}) has norm {norm:.3g}: it is no rotation")
    if abs(norm - 1.0) > UNIT_TOL:
        warnings.warn(f"quaternion {quat} ({order}) has norm {norm:.12g}, not 1: normalised",
                      AcdmWarning, stacklevel=2)
    w, x, y, z = w / norm, x / norm, y / norm, z / norm
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ])


def _matrix(text: str) -> NDArray[np.float64]:
    M = np.array(parse_numbers(text, 16, "--matrix"), dtype=np.float64).reshape(4, 4)
    if not np.array_equal(M[3], [0.0, 0.0, 0.0, 1.0]):
        raise ModelError(f"--matrix: the last row must be 0 0 0 1, got {M[3].tolist()}")
    R = M[:3, :3]
    dev = float(np.abs(R.T @ R - np.eye(3)).max())
    det = float(np.linalg.det(R))
    if dev > MATRIX_TOL or det <= 0:
        raise ModelError(f"--matrix: the rotation part is not a rotation (max |RᵀR − I| = "
                         f"{dev:.3g}, det = {det:.6g}); it must be orthonormal to "
                         f"{MATRIX_TOL:g} with det +1")
    U, _, Vt = np.linalg.svd(R)
    nearest = U @ Vt
    change = float(np.abs(nearest - R).max())
    if change > UNIT_TOL:
        warnings.warn(f"--matrix: rotation part re-orthonormalised (entries changed by up to "
                      f"{change:.3g})", AcdmWarning, stacklevel=3)
    M[:3, :3] = nearest
    return M


def pose_from_text(*, xyz: str | None = None, rpy: str | None = None,
                   quat: str | None = None, quat_order: str = "wxyz",
                   matrix: str | None = None, degrees: bool = False) -> NDArray[np.float64]:
    """A 4×4 pose from text: ``matrix`` alone, or ``xyz`` with ``rpy`` or ``quat``.

    ``xyz`` alone gives the identity rotation (useful with a position-only mask).

    Args:
        xyz: Position, 3 numbers (length unit).
        rpy: Roll, pitch, yaw (rad, or degrees with ``degrees=True``).
        quat: Quaternion, 4 numbers in ``quat_order``.
        quat_order: ``"wxyz"`` or ``"xyzw"``.
        matrix: 16 numbers, row by row.
        degrees: RPY angles without a unit are degrees.

    Raises:
        ParseError: text that is not numbers, or the wrong count.
        ModelError: a combination of inputs that does not define one pose, a
            non-rotation matrix, a zero quaternion.
    """
    if matrix is not None:
        if xyz is not None or rpy is not None or quat is not None:
            raise ModelError("give either a matrix, or a position with rpy or a quaternion, "
                             "not both")
        return _matrix(matrix)
    if xyz is None:
        raise ModelError("a target pose needs a position (xyz) or a 4×4 matrix")
    if rpy is not None and quat is not None:
        raise ModelError("give the rotation once: rpy or a quaternion, not both")
    T = np.eye(4)
    T[:3, 3] = parse_numbers(xyz, 3, "--xyz")
    if rpy is not None:
        roll, pitch, yaw = parse_numbers(rpy, 3, "--rpy", angle=True, degrees=degrees)
        T[:3, :3] = np.asarray(rpy_matrix(roll, pitch, yaw))[:3, :3]
    elif quat is not None:
        T[:3, :3] = quaternion_matrix(parse_numbers(quat, 4, "--quat"), quat_order)
    return T
