"""Collision-free inverse kinematics: solve again from new random starts until a
solution is free of collisions (with itself, or with the obstacles).

Attempt ``k`` is a whole IK solve (with its own restarts) seeded ``seed + k``; the first
attempt starts from the caller's ``q0``. The first converged solution that is not in
collision is returned; when every attempt converges into a collision, or none
converges, the result says so in ``reason`` (``success`` False), keeping the best
configuration found (a converged one when there was one).

For a chain with a closed form or an IK-Geo search (``Robot.ikine_all``'s methods
``"closed form"`` and ``"search"``), :func:`first_free` first tries every exact
solution, nearest to ``q0`` first.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace

import numpy as np
from numpy.typing import ArrayLike, NDArray

from acdm.ik.closed.solutions import IKSolutions
from acdm.ik.result import IKResult

__all__ = ["collision_free", "first_free"]


def first_free(solutions: IKSolutions, collides: Callable[[NDArray[np.float64]], bool],
               tol_pos: float, tol_rot: float) -> IKResult | None:
    """The first exact solution (nearest ``q0`` first) within the tolerances that is not
    in collision; ``None`` when there is none. ``reason`` names ``solutions.method``.

    >>> s = IKSolutions(np.array([[0.0], [1.0]]), np.array([True, True]),
    ...                 np.array([False, False]), np.zeros(2), np.zeros(2), "not 6R",
    ...                 "closed form", 1e-9)
    >>> first_free(s, lambda q: bool(q[0] < 0.5), 1e-6, 1e-6).q.tolist()
    [1.0]
    """
    n = len(solutions)
    for i in range(n):
        q = solutions.q[i]
        ok = (solutions.exact[i] and solutions.err_pos[i] <= tol_pos
              and solutions.err_rot[i] <= tol_rot)
        if ok and not collides(q):
            return IKResult(q.copy(), True, 0, 0, float(solutions.err_pos[i]),
                            float(solutions.err_rot[i]),
                            f"converged, collision-free ({solutions.method}: solution "
                            f"{i + 1} of {n}, nearest to q0 first)")
    return None


def collision_free(solve: Callable[[ArrayLike | None, int | None], IKResult],
                   collides: Callable[[NDArray[np.float64]], bool], q0: ArrayLike | None,
                   seed: int | None, attempts: int) -> IKResult:
    """The first collision-free IK solution of up to ``attempts`` solves.

    Args:
        solve: ``solve(q0, seed)``: one IK solve.
        collides: Whether a configuration is in collision.
        q0: Start of the first attempt (``None``: random).
        seed: Seed of the first attempt (``None``: fresh entropy every attempt).
        attempts: How many solves at most (≥ 1).
    """
    converged: list[IKResult] = []
    best: IKResult | None = None
    iterations = 0
    for k in range(max(1, attempts)):
        result = solve(q0 if k == 0 else None, None if seed is None else seed + k)
        iterations += result.iterations
        if result.success:
            if not collides(result.q):
                reason = ("converged, collision-free" if k == 0 else
                          f"converged, collision-free (attempt {k + 1}: the earlier "
                          f"solutions were in collision)")
                return replace(result, iterations=iterations, restarts=k, reason=reason)
            converged.append(result)
        elif best is None or result.err_pos < best.err_pos:
            best = result
    if converged:
        keep = converged[0]
        reason = (f"no collision-free solution: all {len(converged)} solutions found in "
                  f"{attempts} attempts are in collision (q is the first of them)")
    else:
        assert best is not None
        keep = best
        reason = f"no solution in {attempts} attempts ({best.reason})"
    return replace(keep, success=False, iterations=iterations, restarts=attempts - 1,
                   reason=reason)
