"""Checking what a caller passes to the IK functions: options and targets.

Malformed input (wrong shapes, a mask of the wrong length, a negative tolerance) is a
:class:`~acdm.errors.ModelError`. A target of the right shape that is not a pose
(NaN entries, a rotation part that is not orthonormal, a last row other than
``0 0 0 1``) is not an error: its result is ``success=False`` with the reason.
"""

from __future__ import annotations

import math
import operator
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from acdm.errors import ModelError

__all__ = [
    "DEFAULT_MAX_ITERATIONS",
    "DEFAULT_RESTARTS",
    "DEFAULT_TOL",
    "METHODS",
    "ROTATION_TOL",
    "IKOptions",
    "check_targets",
    "make_options",
]

#: Default position tolerance (robot length unit: 1e-6 mm for a mm robot) and
#: rotation tolerance (rad).
DEFAULT_TOL = 1e-6
DEFAULT_RESTARTS = 100
DEFAULT_MAX_ITERATIONS = 100
METHODS = ("lm", "dls")
#: A target's rotation part must satisfy ``max |RᵀR − I| ≤ ROTATION_TOL`` and
#: ``det R > 0``; its last row must be ``0 0 0 1`` within the same tolerance.
ROTATION_TOL = 1e-9


@dataclass(frozen=True)
class IKOptions:
    """Checked solver options.

    Attributes:
        weights: ``(6,)`` mask weights for ``x y z`` (base-frame position) and
            ``ωx ωy ωz`` (base-frame rotation vector).
        tol_pos: Position tolerance (length unit).
        tol_rot: Rotation tolerance (rad).
        restarts: Random restarts after the first attempt.
        max_iterations: Iterations per attempt.
        seed: Seed of all random draws.
        method: ``"lm"`` (Levenberg–Marquardt) or ``"dls"`` (damped least squares).
    """

    weights: tuple[float, ...]
    tol_pos: float
    tol_rot: float
    restarts: int
    max_iterations: int
    seed: int
    method: str


def _count(value: object, what: str, low: int) -> int:
    try:
        if isinstance(value, bool):
            raise TypeError
        n = operator.index(value)  # type: ignore[arg-type]
    except TypeError:
        raise ModelError(f"{what} must be an integer ≥ {low}, got {value!r}") from None
    if n < low:
        raise ModelError(f"{what} must be an integer ≥ {low}, got {n}")
    return n


def _weights(mask: ArrayLike | None) -> tuple[float, ...]:
    if mask is None:
        return (1.0,) * 6
    try:
        raw = np.asarray(mask)
        if raw.dtype.kind not in "biuf":
            raise TypeError
        w = raw.astype(np.float64)
    except (TypeError, ValueError):
        raise ModelError(f"mask must be 6 weights or booleans (x y z ωx ωy ωz), got "
                         f"{mask!r}") from None
    if w.shape != (6,):
        raise ModelError(f"mask must be 6 weights or booleans (x y z ωx ωy ωz), got shape "
                         f"{w.shape}")
    if not np.all(np.isfinite(w)) or np.any(w < 0) or not np.any(w > 0):
        raise ModelError(f"mask weights must be finite, ≥ 0 and not all 0, got {w.tolist()}")
    return tuple(float(v) for v in w)


def _tolerances(tol: float | tuple[float, float]) -> tuple[float, float]:
    pair = tol if isinstance(tol, tuple | list) else (tol, tol)
    if len(pair) != 2:
        raise ModelError(f"tol must be a number or a pair (tol_pos, tol_rot), got {tol!r}")
    out = []
    for v in pair:
        if isinstance(v, bool) or not isinstance(v, int | float | np.floating | np.integer):
            raise ModelError(f"tol must be positive numbers, got {tol!r}")
        if not (math.isfinite(float(v)) and float(v) > 0):
            raise ModelError(f"tol must be positive and finite, got {tol!r}")
        out.append(float(v))
    return out[0], out[1]


def make_options(*, mask: ArrayLike | None = None, tol: float | tuple[float, float] = DEFAULT_TOL,
                 restarts: int = DEFAULT_RESTARTS, max_iterations: int = DEFAULT_MAX_ITERATIONS,
                 seed: int | None = 0, method: str = "lm") -> IKOptions:
    """Check and normalise the IK options (``seed=None`` draws a fresh seed).

    Raises:
        ModelError: any option of the wrong kind or out of range.

    >>> make_options(mask=[1, 1, 1, 0, 0, 0]).weights
    (1.0, 1.0, 1.0, 0.0, 0.0, 0.0)
    >>> make_options(tol=-1)
    Traceback (most recent call last):
    ...
    acdm.errors.ModelError: tol must be positive and finite, got -1
    """
    if method not in METHODS:
        raise ModelError(f"method must be one of {', '.join(METHODS)}, got {method!r}")
    if seed is None:
        seed = int(np.random.SeedSequence().generate_state(1)[0])
    tol_pos, tol_rot = _tolerances(tol)
    return IKOptions(weights=_weights(mask), tol_pos=tol_pos, tol_rot=tol_rot,
                     restarts=_count(restarts, "restarts", 0),
                     max_iterations=_count(max_iterations, "max_iterations", 1),
                     seed=_count(seed, "seed", 0), method=method)


def check_targets(T: Any, *, batch: bool) -> tuple[NDArray[np.float64], list[str]]:
    """Targets as ``(N, 4, 4)`` float64 and, per target, ``""`` or why it is not a pose.

    Args:
        T: One ``(4, 4)`` pose (``batch=False``) or ``(N, 4, 4)`` poses.
        batch: Which of the two is expected.

    Raises:
        ModelError: not numeric, or the wrong shape.

    >>> _, why = check_targets(np.diag([1.0, 1.0, -1.0, 1.0]), batch=False)
    >>> why[0]
    'target rotation is not a proper rotation (det = -1)'
    """
    want = "(N, 4, 4)" if batch else "(4, 4)"
    try:
        raw = np.asarray(T)
        if raw.dtype.kind not in "biuf":
            raise TypeError
        arr = raw.astype(np.float64)
    except (TypeError, ValueError):
        raise ModelError(f"target must be a {want} array of numbers (a homogeneous "
                         "transform)") from None
    if (batch and (arr.ndim != 3 or arr.shape[1:] != (4, 4))) or (
            not batch and arr.shape != (4, 4)):
        raise ModelError(f"target must have shape {want} (homogeneous transform), got shape "
                         f"{arr.shape}")
    arr = arr.reshape(-1, 4, 4)
    reasons = [""] * arr.shape[0]
    finite = np.all(np.isfinite(arr), axis=(1, 2))
    R = np.where(finite[:, None, None], arr[:, :3, :3], 0.0)
    ortho = np.abs(np.swapaxes(R, 1, 2) @ R - np.eye(3)).max(axis=(1, 2))
    det = np.linalg.det(R)
    row = np.abs(np.where(finite[:, None], arr[:, 3], 0.0) - [0, 0, 0, 1]).max(axis=1)
    for i in np.flatnonzero(~finite | (ortho > ROTATION_TOL) | (det <= 0)
                            | (row > ROTATION_TOL)):
        if not finite[i]:
            reasons[i] = "target has entries that are not finite numbers (NaN or inf)"
        elif row[i] > ROTATION_TOL:
            reasons[i] = f"target last row is {arr[i, 3].tolist()}, not [0, 0, 0, 1]"
        elif ortho[i] > ROTATION_TOL:
            reasons[i] = (f"target rotation is not orthonormal (max |RᵀR − I| = "
                          f"{ortho[i]:.3g} > {ROTATION_TOL:g})")
        else:
            reasons[i] = f"target rotation is not a proper rotation (det = {det[i]:.3g})"
    return arr, reasons
