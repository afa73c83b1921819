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
from numpy.typing import ArrayLike, NDArray

from acdm.ik.closed import compiled
from acdm.ik.closed.compiled import HEADER
from acdm.ik.closed.every import _closed_call, ikine_all
from acdm.ik.context import IKContext
from acdm.ik.result import IKResult, trusted
from acdm.kinematics.kernels import backend

__all__ = ["closed_first"]

_ACTIVE = backend.ACTIVE
_F64 = np.dtype(np.float64)
_TURN = 2 * np.pi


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
    if not isinstance(call, compiled.ClosedCall):
        return None
    wrapped = _wrapped(ik)
    start = call.zeros if q0 is None else q0
    if _ACTIVE and _ACTIVE[0].name == "numba":
        fast = wrapped.prepared.get(("closed all", end_effector))
        if fast is None:
            fast = _closed_call(wrapped, end_effector)
        assert fast  # the same chain, the same family
        q = np.empty(ik.dof)
        try:
            status, err_pos, err_rot = compiled._kernels().closed_nearest(
                fast.data, T, start, tol_pos, tol_rot, _limits(ik, call), q)
        except TypeError:  # not float64 arrays: converted below
            status = -2
        if status == 1:
            return trusted(q, True, 0, 0, err_pos, err_rot, "converged")
        if status == 0 or (status < -3 and status != compiled.POLISH):
            return None  # POLISH: a candidate to polish, by the numpy path below
    if not _plain(T, q0, ik.dof):
        return None
    found = ikine_all(wrapped, T, start, end_effector=end_effector)
    ok = (found.err_pos <= tol_pos) & (found.err_rot <= tol_rot)
    if not ok.any():
        return None
    b = ik.branch(end_effector)
    joints = list(b.joints)
    rotary = ik.revolute[joints]
    q = found.q[ok]
    v = q[:, joints]
    target = np.asarray(start, dtype=_F64)[joints]
    # the whole turn of each rotary angle nearest to q0 inside its range (the distance
    # is a sum over joints, so the nearest variant is the nearest turn of each angle)
    first = np.ceil((b.lower - v) / _TURN - 1e-12)
    last = np.floor((b.upper - v) / _TURN + 1e-12)
    turns = np.clip(np.rint((target - v) / _TURN), first, last)
    shifted = np.where(rotary, np.clip(v + _TURN * turns, b.lower, b.upper), v)
    inside = np.all(np.where(rotary, first <= last, (v >= b.lower) & (v <= b.upper)), axis=1)
    if not inside.any():
        return None
    q[:, joints] = shifted
    distance = np.where(inside, np.sum((q - np.asarray(start, dtype=_F64)) ** 2, axis=1),
                        np.inf)
    i = int(np.argmin(distance))  # the first of equals, as the kernel
    return trusted(q[i].copy(), True, 0, 0, float(found.err_pos[ok][i]),
                   float(found.err_rot[ok][i]), "converged")


def _limits(ik: IKContext, call: compiled.ClosedCall) -> NDArray[np.float64]:
    """The branch's real limits, lower then upper (cached with the call)."""
    key = ("closed first: limits", id(call))
    found: NDArray[np.float64] | None = ik.prepared.get(key)
    if found is None:
        n = int(call.data[3])
        found = ik.prepared[key] = np.ascontiguousarray(call.data[HEADER + 2 * n:
                                                                  HEADER + 4 * n])
    return found


def _wrapped(ik: IKContext) -> IKContext:
    """``ik`` with every rotary range ``[−π, π]`` (cached on ``ik``): each angle set
    once, its whole turns chosen afterwards (a range of ±2π would otherwise give 64
    variants of each set, all checked)."""
    found: IKContext | None = ik.prepared.get("closed first: wrapped context")
    if found is None:
        qlim = np.array(ik.qlim)
        qlim[0, ik.revolute], qlim[1, ik.revolute] = -np.pi, np.pi
        found = ik.prepared["closed first: wrapped context"] = IKContext(ik.model, qlim)
    return found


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
