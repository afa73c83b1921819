"""Forward kinematics and Jacobians of a model through the active kernels.

These are what :func:`acdm.kinematics.forward.fkine` and :meth:`acdm.robot.Robot.jacob0`
run. A call looks the model's parameter arrays up (built once per model), allocates the
output and calls one kernel: a C-contiguous float64 ``q`` goes straight to it; anything
else is checked and converted first. With a :class:`~acdm.kinematics.limits.RangeGate`
the kernel also compares each joint value with its range; only a value outside it
leaves the fast path, for the gate to warn or raise before the computation. Bad input
(wrong shape, a non-finite value, an unknown end effector) raises the same clear
:class:`~acdm.errors.ModelError` or :class:`~acdm.errors.NotSupportedError` as the
reference implementation.

>>> import acdm
>>> robot = acdm.load("examples/paper-6dof.yaml")  # doctest: +SKIP
>>> fkine(robot.model, np.zeros(6)).shape  # doctest: +SKIP
(4, 4)
"""

from __future__ import annotations

from typing import Any, cast

import numpy as np
from numpy.typing import ArrayLike, NDArray

from acdm.errors import quote
from acdm.kinematics.compiled import CACHE, CompiledChain, compiled_model
from acdm.kinematics.joint_values import check_q
from acdm.kinematics.kernels import backend
from acdm.kinematics.kernels.threads import available_threads, run_chunks
from acdm.kinematics.limits import RangeGate
from acdm.kinematics.model import KinematicModel

__all__ = ["fkine", "jacob0"]

Array = NDArray[np.float64]
_ACTIVE = backend.ACTIVE


def _branch(model: KinematicModel, end_effector: str | int | None) -> CompiledChain:
    arrays = CACHE.get(id(model)) or compiled_model(model)
    b = arrays.default if end_effector is None else arrays.branch(end_effector)
    if b is None:
        model.branch(end_effector)  # raises the error that names the valid choices
        raise AssertionError(f"internal: no arrays for end effector {quote(end_effector)}")
    return b


def _checked(model: KinematicModel, q: ArrayLike) -> Array:
    """``q`` checked by the reference rules (clear errors) as C-contiguous float64."""
    return np.ascontiguousarray(check_q(model, q))


def _batch(kernel: backend.Kernel, params: Array, bounds: Array, q: Array, out: Array
           ) -> bool:
    """``kernel`` on a batch, shared by threads when it is large."""
    N = q.shape[0]
    if N < backend.PARALLEL_MIN:
        return kernel(params, bounds, q, out)
    kernel(params, bounds, q[:0], out[:0])  # a wrong dtype or layout raises TypeError here
    threads = available_threads()
    # several chunks a thread, taken in turn: a thread that loses its core to another
    # process leaves its share to the others instead of holding everyone up
    chunk = max(4096, -(-N // (2048 * threads)) * 256)
    return run_chunks(lambda a, b: kernel(params, bounds, q[a:b], out[a:b]), N, chunk,
                      threads)


def _fk(K: backend.Kernels, b: CompiledChain, bounds: Array, q: Array) -> Array | None:
    if q.ndim == 1:
        out = np.empty((4, 4))
        if K.fk_one(b.params, bounds, q, out):
            return out
    elif q.ndim == 2:
        out = np.empty((q.shape[0], 4, 4))
        if _batch(K.fk_batch, b.params, bounds, q, out):
            return out
    return None


def _jac(K: backend.Kernels, b: CompiledChain, bounds: Array, q: Array) -> Array | None:
    if q.ndim == 1:
        J = np.empty((6, b.dof))
        if K.jac_one(b.params, bounds, q, J):
            return J
    elif q.ndim == 2:
        J = np.empty((q.shape[0], 6, b.dof))
        if _batch(K.jac_batch, b.params, bounds, q, J):
            return J
    return None


def _evaluate(kernel: Any, model: KinematicModel, q: ArrayLike,
              end_effector: str | int | None, ranges: RangeGate | None) -> Array:
    """Run ``kernel(K, branch, bounds, q)``: on ``q`` as given when it is already a
    float64 array the kernel accepts within the ranges (the fast path), else on the
    checked, converted ``q`` after the ranges' report (a warning, or an error)."""
    b = _branch(model, end_effector)
    K = _ACTIVE[0] if _ACTIVE else backend.active()
    if type(q) is np.ndarray:
        try:
            out = kernel(K, b, b.free if ranges is None else ranges.bounds, q)
        except TypeError:  # another dtype or layout: converted below
            out = None
        if out is not None:
            return cast(Array, out)
    checked = _checked(model, q)
    if ranges is not None:
        ranges.report(checked)  # warns or raises for values outside the ranges
    out = kernel(K, b, b.free, checked)
    if out is None:  # pragma: no cover - the check raises first
        raise AssertionError("internal: checked joint values rejected by the kernel")
    return cast(Array, out)


def fkine(model: KinematicModel, q: ArrayLike, end_effector: str | int | None = None,
          ranges: RangeGate | None = None) -> Array:
    """Tool pose(s): ``(4, 4)`` for ``q`` ``(dof,)``, ``(N, 4, 4)`` for ``(N, dof)``.

    Same contract as :func:`acdm.kinematics.forward.fkine` (lengths in the model's unit,
    base frame). Batches of at least :data:`~acdm.kinematics.kernels.backend.PARALLEL_MIN` rows use
    every core; the output is the only large allocation.

    ``ranges``: the joint ranges to check ``q`` against (none by default).

    Raises:
        ModelError: ``q`` of the wrong shape or not finite.
        NotSupportedError: an unknown end effector, or none named on a tree.
        JointLimitError: ``q`` outside ``ranges`` in its ``"error"`` mode.
    """
    return _evaluate(_fk, model, q, end_effector, ranges)


def jacob0(model: KinematicModel, q: ArrayLike, end_effector: str | int | None = None,
           ranges: RangeGate | None = None) -> Array:
    """Geometric Jacobian(s) in base-frame axes: ``(6, dof)`` or ``(N, 6, dof)``.

    Same contract as :func:`acdm.kinematics.jacobian.jacob0` for a model: rows ``v``
    (tool origin, length unit) then ``ω``; columns of joints off the branch are zero.

    ``ranges``: as for :func:`fkine`.

    Raises:
        ModelError: ``q`` of the wrong shape or not finite.
        NotSupportedError: an unknown end effector, or none named on a tree.
        JointLimitError: ``q`` outside ``ranges`` in its ``"error"`` mode.
    """
    return _evaluate(_jac, model, q, end_effector, ranges)
