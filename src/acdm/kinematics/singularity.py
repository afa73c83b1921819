"""Singularity measures of a geometric Jacobian, unit-consistent and always finite.

The linear rows of a Jacobian are in the length unit (mm), the angular rows in rad, so
raw singular values mix units. Every measure here is taken on the *scaled* Jacobian
``Js = diag(1/L, 1/L, 1/L, 1, 1, 1) · J`` with ``L`` a characteristic length (for a
robot: its reach, see :meth:`acdm.robot.Robot.singularities`), which is dimensionless
(per rad, or per length ``L`` for D joints). With ``k = min(6, dof)`` and the singular
values ``σ_1 ≥ … ≥ σ_k`` of ``Js``:

- ``manipulability``: Yoshikawa's ``w = σ_1·…·σ_k``, which is ``sqrt(det(Js Jsᵀ))``
  for ``dof ≥ 6`` and ``sqrt(det(Jsᵀ Js))`` for ``dof < 6``; 0 exactly for a zero
  Jacobian, otherwise tiny (not 0) at a singular pose, as rounding leaves it.
- ``rank``: the number of ``σ_i > tol · σ_1`` (``tol`` default :data:`RANK_TOL`).
- ``condition``: ``σ_1 / σ_k`` when ``σ_k > tol · σ_1`` (full rank), else ``1/tol``:
  the true condition number at regular poses, ``1/tol`` at singular ones (and for a
  zero Jacobian), so it lies in ``[1, 1/tol]``, never ``inf`` or NaN; ``is_singular``
  tells the two cases apart.
- ``is_singular``: ``rank < k``.
- ``null_space``: orthonormal joint-space motions that move the tool by less than the
  rank threshold: the right singular vectors beyond the rank (rows, ``dof − rank`` of
  them; for a redundant robot they include its self-motion even away from singularities).
- ``lost_directions``: task-space directions the robot cannot produce at ``q``: the left
  singular vectors beyond the rank (rows, ``6 − rank``; for ``dof < 6`` they include the
  ``6 − dof`` directions it can never produce), in scaled twist coordinates
  ``[v/L; ω]``, unit length.

>>> J = np.zeros((6, 2)); J[0, 0] = 500.0; J[5, 1] = 1.0
>>> r = singularity_report(J, length_scale=1000.0)
>>> r.rank, r.is_singular, round(r.manipulability, 12), round(r.condition, 12)
(2, False, 0.5, 2.0)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from acdm.errors import ModelError, quote

__all__ = ["RANK_TOL", "SingularityReport", "manipulability", "scaled", "singularity_report"]

Array = NDArray[np.float64]

#: Relative rank tolerance: singular values at or below ``RANK_TOL · σ_max`` count as 0.
RANK_TOL = 1e-9


def scaled(J: ArrayLike, length_scale: float) -> Array:
    """The Jacobian(s) ``(..., 6, n)`` with the linear rows divided by ``length_scale``.

    Raises:
        ModelError: not ``(..., 6, n)`` finite numbers, or a length scale that is not > 0.
    """
    arr = np.asarray(J, dtype=np.float64)
    if arr.ndim < 2 or arr.shape[-2] != 6:
        raise ModelError(f"a Jacobian must have shape (6, n) or (N, 6, n), got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ModelError("the Jacobian has entries that are not finite")
    if not (np.isfinite(length_scale) and length_scale > 0):
        raise ModelError(f"length_scale must be positive, got {quote(length_scale)}")
    out = arr.copy()
    out[..., :3, :] /= length_scale
    return out


def manipulability(J: ArrayLike, length_scale: float = 1.0) -> Array | float:
    """Yoshikawa manipulability of the scaled Jacobian(s): a float, or ``(N,)``.

    >>> manipulability(np.eye(6)), manipulability(np.zeros((3, 6, 6))).tolist()
    (1.0, [0.0, 0.0, 0.0])
    """
    Js = scaled(J, length_scale)
    k = min(6, Js.shape[-1])
    if k == 0:
        return 0.0 if Js.ndim == 2 else np.zeros(Js.shape[:-2])
    s = np.linalg.svd(Js, compute_uv=False)[..., :k]
    w = np.prod(s, axis=-1)
    return float(w) if Js.ndim == 2 else np.asarray(w, dtype=np.float64)


@dataclass(frozen=True, eq=False)
class SingularityReport:
    """Singularity measures at one configuration (see the module text for definitions).

    Attributes:
        rank: Rank of the scaled Jacobian (relative tolerance ``tol``).
        max_rank: ``min(6, dof)``.
        manipulability: Yoshikawa's measure (dimensionless).
        condition: Condition number, capped at ``1/tol`` (finite).
        singular_values: ``(min(6, dof),)`` descending.
        null_space: ``(dof − rank, dof)`` joint-space null motions (rows).
        lost_directions: ``(6 − rank, 6)`` unproducible task directions ``[v/L; ω]``.
        is_singular: ``rank < max_rank``.
        length_scale: ``L`` (length unit).
        tol: The relative rank tolerance used.
    """

    rank: int
    max_rank: int
    manipulability: float
    condition: float
    singular_values: Array
    null_space: Array
    lost_directions: Array
    is_singular: bool
    length_scale: float
    tol: float

    def __str__(self) -> str:
        state = "SINGULAR" if self.is_singular else "regular"
        return (f"{state}: rank {self.rank}/{self.max_rank}, manipulability "
                f"{self.manipulability:.6g}, condition {self.condition:.6g}")


def singularity_report(J: ArrayLike, length_scale: float = 1.0,
                       tol: float = RANK_TOL) -> SingularityReport:
    """All measures for one Jacobian ``(6, dof)`` (linear rows first).

    Args:
        J: The geometric Jacobian (length unit; rad).
        length_scale: ``L`` dividing the linear rows (length unit).
        tol: Relative rank tolerance, ``0 < tol < 1``.

    Raises:
        ModelError: a batch or a malformed Jacobian, or a bad ``tol``.
    """
    if not (0 < tol < 1):
        raise ModelError(f"tol must be between 0 and 1, got {quote(tol)}")
    Js = scaled(J, length_scale)
    if Js.ndim != 2:
        raise ModelError(f"singularity_report takes one (6, n) Jacobian, got {Js.shape}")
    n = Js.shape[1]
    k = min(6, n)
    U, s_all, Vt = np.linalg.svd(Js, full_matrices=True)
    s = s_all[:k]
    top = float(s[0]) if k else 0.0
    rank = int(np.sum(s > tol * top)) if top > 0 else 0
    low = float(s[-1]) if k else 0.0
    condition = top / low if top > 0 and low > tol * top else 1.0 / tol
    w = float(np.prod(s)) if top > 0 else 0.0
    return SingularityReport(rank=rank, max_rank=k, manipulability=w, condition=condition,
                             singular_values=s.copy(), null_space=Vt[rank:].copy(),
                             lost_directions=U[:, rank:].T.copy(), is_singular=rank < k,
                             length_scale=float(length_scale), tol=float(tol))
