"""``Robot.ikine`` for one target in one compiled call (:mod:`acdm.ik.kernels.pose_kernel`).

A single solve on the paper's robot takes a few dozen microseconds compiled; the
general path (:func:`acdm.ik.batch.solve`, made for batches) spends far more than that
in numpy calls on one ``4×4``. :func:`ikine_fast` gives the same
:class:`~acdm.ik.result.IKResult` as ``solve(..., batch=False)[0]`` (same answer, same
checks, same reasons) or ``None`` when it does not apply, and the caller then takes the
general path: numba not active, a solver class replaced (tests), a target that is not a
float ``4×4`` rigid transform or lies beyond the reach bound (the general path words
those reasons), joint limits that are not finite.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from acdm.ik import compiled as fast_ik
from acdm.ik.batch import SOLVERS, verify
from acdm.ik.context import BranchContext, IKContext
from acdm.ik.options import ROTATION_TOL, IKOptions, make_options
from acdm.ik.result import IKResult
from acdm.ik.solver import IKSolver
from acdm.kinematics.compiled import compiled_model
from acdm.kinematics.joint_values import check_q
from acdm.kinematics.kernels import backend

__all__ = ["cached_options", "ikine_fast"]

Array = NDArray[np.float64]
_F64 = np.dtype(np.float64)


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
class _Prepared:
    """What one end effector's solves share (built once per robot and end effector)."""

    ctx: BranchContext
    ikp: Array
    fparams: Array
    blob: Array
    dof: int


def _prepare(ik: IKContext, end_effector: str | int | None) -> _Prepared | None:
    """The prepared arrays of ``end_effector``, kept in ``ik.prepared`` (``None`` where
    the one-call path does not apply: limits that are not finite)."""
    ctx = ik.branch(end_effector)
    qlim = ik.qlim
    prep = None
    if np.all(np.isfinite(qlim)):
        branch = compiled_model(ik.model).branch(ctx.end_effector)
        assert branch is not None
        blob = np.concatenate([ctx.lower, ctx.upper, qlim[0], qlim[1],
                               ik.revolute.astype(np.float64),
                               np.array(ctx.joints, dtype=np.float64),
                               [ctx.length_scale, ctx.reach, *ctx.origin, ROTATION_TOL]])
        prep = _Prepared(ctx, ctx.kernel.params, branch.params,
                         np.ascontiguousarray(blob, dtype=np.float64), qlim.shape[1])
    ik.prepared[end_effector] = prep
    return prep


@dataclass(frozen=True, eq=False)
class _Plan:
    """What every solve with one options object shares: the kernel's settings (``cfg``
    with the mask weights, ``icfg``) and the seed's words, with the solver class, kernels
    and solver constants they were built for (a plan is rebuilt when any changes)."""

    options: IKOptions
    solver_class: type[IKSolver]
    kernels: object
    consts: tuple[Any, ...]
    cfg: Array
    icfg: NDArray[np.int64]
    words: NDArray[np.uint64]


#: ``(id(options), q0 given)`` → its :class:`_Plan`.
_PLANS: dict[tuple[int, bool], _Plan] = {}


def _plan(options: IKOptions, has_q0: bool) -> _Plan | None:
    """The plan of ``options`` (``None``: the compiled path does not apply)."""
    solver_class = SOLVERS.get(options.method)
    if solver_class is None or not fast_ik.can_compile(solver_class):
        return None
    cfg, icfg = fast_ik.settings(solver_class, options.tol_pos, options.tol_rot,
                                 options.max_iterations, options.restarts, has_q0)
    plan = _Plan(options, solver_class, backend.active(), fast_ik.constants(),
                 np.concatenate([cfg, np.array(options.weights, dtype=np.float64)]), icfg,
                 fast_ik.seed_words(options.seed))
    if len(_PLANS) > 256:
        _PLANS.clear()
    _PLANS[(id(options), has_q0)] = plan
    return plan


def ikine_fast(ik: IKContext, T: ArrayLike, q0: ArrayLike | None, options: IKOptions,
               end_effector: str | int | None = None) -> IKResult | None:
    """The result of ``acdm.ik.batch.solve(ik, T, q0, options, batch=False)[0]``, or
    ``None`` (see the module docstring).

    The per-call work outside the compiled solve is kept to dictionary lookups: a few
    microseconds of Python on a solve of some twenty (settings and seed words are looked
    up once per options object; a plan is rebuilt when the kernels, the method's solver
    class or the solver constants change).

    Raises:
        ModelError: a malformed ``q0`` (the same error as the general path).
    """
    if not (type(T) is np.ndarray and T.dtype is _F64 and T.shape == (4, 4)
            and T.flags.c_contiguous):
        return None
    has_q0 = q0 is not None
    plan = _PLANS.get((id(options), has_q0))
    if (plan is None or plan.options is not options or plan.kernels is not backend.ACTIVE[0]
            or plan.solver_class is not SOLVERS.get(options.method)
            or plan.consts != fast_ik.constants()):
        plan = _plan(options, has_q0)
        if plan is None:
            return None
    cache = ik.prepared
    prep = cache[end_effector] if end_effector in cache else _prepare(ik, end_effector)
    if prep is None:
        return None
    if q0 is None:
        start = prep.blob  # not read
    else:
        start = np.ascontiguousarray(check_q(ik.model, q0))
        if start.ndim != 1:
            return None
    dof = prep.dof
    out = np.empty(dof + 6)
    _kernel()(prep.blob, prep.ikp, prep.fparams, plan.cfg, plan.icfg, plan.words, T, start,
              out)
    err_pos, err_rot, status, converged, iterations, restarts = out[dof:].tolist()
    if status >= 2:
        return None
    q = out[:dof]
    if status == 0:
        solved: IKResult = IKResult.trusted(q, True, int(iterations), int(restarts),
                                                err_pos, err_rot, "converged")
        return solved
    # a failure: the general path's check words the reason
    stats = np.array([converged, iterations, restarts], dtype=np.int64)
    result: IKResult = verify(ik, prep.ctx, T[None], q[None], np.ones(1, dtype=bool),
                                  stats[:1].astype(bool), stats[1:2], stats[2:3], [""],
                                  options)[0]
    return result


_KERNEL: list[Any] = []


def _kernel() -> Any:
    if not _KERNEL:
        from acdm.ik.kernels import pose_kernel as ik_pose_kernel

        _KERNEL.append(ik_pose_kernel.solve_pose)
    return _KERNEL[0]
