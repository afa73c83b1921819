"""``Robot.ikine`` for one target in one compiled call (:mod:`acdm.ik.kernels.pose_kernel`).

A single solve on the paper's robot takes about ten microseconds compiled; the general
path (:func:`acdm.ik.batch.solve`, made for batches) spends far more than that in numpy
calls on one ``4×4``. :func:`ikine_fast` gives the same
:class:`~acdm.ik.result.IKResult` as ``solve(..., batch=False)[0]`` (same answer, same
checks, same reasons) or ``None`` when it does not apply, and the caller then takes the
general path: numba not active, a solver class replaced (tests), a target that is not a
C-ordered float ``4×4`` rigid transform or that a bound proves out of reach
(:mod:`acdm.ik.bounds`; the reach bound is checked before solving, the others only
after a failure), a ``q0`` that is not a finite float vector of the robot's DOF (the
general path words those reasons or raises the error), joint limits that are not
finite.

What a kind of call shares — the branch's limits and parameters, the options' settings,
the seed — is packed once into one array (a :class:`_Call`, kept in the context's
``prepared`` cache), so that a call costs a dictionary lookup, the compiled call with
four arguments and the result: :func:`ikine_plain` looks the call up by the plain
arguments themselves, without building an options object.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from acdm.ik import compiled as fast_ik
from acdm.ik.batch import SOLVERS, verify
from acdm.ik.bounds import out_of_reach
from acdm.ik.context import BranchContext, IKContext
from acdm.ik.options import ROTATION_TOL, IKOptions, make_options
from acdm.ik.ranges import lattice
from acdm.ik.result import IKResult
from acdm.ik.result import trusted as _trusted
from acdm.ik.revision import REVISION
from acdm.ik.seeds import distance_weights
from acdm.ik.solver import IKSolver
from acdm.kinematics.compiled import compiled_model
from acdm.kinematics.joint_values import check_q
from acdm.kinematics.kernels import backend

__all__ = ["cached_options", "ikine_fast", "ikine_plain"]

Array = NDArray[np.float64]
_F64 = np.dtype(np.float64)
_ACTIVE = backend.ACTIVE
_empty = np.empty
#: Calls kept per context before the cache is emptied.
MAX_CALLS = 256


def cached_options(*, mask: ArrayLike | None, tol: float | tuple[float, float],
                   restarts: int, max_iterations: int, seed: int | None,
                   method: str) -> IKOptions:
    """:func:`acdm.ik.options.make_options`, remembered for the common plain arguments
    (no mask, one float tolerance, a given seed): checking them again costs more than a
    whole compiled solve."""
    if (mask is None and type(tol) is float and type(restarts) is int
            and type(max_iterations) is int and type(seed) is int and type(method) is str):
        return _options(tol, restarts, max_iterations, seed, method)
    options: IKOptions = make_options(mask=mask, tol=tol, restarts=restarts,
                                      max_iterations=max_iterations, seed=seed,
                                      method=method)
    return options


@functools.lru_cache(maxsize=256)
def _options(tol: float, restarts: int, max_iterations: int, seed: int,
             method: str) -> IKOptions:
    options: IKOptions = make_options(tol=tol, restarts=restarts,
                                      max_iterations=max_iterations, seed=seed,
                                      method=method)
    return options


@dataclass(frozen=True, eq=False)
class _Call:
    """One kind of call: the options, the branch, and everything the kernel reads packed
    in ``data`` (:func:`acdm.ik.kernels.pose_kernel.solve_pose`), with the kernels,
    solver class and count of changes to the solver constants
    (:data:`acdm.ik.revision.REVISION`) it was built for (a call is rebuilt when any of
    them changes)."""

    options: IKOptions
    ctx: BranchContext
    dof: int
    data: Array
    kernel: Any
    kernels: object
    solver_class: type[IKSolver]
    revision: int

    def current(self) -> bool:
        """Whether the kernels, the method's solver class and the constants are still
        those the call was built for."""
        return (self.kernels is backend.ACTIVE[0]
                and self.solver_class is SOLVERS.get(self.options.method)
                and self.revision == REVISION[0])


def _build(ik: IKContext, options: IKOptions, has_q0: bool,
           end_effector: str | int | None) -> _Call | None:
    """The call of these options on ``end_effector`` (``None``: the compiled path does
    not apply)."""
    revision = REVISION[0]  # before the constants are read
    solver_class = SOLVERS.get(options.method)
    if solver_class is None or not fast_ik.can_compile(solver_class):
        return None
    qlim = ik.qlim
    if not np.all(np.isfinite(qlim)):
        return None
    ctx = ik.branch(end_effector)
    branch = compiled_model(ik.model).branch(ctx.end_effector)
    assert branch is not None
    cfg, icfg = fast_ik.settings(solver_class, options.tol_pos, options.tol_rot,
                                 options.max_iterations, options.restarts, has_q0)
    words = fast_ik.seed_words(options.seed)
    ikp, fparams = ctx.kernel.params, branch.params
    n, dof = len(ctx.joints), qlim.shape[1]
    table = ctx.starts
    data = np.concatenate([
        [n, dof, len(words), len(ikp), len(fparams), table.q.shape[0]], ctx.lower, ctx.upper,
        qlim[0], qlim[1], ik.revolute.astype(np.float64),
        np.array(ctx.joints, dtype=np.float64), lattice(n),
        [ctx.length_scale, ctx.reach, *ctx.origin, ROTATION_TOL], cfg,
        np.array(options.weights, dtype=np.float64), icfg.astype(np.float64),
        words.astype(np.float64), ikp, fparams,
        distance_weights(options.weights, ctx.length_scale), table.q.reshape(-1),
        table.features.reshape(-1)])
    return _Call(options, ctx, dof, np.ascontiguousarray(data, dtype=np.float64), _kernel(),
                 backend.ACTIVE[0], solver_class, revision)


def _remember(ik: IKContext, key: tuple[Any, ...], call: _Call) -> None:
    if len(ik.prepared) >= MAX_CALLS:
        ik.prepared.clear()
    ik.prepared[key] = call


def ikine_fast(ik: IKContext, T: ArrayLike, q0: ArrayLike | None, options: IKOptions,
               end_effector: str | int | None = None) -> IKResult | None:
    """The result of ``acdm.ik.batch.solve(ik, T, q0, options, batch=False)[0]``, or
    ``None`` (see the module docstring).

    Raises:
        ModelError: a malformed ``q0`` (the same error as the general path).
    """
    key = ("options", id(options), q0 is None, end_effector)
    call = ik.prepared.get(key)
    if call is None or call.options is not options or not call.current():
        call = _build(ik, options, q0 is not None, end_effector)
        if call is None:
            return None
        _remember(ik, key, call)
    return _run(call, ik, T, q0)


def ikine_plain(ik: IKContext, T: ArrayLike, q0: ArrayLike | None, tol: object,
                restarts: object, max_iterations: object, seed: object, method: object,
                end_effector: str | int | None) -> IKResult | None:
    """:func:`ikine_fast` for plain arguments without a mask (a float tolerance, integer
    counts and seed), the call looked up by the arguments themselves; ``None`` also for
    arguments of other types (the caller checks them). The path of ``Robot.ikine``: a
    few microseconds of Python around the compiled call."""
    if not (type(tol) is float and type(restarts) is int and type(max_iterations) is int
            and type(seed) is int):
        return None
    key = (end_effector, tol, restarts, max_iterations, seed, method, q0 is None)
    call = ik.prepared.get(key)
    if (call is None or call.kernels is not _ACTIVE[0] or call.revision != REVISION[0]
            or call.solver_class is not SOLVERS.get(method)):  # type: ignore[call-overload]
        options = cached_options(mask=None, tol=tol, restarts=restarts,
                                 max_iterations=max_iterations, seed=seed,
                                 method=method)  # type: ignore[arg-type]
        call = _build(ik, options, q0 is not None, end_effector)
        if call is None:
            return None
        _remember(ik, key, call)
    return _run(call, ik, T, q0)


def _run(call: _Call, ik: IKContext, T: ArrayLike, q0: ArrayLike | None) -> IKResult | None:
    q = _empty(call.dof)
    try:  # the kernel's signature checks the types (a TypeError for others)
        err_pos, err_rot, status, converged, iterations, restarts = call.kernel(
            call.data, T, call.data if q0 is None else q0, q)  # q0 None: data, not read
    except TypeError:
        return _converted(call, ik, T, q0)
    if status == 0:
        return _trusted(q, True, iterations, restarts, err_pos, err_rot, "converged")
    if status >= 2:
        return None
    return _failure(call, ik, T, q, converged, iterations, restarts)


def _converted(call: _Call, ik: IKContext, T: ArrayLike, q0: ArrayLike | None
               ) -> IKResult | None:
    """:func:`_run` once the kernel refused an argument's type: ``q0`` made a new float
    vector (from a list, integers, a strided or read-only view; a malformed one raises
    the general path's error); ``None`` (the general path) when the target is not an
    aligned, writeable, C-ordered float64 array, the type the kernel takes."""
    if q0 is None or not (type(T) is np.ndarray and T.dtype == _F64 and T.ndim == 2
                          and T.flags.c_contiguous and T.flags.aligned
                          and T.flags.writeable):
        return None
    start = np.array(check_q(ik.model, q0), dtype=np.float64)  # a new, C-ordered array
    if start.ndim != 1:
        return None
    return _run(call, ik, T, start)  # both of the kernel's types now: no second refusal


def _failure(call: _Call, ik: IKContext, T: ArrayLike, q: Array, converged: int,
             iterations: int, restarts: int) -> IKResult | None:
    """A failed solve: a bound may prove the target out of reach (``None``: the general
    path then skips the solver and says so); else the general path's check words the
    reason."""
    o = call.options
    targets = np.asarray(T, dtype=np.float64)[None]
    if out_of_reach(call.ctx.bounds, targets, o.weights, o.tol_pos, o.tol_rot, "")[0]:
        return None
    stats = np.array([converged, iterations, restarts], dtype=np.int64)
    result: IKResult = verify(ik, call.ctx, targets, q[None], np.ones(1, dtype=bool),
                              stats[:1].astype(bool), stats[1:2], stats[2:3], [""], o)[0]
    return result


_KERNEL: list[Any] = []


def _kernel() -> Any:
    if not _KERNEL:
        from acdm.ik.kernels import GROUP
        from acdm.kinematics.kernels import warm

        warm.load(GROUP)  # compiles once (saying so), else loads from numba's cache
        from acdm.ik.kernels import pose_kernel as ik_pose_kernel

        _KERNEL.append(ik_pose_kernel.solve_pose)
    return _KERNEL[0]
