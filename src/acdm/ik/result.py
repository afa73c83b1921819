"""Results of inverse kinematics: one target (:class:`IKResult`) or a batch
(:class:`IKBatchResult`, arrays, indexable as a sequence of :class:`IKResult`)."""

from __future__ import annotations

from collections.abc import Callable, Iterator
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

__all__ = ["IKBatchResult", "IKResult", "trusted"]


@dataclass(frozen=True, eq=False, slots=True)
class IKResult:
    """The outcome of solving one target.

    ``success`` is decided on the ``q`` returned (inside the joint limits), by forward
    kinematics, never on the solver's own bookkeeping.

    Attributes:
        q: ``(dof,)`` joint values (rad for R, length unit for D), within the limits:
            the solution, or the best configuration found when ``success`` is False.
        success: ``err_pos ≤ tol_pos`` and ``err_rot ≤ tol_rot``.
        iterations: Solver iterations over all attempts.
        restarts: Random restarts used (0: solved, or given up, from the first start).
        err_pos: Position error ``|p_target − p(q)|`` over the masked axes (length
            unit); ``inf`` for a target that is not a valid pose.
        err_rot: Rotation error over the masked axes (rad): the norm of the rotation
            vector of ``R_target · R(q)ᵀ`` (base-frame axes); ``inf`` for an invalid target.
        reason: ``"converged"`` or why the solve failed, in words.
    """

    q: NDArray[np.float64]
    success: bool
    iterations: int
    restarts: int
    err_pos: float
    err_rot: float
    reason: str

    @classmethod
    def trusted(cls, q: NDArray[np.float64], success: bool, iterations: int, restarts: int,
                err_pos: float, err_rot: float, reason: str) -> IKResult:
        """An :class:`IKResult` of values of the right types, built without the frozen
        dataclass ``__init__`` (its seven ``object.__setattr__`` calls are about a
        microsecond, a third of a 0-iteration compiled solve); the result is the same.
        :func:`trusted` is the same without the method's lookup.

        >>> r = IKResult.trusted(np.zeros(2), True, 3, 0, 0.0, 0.0, "converged")
        >>> r.iterations, r.reason, type(r).__name__
        (3, 'converged', 'IKResult')
        >>> r.success = False
        Traceback (most recent call last):
        ...
        dataclasses.FrozenInstanceError: cannot assign to field 'success'
        """
        return trusted(q, success, iterations, restarts, err_pos, err_rot, reason)

    def __str__(self) -> str:
        state = "solved" if self.success else "FAILED"
        return (f"IK {state}: q = {np.round(self.q, 9).tolist()}, err_pos = {self.err_pos:.3g}, "
                f"err_rot = {self.err_rot:.3g} rad, iterations = {self.iterations}, "
                f"restarts = {self.restarts} ({self.reason})")


class _Trusted:
    """An :class:`IKResult` being built: the same slots without the frozen
    ``__setattr__``; once they are set the object's class becomes :class:`IKResult`
    (Python allows it between classes of the same slots), a frozen result like any
    other. A plain ``__init__`` is the cheapest way to fill seven slots (a tenth of a
    microsecond less than a dictionary of them, per result)."""

    __slots__ = IKResult.__slots__

    def __init__(self, q: NDArray[np.float64], success: bool, iterations: int,
                 restarts: int, err_pos: float, err_rot: float, reason: str) -> None:
        self.q = q
        self.success = success
        self.iterations = iterations
        self.restarts = restarts
        self.err_pos = err_pos
        self.err_rot = err_rot
        self.reason = reason
        self.__class__ = IKResult  # type: ignore[assignment]


#: :meth:`IKResult.trusted` without the method's lookup (values of the right types,
#: not checked): the constructor of :class:`_Trusted`, whose objects become
#: :class:`IKResult` objects.
trusted: Callable[[NDArray[np.float64], bool, int, int, float, float, str], IKResult] = (
    _Trusted)  # type: ignore[assignment]


@dataclass(frozen=True, eq=False)
class IKBatchResult:
    """The outcome of solving ``N`` targets, as arrays (index ``i`` is target ``i``).

    Attributes:
        q: ``(N, dof)``.
        success: ``(N,)`` bool.
        iterations: ``(N,)`` int.
        restarts: ``(N,)`` int.
        err_pos: ``(N,)`` float (length unit).
        err_rot: ``(N,)`` float (rad).
        reasons: One reason per target.

    >>> r = IKBatchResult(np.zeros((1, 2)), np.array([True]), np.array([3]), np.array([0]),
    ...                   np.array([0.0]), np.array([0.0]), ("converged",))
    >>> len(r), r[0].success, r.success_rate
    (1, True, 1.0)
    """

    q: NDArray[np.float64]
    success: NDArray[np.bool_]
    iterations: NDArray[np.int64]
    restarts: NDArray[np.int64]
    err_pos: NDArray[np.float64]
    err_rot: NDArray[np.float64]
    reasons: tuple[str, ...]

    def __len__(self) -> int:
        return len(self.reasons)

    def __getitem__(self, i: int) -> IKResult:
        return IKResult(q=self.q[i].copy(), success=bool(self.success[i]),
                        iterations=int(self.iterations[i]), restarts=int(self.restarts[i]),
                        err_pos=float(self.err_pos[i]), err_rot=float(self.err_rot[i]),
                        reason=self.reasons[i])

    def __iter__(self) -> Iterator[IKResult]:
        return (self[i] for i in range(len(self)))

    @property
    def success_rate(self) -> float:
        """Fraction of targets solved (``nan``-free: 0.0 for an empty batch)."""
        return float(self.success.mean()) if len(self) else 0.0
