"""``ikine`` and ``ikine_batch``: the functions behind :meth:`acdm.robot.Robot.ikine`."""

from __future__ import annotations

from typing import Any

from numpy.typing import ArrayLike

from acdm.ik.batch import solve
from acdm.ik.context import IKContext, as_context
from acdm.ik.options import DEFAULT_MAX_ITERATIONS, DEFAULT_RESTARTS, DEFAULT_TOL, make_options
from acdm.ik.result import IKBatchResult, IKResult
from acdm.ik.single import cached_options, ikine_fast, ikine_plain

__all__ = ["ikine", "ikine_args", "ikine_batch"]


def ikine(robot: IKContext | Any, T: ArrayLike, q0: ArrayLike | None = None, *,
          mask: ArrayLike | None = None, restarts: int = DEFAULT_RESTARTS,
          seed: int | None = 0, tol: float | tuple[float, float] = DEFAULT_TOL,
          end_effector: str | int | None = None,
          max_iterations: int = DEFAULT_MAX_ITERATIONS, method: str = "lm") -> IKResult:
    """Joint values that put the tool at pose ``T`` (numerical IK with restarts).

    Args:
        robot: An :class:`~acdm.ik.context.IKContext`, or a robot (anything with one as
            ``ik_context``).
        T: ``(4, 4)`` target pose of the tool in the base frame (length unit).
        q0: Start ``(dof,)``, brought into the ranges (a rotary value by whole turns
            when that lands inside, else clipped); ``None``: the joint values of the
            nearest of a table of poses (:mod:`acdm.ik.seeds`).
        mask: 6 weights or booleans for ``x y z ωx ωy ωz`` in base-frame axes, e.g.
            ``[1, 1, 1, 0, 0, 0]`` for position only; ``None``: all 1.
        restarts: Restarts after the first attempt, spread over the joint ranges
            (:mod:`acdm.ik.ranges`).
        seed: Seed of the random draws (``None``: fresh entropy, not reproducible).
        tol: Tolerance, or ``(tol_pos, tol_rot)``: position in the robot's length unit
            (the default 1e-6 is 1e-6 mm for a mm robot), rotation in rad.
        end_effector: For a tree, the end effector's name or index.
        max_iterations: Iterations per attempt.
        method: ``"lm"`` (Levenberg–Marquardt) or ``"dls"`` (damped least squares).

    Returns:
        An :class:`~acdm.ik.result.IKResult`; ``success`` is checked by forward
        kinematics on the returned ``q``. An unreachable target, or a ``T`` that is
        not a rigid transform (NaN, a non-rotation), gives ``success=False`` and a reason.

    Raises:
        ModelError: ``T`` not of shape ``(4, 4)``, a bad ``q0`` or a bad option.

    >>> from acdm.robot import Robot
    >>> from acdm.io.robot_file import load_description
    >>> import numpy as np
    >>> robot = Robot(load_description({"name": "two-link", "expression": "R1_2 · R2",
    ...                                 "modules": {"R1": {"type": "Type3"},
    ...                                             "R2": {"type": "Type3"}}}))
    >>> T = robot.fkine([0.3, -0.4])
    >>> r = ikine(robot, T, mask=[1, 1, 1, 0, 0, 0])
    >>> r.success, bool(np.allclose(robot.fkine(r.q)[:3, 3], T[:3, 3]))
    (True, True)
    """
    return ikine_args(robot if type(robot) is IKContext else as_context(robot), T, q0, mask,
                      restarts, seed, tol, end_effector, max_iterations, method)


def ikine_args(ik: IKContext, T: ArrayLike, q0: ArrayLike | None, mask: ArrayLike | None,
               restarts: int, seed: int | None, tol: float | tuple[float, float],
               end_effector: str | int | None, max_iterations: int, method: str) -> IKResult:
    """:func:`ikine` with every argument given by position (what ``Robot.ikine`` calls:
    passing them by keyword costs more than a tenth of a solve)."""
    if mask is None:  # one compiled call, the same result as the general path
        fast = ikine_plain(ik, T, q0, tol, restarts, max_iterations, seed, method,
                           end_effector)
        if fast is not None:
            return fast
    options = cached_options(mask=mask, tol=tol, restarts=restarts,
                             max_iterations=max_iterations, seed=seed, method=method)
    fast = ikine_fast(ik, T, q0, options, end_effector)
    if fast is not None:
        return fast
    return solve(ik, T, q0, options, end_effector=end_effector, batch=False, workers=1)[0]


def ikine_batch(robot: IKContext | Any, targets: ArrayLike, q0: ArrayLike | None = None, *,
                mask: ArrayLike | None = None, restarts: int = DEFAULT_RESTARTS,
                seed: int | None = 0, tol: float | tuple[float, float] = DEFAULT_TOL,
                end_effector: str | int | None = None,
                max_iterations: int = DEFAULT_MAX_ITERATIONS, method: str = "lm",
                workers: int | None = None) -> IKBatchResult:
    """:func:`ikine` for ``targets`` of shape ``(N, 4, 4)``, vectorised over the targets.

    ``q0`` may be ``(dof,)`` (shared) or ``(N, dof)``. Batches of at least
    :data:`acdm.ik.batch.PARALLEL_MIN` targets are split over ``workers`` processes
    (default: every core available; ``workers=1`` stays in this process). The answer
    for target ``i`` does not depend on the batch size or on ``workers``.

    Returns:
        An :class:`~acdm.ik.result.IKBatchResult` (arrays; ``result[i]`` is an
        :class:`~acdm.ik.result.IKResult`).
    """
    options = make_options(mask=mask, tol=tol, restarts=restarts, max_iterations=max_iterations,
                           seed=seed, method=method)
    return solve(as_context(robot), targets, q0, options,
                 end_effector=end_effector, batch=True, workers=workers)
