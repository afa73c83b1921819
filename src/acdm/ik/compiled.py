"""Running :mod:`acdm.ik`'s solvers as compiled code (:mod:`acdm.ik.kernels.lm_kernel`).

:func:`compiled_solve` takes the solver object :mod:`acdm.ik.batch` built and returns
the same :class:`~acdm.ik.solver.RawSolution` as its ``solve`` method would (the same
algorithm, constants read from :mod:`acdm.ik.solver` and :mod:`acdm.ik.lm` at each call,
the same restart draws), or ``None`` when it cannot: numba missing or not selected, a
solver class other than the two built-in methods (a subclass, a test double), or joint
limits that are not finite. The caller then runs the solver itself.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from acdm.ik import lm
from acdm.ik import solver as base
from acdm.ik.seeds import distance_weights, start_table
from acdm.ik.solver import IKSolver, RawSolution
from acdm.kinematics.kernels import backend
from acdm.kinematics.kernels.threads import run_chunks

__all__ = ["PARALLEL_MIN", "can_compile", "compiled_solve", "constants", "seed_words",
           "settings"]

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]

#: Batches of at least this many targets are shared by threads on the cores.
PARALLEL_MIN = 64


def seed_words(seed: int) -> NDArray[np.uint64]:
    """A non-negative integer as numpy's ``SeedSequence`` reads it: 32-bit words, low
    first (``0`` is one word).

    >>> seed_words(0).tolist(), seed_words(2**32 + 5).tolist()
    ([0], [5, 1])
    """
    hit = _WORDS.get(seed)
    if hit is not None:
        return hit
    words, rest = ([0] if seed == 0 else []), seed
    while rest > 0:
        words.append(rest & 0xFFFFFFFF)
        rest >>= 32
    out = np.array(words, dtype=np.uint64)
    if len(_WORDS) < 1024:
        _WORDS[seed] = out
    return out


_WORDS: dict[int, NDArray[np.uint64]] = {}
_SETTINGS: dict[tuple[Any, ...], tuple[Array, IntArray]] = {}


def constants() -> tuple[Any, ...]:
    """The solver constants the kernels take, as they are now (:mod:`acdm.ik.solver`,
    :mod:`acdm.ik.lm`)."""
    return (base.MARGIN, base.STATIONARY, base.STALL_DECREASE, base.STALL_WINDOW,
            lm.LAMBDA_ERROR, lm.DLS_DAMPING, lm.LAMBDA_MIN, lm.LAMBDA_MAX)


def settings(solver_class: type[IKSolver], tol_pos: float, tol_rot: float, max_iterations: int,
             restarts: int, has_q0: bool) -> tuple[Array, IntArray]:
    """The kernels' ``cfg`` and ``icfg`` (see :mod:`acdm.ik.kernels.lm_kernel`), with the
    constants of :mod:`acdm.ik.solver` and :mod:`acdm.ik.lm` as they are now."""
    method = _method(solver_class)
    assert method is not None
    damping = lm.LAMBDA_ERROR if method == 0 else lm.DLS_DAMPING
    consts = (base.MARGIN, base.STATIONARY, base.STALL_DECREASE, base.STALL_WINDOW, damping,
              lm.LAMBDA_MIN, lm.LAMBDA_MAX)
    key = (method, tol_pos, tol_rot, max_iterations, restarts, has_q0, consts)
    hit = _SETTINGS.get(key)
    if hit is None:
        cfg = np.array([tol_pos, tol_rot, base.MARGIN, base.STATIONARY, base.STALL_DECREASE,
                        damping, lm.LAMBDA_MIN, lm.LAMBDA_MAX], dtype=np.float64)
        icfg = np.array([method, max_iterations, restarts, base.STALL_WINDOW, int(has_q0)],
                        dtype=np.int64)
        hit = (cfg, icfg)
        if len(_SETTINGS) < 256:
            _SETTINGS[key] = hit
    return hit


def _method(solver_class: type[IKSolver]) -> int | None:
    if solver_class is lm.LevenbergMarquardt:
        return 0
    if solver_class is lm.DampedLeastSquares:
        return 1
    return None


def can_compile(solver_class: type[IKSolver]) -> bool:
    """Whether :func:`compiled_solve` runs solvers of this class (numba active, one of
    the built-in methods)."""
    K = backend.ACTIVE[0] if backend.ACTIVE else backend.active()
    return K.name == "numba" and _method(solver_class) is not None


_LOADED: list[Any] = []


def _kernels() -> Any:
    if not _LOADED:
        from acdm.ik.kernels import GROUP
        from acdm.kinematics.kernels import warm

        warm.load(GROUP)  # compiles once (saying so), else loads from numba's cache
        from acdm.ik.kernels import lm_kernel as ik_kernel

        _LOADED.append(ik_kernel)
    return _LOADED[0]


def compiled_solve(solver: IKSolver, targets: Array, q0: Array | None, indices: IntArray,
                   threads: int = 1) -> RawSolution | None:
    """``solver.solve`` compiled, or ``None`` (see the module docstring).

    Args:
        solver: A solver built on an :class:`~acdm.ik.solver.IKProblem`.
        targets: ``(N, 4, 4)`` valid rigid transforms.
        q0: ``(N, n)`` start points of the branch's joints (brought into the ranges), or
            ``None`` for the nearest entry of the problem's table of starts
            (:mod:`acdm.ik.seeds`).
        indices: ``(N,)`` global index of each target (for the draws).
        threads: Cores for a batch of at least :data:`PARALLEL_MIN` targets.
    """
    method = _method(type(solver))
    if method is None or not can_compile(type(solver)):
        return None
    p = solver.problem
    lower = np.ascontiguousarray(p.lower, dtype=np.float64)
    upper = np.ascontiguousarray(p.upper, dtype=np.float64)
    if not (np.all(np.isfinite(lower)) and np.all(np.isfinite(upper))):
        return None
    n = p.kernel.n
    N = targets.shape[0]
    table = p.starts if p.starts is not None else start_table(p.kernel, lower, upper)
    cfg, icfg = settings(type(solver), p.tol_pos, p.tol_rot, p.max_iterations, p.restarts,
                         q0 is not None)
    start = (np.empty((N, n)) if q0 is None
             else np.ascontiguousarray(np.asarray(q0, dtype=np.float64).reshape(N, n)))
    q = np.empty((N, n))
    stats = np.empty((N, 3), dtype=np.int64)
    args = (p.kernel.params, lower, upper, np.ascontiguousarray(solver.scale, dtype=float),
            np.ascontiguousarray(solver.joint_scale, dtype=float),
            np.ascontiguousarray(p.weights, dtype=np.float64),
            np.ascontiguousarray(solver.alpha, dtype=np.float64), table.q, table.features,
            distance_weights(p.weights_tuple, p.length_scale), cfg, icfg,
            seed_words(int(p.seed)), np.ascontiguousarray(targets, dtype=np.float64), start,
            np.ascontiguousarray(indices, dtype=np.int64), q, stats)
    solve = _kernels().solve_batch
    if threads > 1 and N >= PARALLEL_MIN:
        # small chunks taken in turn: targets that need restarts take far longer
        chunk = max(4, N // (16 * threads))

        def part(a: int, b: int) -> bool:
            solve(*args[:13], args[13][a:b], args[14][a:b], args[15][a:b], q[a:b], stats[a:b])
            return True

        solve(*args[:13], args[13][:0], args[14][:0], args[15][:0], q[:0], stats[:0])
        run_chunks(part, N, chunk, threads)
    else:
        solve(*args)
    return RawSolution(q, stats[:, 0].astype(bool), stats[:, 1].copy(), stats[:, 2].copy())
