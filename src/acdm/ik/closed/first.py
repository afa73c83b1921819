"""``ikine`` tries the closed form first: the solution of
:func:`~acdm.ik.closed.every.ikine_all` nearest to ``q0`` that meets the tolerances.

It applies to a chain whose family has a compiled kernel
(:data:`acdm.ik.closed.every.CLOSED`), in both backends (with the numpy kernels the
numpy closed form runs: the same answer either way). Every solution it returns is
inside the joint ranges (the ranges act as geometry) and checked by the model's
forward kinematics; it is the nearest to ``q0`` (Euclidean, whole turns included) of
those within ``tol_pos`` and ``tol_rot``. :func:`closed_first` gives ``None`` when the
chain has no such closed form, when no solution meets the tolerances (an unreachable
target, one outside the ranges, a pose that is not rigid) or when an argument is not
what the closed form takes (the numeric solver's path then checks it and words the
error): ``ikine`` then runs the numeric solver as before.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from acdm.errors import ModelError
from acdm.ik.closed import compiled
from acdm.ik.closed.every import EXACT_TOL, _closed_call, ikine_all
from acdm.ik.context import IKContext
from acdm.ik.result import IKResult, trusted
from acdm.kinematics.kernels import backend

__all__ = ["closed_first"]

_ACTIVE = backend.ACTIVE
_F64 = np.dtype(np.float64)


def closed_first(ik: IKContext, T: ArrayLike, q0: ArrayLike | None, tol_pos: float,
                 tol_rot: float, end_effector: str | int | None) -> IKResult | None:
    """The closed-form answer of ``ikine`` (see the module docstring), or ``None``.

    Args:
        ik: The robot's IK context.
        T: ``(4, 4)`` target pose (length unit).
        q0: ``(dof,)`` the joint values to be nearest to; ``None``: zeros.
        tol_pos: Position tolerance (length unit).
        tol_rot: Rotation tolerance (rad).
        end_effector: For a tree, the end effector.

    >>> import acdm
    >>> robot = acdm.load("examples/spherical-wrist-6dof.yaml")
    >>> q = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6]
    >>> r = closed_first(robot.ik_context, robot.fkine(q), q, 1e-6, 1e-6, None)
    >>> r.success, r.iterations, bool(np.allclose(r.q, q))
    (True, 0, True)
    """
    call: compiled.ClosedCall | bool | None = ik.prepared.get(("closed all", end_effector))
    if call is None:
        call = _closed_call(ik, end_effector)
    if not call:
        return None
    assert isinstance(call, compiled.ClosedCall)
    found = None
    if _ACTIVE and _ACTIVE[0].name == "numba":
        found = compiled.compiled_all(call, T, call.zeros if q0 is None else q0, EXACT_TOL)
    if found is None:
        if not _plain(T, q0, ik.dof):
            return None
        try:
            found = ikine_all(ik, T, q0, end_effector=end_effector)
        except ModelError:  # too many whole turns: the numeric solver copes
            return None
    err_pos, err_rot = found.err_pos, found.err_rot
    for i in range(len(found)):
        if err_pos[i] <= tol_pos and err_rot[i] <= tol_rot:
            return trusted(found.q[i].copy(), True, 0, 0, float(err_pos[i]),
                           float(err_rot[i]), "converged")
    return None


def _plain(T: Any, q0: Any, dof: int) -> bool:
    """Whether ``T`` is a finite ``(4, 4)`` and ``q0`` ``None`` or ``dof`` finite numbers
    (else the numeric path words the error)."""
    try:
        target = np.asarray(T, dtype=_F64)
        start = np.zeros(dof) if q0 is None else np.asarray(q0, dtype=_F64)
    except (TypeError, ValueError):
        return False
    return bool(target.shape == (4, 4) and start.shape == (dof,)
                and np.all(np.isfinite(target)) and np.all(np.isfinite(start)))
