"""Every solution of one IK target: :class:`IKSolutions`."""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

__all__ = ["IKSolutions", "solutions"]


@dataclass(frozen=True, eq=False)
class IKSolutions:
    """The joint values that put the tool at one target, nearest to ``q0`` first.

    Attributes:
        q: ``(m, dof)`` solutions inside the joint ranges (rad for R, length unit for D).
        exact: ``(m,)`` True for a solution of the equations (checked by forward
            kinematics to :attr:`tol` of the reach); False for a least-squares
            approximation (an unreachable target) or a numeric solve's answer.
        singular: ``(m,)`` True where an angle was free (the wrist aligned, the wrist
            centre over the base): that angle is ``q0``'s, and every value of it
            (with a compensating other joint) is a solution too.
        err_pos: ``(m,)`` position error of each solution (length unit).
        err_rot: ``(m,)`` rotation error (rad).
        family: The chain's IK-Geo family (:mod:`acdm.ik.closed.structure`).
        method: ``"closed form"``, ``"search"`` (IK-Geo's 1D/2D search over free
            angles, :mod:`acdm.ik.closed.search_families`: a refined root is exact
            when its forward kinematics meets the target to :attr:`tol`) or
            ``"numeric"`` (the union of numeric solves from many starts, for a chain
            that is not six R joints).
        tol: The relative tolerance of :attr:`exact` (position: ``tol`` × reach).
        task: ``"pose"``, ``"position"`` (``err_rot`` is 0) or ``"pointing"`` (the tool
            point and z axis; ``err_rot`` is the angle between the z axes).
        idle: Joints (indices into ``q``) the task does not see (a spherical wrist
            for the position of its centre, the roll of a pointing task): they keep
            ``q0``'s values (within range), and any value of them is a solution too.

    >>> s = IKSolutions(np.zeros((1, 2)), np.array([True]), np.array([False]),
    ...                 np.zeros(1), np.zeros(1), "not 6R", "numeric", 1e-9)
    >>> len(s), s.count_exact
    (1, 1)
    """

    q: NDArray[np.float64]
    exact: NDArray[np.bool_]
    singular: NDArray[np.bool_]
    err_pos: NDArray[np.float64]
    err_rot: NDArray[np.float64]
    family: str
    method: str
    tol: float
    task: str = "pose"
    idle: tuple[int, ...] = ()

    def __len__(self) -> int:
        return int(self.q.shape[0])

    def __iter__(self) -> Iterator[NDArray[np.float64]]:
        return iter(self.q)

    @property
    def count_exact(self) -> int:
        """How many solutions are exact."""
        return int(np.count_nonzero(self.exact))

    def __str__(self) -> str:
        what = "" if self.task == "pose" else f"{self.task} task, "
        free = f"; joints {list(self.idle)} free" if self.idle else ""
        rows = [f"{len(self)} IK solutions ({self.count_exact} exact; {what}{self.family}, "
                f"{self.method}{free}):"]
        for q, e, s in zip(self.q, self.exact, self.singular, strict=True):
            flags = ("exact" if e else "approximate") + (", singular" if s else "")
            rows.append(f"  {np.round(q, 9).tolist()} ({flags})")
        return "\n".join(rows)


def solutions(q: NDArray[np.float64], exact: NDArray[np.bool_], singular: NDArray[np.bool_],
              err_pos: NDArray[np.float64], err_rot: NDArray[np.float64], family: str,
              method: str, tol: float) -> IKSolutions:
    """An :class:`IKSolutions` of values of the right types, built without the frozen
    dataclass ``__init__`` (its eight ``object.__setattr__`` calls cost about as much as
    the compiled closed form); the object is the same.

    >>> s = solutions(np.zeros((1, 2)), np.array([True]), np.array([False]), np.zeros(1),
    ...               np.zeros(1), "not 6R", "numeric", 1e-9)
    >>> len(s), s.method, type(s).__name__
    (1, 'numeric', 'IKSolutions')
    """
    out = _new(IKSolutions)
    out.__dict__.update(q=q, exact=exact, singular=singular, err_pos=err_pos,
                        err_rot=err_rot, family=family, method=method, tol=tol)
    return out


_new = object.__new__
