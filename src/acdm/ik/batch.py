"""Inverse kinematics of a robot: one target or a batch, serial or on several cores.

The solvers run on the compiled chain of one end effector (see :mod:`acdm.ik.solver`).
Whatever they report, the result's ``success`` is decided here, on the ``q`` returned,
by the reference forward kinematics (:func:`acdm.kinematics.forward.fkine`).

Large batches are split into chunks solved by a
:class:`concurrent.futures.ProcessPoolExecutor` (the
:class:`~acdm.ik.context.IKContext` is pickled by its model and joint ranges). Random
draws depend only on ``seed``, the target's index and the attempt, so a batch gives the
same answers however it is split.
"""

from __future__ import annotations

import itertools
import os
from concurrent.futures import ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from dataclasses import replace

import numpy as np
from numpy.typing import ArrayLike, NDArray

from acdm.errors import ModelError
from acdm.ik.bounds import out_of_reach
from acdm.ik.compiled import can_compile, compiled_solve
from acdm.ik.context import BranchContext, IKContext
from acdm.ik.error import masked_errors, pose_error
from acdm.ik.lm import DampedLeastSquares, LevenbergMarquardt
from acdm.ik.options import IKOptions, check_targets
from acdm.ik.ranges import wrap
from acdm.ik.result import IKBatchResult
from acdm.ik.seeds import distance_weights, nearest
from acdm.ik.solver import IKProblem, IKSolver, RawSolution
from acdm.kinematics.forward import fkine
from acdm.kinematics.joint_values import check_q

__all__ = ["PARALLEL_MIN", "SOLVERS", "available_workers", "no_solution", "solve", "verify"]

Array = NDArray[np.float64]

#: Batches smaller than this are solved in this process.
PARALLEL_MIN = 400
SOLVERS: dict[str, type[IKSolver]] = {"lm": LevenbergMarquardt, "dls": DampedLeastSquares}


def available_workers() -> int:
    """CPU cores this process may use."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - not Linux
        return max(1, os.cpu_count() or 1)


def _problem(ctx: BranchContext, options: IKOptions) -> IKProblem:
    return IKProblem(kernel=ctx.kernel, lower=ctx.lower, upper=ctx.upper,
                     weights=np.array(options.weights), length_scale=ctx.length_scale,
                     tol_pos=options.tol_pos, tol_rot=options.tol_rot,
                     max_iterations=options.max_iterations, restarts=options.restarts,
                     seed=options.seed, starts=ctx.starts)


def _start_points(ctx: BranchContext, q0: Array | None, targets: Array,
                  options: IKOptions) -> Array:
    """Start of the first attempt: the branch's part of ``q0``, or the nearest entry of
    the table of starts (:func:`acdm.ik.seeds.nearest`)."""
    if q0 is not None:
        return q0[:, list(ctx.joints)]
    index = nearest(ctx.starts, targets, distance_weights(options.weights, ctx.length_scale))
    out: Array = ctx.starts.q[index]
    return out


def _solve_chunk(ik: IKContext, end_effector: str, targets: Array, q0: Array | None,
                 indices: NDArray[np.int64], options: IKOptions,
                 threads: int = 1) -> RawSolution:
    """Run the solver on one chunk (in this process or a worker): compiled, on
    ``threads`` cores, when :mod:`acdm.ik.compiled` can (the same answers), else its loop."""
    ctx = ik.branch(end_effector)
    solver = SOLVERS[options.method](_problem(ctx, options))
    raw = compiled_solve(solver, targets, None if q0 is None else q0[:, list(ctx.joints)],
                         indices, threads)
    if raw is not None:
        return raw
    return solver.solve(targets, _start_points(ctx, q0, targets, options), indices)


def _run(ik: IKContext, ctx: BranchContext, targets: Array, q0: Array | None,
         indices: NDArray[np.int64], options: IKOptions, workers: int) -> RawSolution:
    """Solve ``targets`` (whose indices in the caller's batch are ``indices``)."""
    N = targets.shape[0]
    if workers <= 1 or N < PARALLEL_MIN or can_compile(SOLVERS[options.method]):
        return _solve_chunk(ik, ctx.end_effector, targets, q0, indices, options, workers)
    # One chunk per worker: the loop's cost per iteration is mostly fixed overhead, so
    # fewer, larger chunks are faster.
    bounds = np.linspace(0, N, workers + 1).astype(int)
    parts = [slice(a, b) for a, b in itertools.pairwise(bounds) if b > a]
    try:
        with ProcessPoolExecutor(max_workers=workers) as pool:
            futures = [pool.submit(_solve_chunk, ik, ctx.end_effector, targets[s],
                                   None if q0 is None else q0[s], indices[s], options)
                       for s in parts]
            results = [f.result() for f in futures]
    except (BrokenProcessPool, OSError, PermissionError):  # no processes here: go serial
        return _solve_chunk(ik, ctx.end_effector, targets, q0, indices, options)
    return RawSolution(np.concatenate([r.q for r in results]),
                       np.concatenate([r.converged for r in results]),
                       np.concatenate([r.iterations for r in results]),
                       np.concatenate([r.restarts for r in results]))


def _check_q0(ik: IKContext, q0: ArrayLike | None, n: int) -> Array | None:
    """``q0`` as ``(n, dof)`` brought into the ranges (rotary values by whole turns where
    that lands inside, else clipped: :func:`acdm.ik.ranges.wrap`), or ``None``."""
    if q0 is None:
        return None
    arr = check_q(ik.model, q0)
    if arr.ndim == 1:
        arr = np.broadcast_to(arr, (n, arr.shape[0]))
    elif arr.shape[0] != n:
        raise ModelError(f"q0 must have shape ({ik.dof},) or ({n}, {ik.dof}), got "
                         f"shape {arr.shape}")
    return wrap(arr, ik.qlim[0], ik.qlim[1], ik.revolute)


def solve(ik: IKContext, targets: ArrayLike, q0: ArrayLike | None, options: IKOptions, *,
          end_effector: str | int | None = None, batch: bool = True,
          workers: int | None = None, reach_check: bool = True) -> IKBatchResult:
    """Solve IK for ``targets`` and check every answer by forward kinematics.

    Args:
        ik: The robot's model and joint ranges (``Robot.ik_context``).
        targets: ``(N, 4, 4)`` (``batch``) or ``(4, 4)`` poses in the base frame.
        q0: Start ``(dof,)`` or ``(N, dof)``, brought into the ranges (rotary values
            by whole turns, :func:`acdm.ik.ranges.wrap`); ``None``: the nearest entry of
            the table of starts (:mod:`acdm.ik.seeds`).
            For a tree, the joints off the end effector's branch keep their ``q0``
            value (0 brought into the ranges when ``q0`` is ``None``).
        options: Checked options (:func:`acdm.ik.options.make_options`).
        end_effector: For a tree, which end effector.
        batch: Whether ``targets`` is a batch.
        workers: Processes for a large batch (default: the cores available).
        reach_check: Report targets that a bound proves out of reach
            (:func:`acdm.ik.bounds.out_of_reach`) without iterating.

    Raises:
        ModelError: malformed targets or ``q0``.
    """
    arr, reasons = check_targets(targets, batch=batch)
    N = arr.shape[0]
    ctx = ik.branch(end_effector)
    q0_full = _check_q0(ik, q0, N)
    base = (q0_full.copy() if q0_full is not None
            else np.tile(np.clip(np.zeros(ik.dof), ik.qlim[0], ik.qlim[1]), (N, 1)))
    valid = np.array([not r for r in reasons], dtype=bool)
    proofs = [""] * N
    if reach_check:
        found = out_of_reach(ctx.bounds, arr[valid], options.weights, options.tol_pos,
                             options.tol_rot, ik.length_unit)
        for i, why in zip(np.flatnonzero(valid), found, strict=True):
            proofs[i] = why
    beyond = np.array([bool(p) for p in proofs], dtype=bool)
    run = valid & ~beyond
    q = base.copy()
    converged = np.zeros(N, dtype=bool)
    iterations = np.zeros(N, dtype=np.int64)
    restarts = np.zeros(N, dtype=np.int64)
    if run.any():
        sub = None if q0_full is None else q0_full[run]
        raw = _run(ik, ctx, arr[run], sub, np.flatnonzero(run).astype(np.int64), options,
                   available_workers() if workers is None else workers)
        qv = q[run]
        qv[:, list(ctx.joints)] = _near(raw.q, ctx, None if sub is None else
                                        sub[:, list(ctx.joints)])
        q[run] = qv
        converged[run], iterations[run], restarts[run] = (raw.converged, raw.iterations,
                                                          raw.restarts)
    result = verify(ik, ctx, arr, q, valid, converged, iterations, restarts, reasons,
                     options)
    if not beyond.any():
        return result
    told = list(result.reasons)
    for i in np.flatnonzero(beyond & ~result.success):
        told[i] = proofs[i]
    return replace(result, reasons=tuple(told))


def _near(q: Array, ctx: BranchContext, ref: Array | None) -> Array:
    """Rotary joint values moved by whole turns (within the limits) to the value
    nearest ``ref`` (the start; the middle of the range when there is none): the same
    pose, but ``0.1`` rather than ``0.1 − 2π``."""
    centre = 0.5 * (ctx.lower + ctx.upper) if ref is None else ref
    turn = 2 * np.pi
    k = np.round((centre - q) / turn)
    moved = q + k * turn
    ok = ctx.kernel.revolute & (moved >= ctx.lower) & (moved <= ctx.upper)
    out: Array = np.where(ok, moved, q)
    return out


def verify(ik: IKContext, ctx: BranchContext, targets: Array, q: Array, valid: NDArray[np.bool_],
            converged: NDArray[np.bool_], iterations: NDArray[np.int64],
            restarts: NDArray[np.int64], reasons: list[str], options: IKOptions
            ) -> IKBatchResult:
    """Decide success on the returned ``q``: inside the limits and within tolerance by
    the reference forward kinematics."""
    N = targets.shape[0]
    err_pos = np.full(N, np.inf)
    err_rot = np.full(N, np.inf)
    success = np.zeros(N, dtype=bool)
    unit = ik.length_unit
    if valid.any():
        T = fkine(ik.model, q[valid], ctx.end_effector).reshape(-1, 4, 4)
        ep, er = masked_errors(pose_error(T, targets[valid]), np.array(options.weights))
        err_pos[valid], err_rot[valid] = ep, er
        inside = np.all((q >= ik.qlim[0]) & (q <= ik.qlim[1]), axis=1)
        success = valid & inside & (err_pos <= options.tol_pos) & (err_rot <= options.tol_rot)
    attempts = options.restarts + 1
    for i in range(N):
        if reasons[i]:
            continue
        if success[i]:
            reasons[i] = "converged"
        elif converged[i]:
            reasons[i] = (f"the solver converged but forward kinematics of the returned q "
                          f"gives err_pos = {err_pos[i]:.3g} {unit}, err_rot = {err_rot[i]:.3g}"
                          " rad, above tolerance")
        else:
            reasons[i] = no_solution(attempts, err_pos[i], err_rot[i], options, unit)
    return IKBatchResult(q=q, success=success, iterations=iterations, restarts=restarts,
                         err_pos=err_pos, err_rot=err_rot, reasons=tuple(reasons))


def no_solution(attempts: int, err_pos: float, err_rot: float, options: IKOptions,
                unit: str) -> str:
    """The reason of a failure that no bound explains: how hard the solver looked, the
    best it found, and what to try.

    >>> from acdm.ik.options import make_options
    >>> no_solution(51, 2.5, 0.01, make_options(), "mm")[:62]
    'no solution found in 51 attempts (best error: err_pos = 2.5 mm'
    """
    return (f"no solution found in {attempts} attempt{'s' if attempts != 1 else ''} (best "
            f"error: err_pos = {err_pos:.3g} {unit}, err_rot = {err_rot:.3g} rad; tolerance "
            f"{options.tol_pos:g} {unit}, {options.tol_rot:g} rad); no bound excludes the "
            "target, so it may be reachable: try more restarts (restarts="
            f"{options.restarts} now), a start q0 near a solution, or a looser tol")
