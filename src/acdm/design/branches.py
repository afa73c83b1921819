"""Every IK solution of a target, for the design search's reach check.

The search solves each target numerically (one solution per solve). Where the
candidate's chain has a closed form for the target (:mod:`acdm.ik.closed`: six R
joints of a closed family and a whole pose; three R joints and a position), a solution
``x`` that fails a check (ranges, torques, the workspace box, collisions) is followed
by every other solution of that target, nearest to ``x`` first: the target counts as
reached when *any* of them passes, and settled (no further numeric solves) when
they were all of its solutions. A chain with more joints than the target fixes
(a position on a 6-DOF arm: a continuum of solutions) gets the solutions with the
joints after the first 3 (6 for a pose) held at ``x``'s values — the other arm
branches (elbow up/down, shoulder left/right) of ``x``'s wrist; the numeric attempts
(``ik.attempts``) go on for it, each followed by its own arm branches. Such a target is
then settled (no further numeric solves). Other targets keep the numeric attempts
(``ik.attempts``). Tasks can turn this off (``ik: {every_solution: false}``).

Both evaluation paths use it: :mod:`acdm.design.fast` on numeric chains
(:func:`chain_solutions`) and :func:`acdm.design.evaluate.evaluate` on robots
(:func:`robot_solutions`).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from acdm.design.numeric import NumericChain
from acdm.errors import ModelError
from acdm.ik.closed.fallback import TaskKind
from acdm.ik.closed.partial import DIMENSIONS, Plan, finish, plan, solve_plan
from acdm.ik.closed.reduce import screws_of_kernel
from acdm.kinematics.kernels.layout import KIND_R
from acdm.kinematics.kernels.numpy_kernels import fk_jacobian_batch

__all__ = ["RETRY_STAGES", "chain_solutions", "held", "others", "robot_solutions"]

Array = NDArray[np.float64]

RETRY_STAGES = ("limits", "torque", "workspace", "collision")
"""The checks after which the other solutions are tried (not ``reach`` or ``ik``: a
target the numeric solver could not reach at all ends the evaluation as before)."""

_PLANS: dict[tuple[bytes, str], Plan | None] = {}


def _kind(target: Any) -> TaskKind:
    return "position" if target.position_only else "pose"


def held(kind: TaskKind, x: Array, lower: Array, upper: Array) -> dict[int, float] | None:
    """The joints held at ``x``'s values: those after the first that the task fixes
    (``{}`` when there are none; ``None`` when one of them is outside its range)."""
    need = DIMENSIONS[kind]
    out = {j: float(x[j]) for j in range(need, x.shape[0])}
    if any(not lower[j] <= v <= upper[j] for j, v in out.items()):
        return None
    return out


def _chain_plan(chain: NumericChain, kind: TaskKind, fixed: dict[int, float]
                ) -> Plan | None:
    key = (chain.params.tobytes(), kind)
    if fixed or key not in _PLANS:
        try:
            p: Plan | None = plan(screws_of_kernel(chain.consts, chain.kinds), kind, fixed)
        except ModelError:  # more joints than the task fixes: a continuum
            p = None
        if fixed:  # the held values change the chain: not cached
            return p if p is not None and p.closed else None
        if len(_PLANS) > 4096:
            _PLANS.clear()
        _PLANS[key] = p if p is not None and p.closed else None
    return _PLANS[key]


def others(Q: Array, x: Array) -> Array:
    """The rows of ``Q`` other than ``x`` (the solution already checked)."""
    if not len(Q):
        return Q
    keep = np.max(np.abs(Q - x), axis=1) > 1e-6
    out: Array = Q[keep]
    return out


def chain_solutions(chain: NumericChain, target: Any, x: Array
                    ) -> tuple[Array, bool] | None:
    """Every exact solution of ``target`` on ``chain`` within its ranges, nearest to
    ``x`` first, without ``x`` itself, and whether that is all of them (no joint held
    at ``x``'s values); ``None`` where the chain has no closed form for the target."""
    kind = _kind(target)
    fixed = held(kind, x, chain.lower, chain.upper)
    p = None if fixed is None else _chain_plan(chain, kind, fixed)
    if p is None or fixed is None:
        return None
    revolute = chain.kinds == KIND_R
    T = target.pose
    Q, exact, singular = solve_plan(p, T, x, fixed, chain.lower, chain.upper, revolute, 0,
                                    0)
    index = np.arange(chain.dof)

    def fk(rows: Array) -> Array:
        F: Array = fk_jacobian_batch(chain.consts, chain.kinds, index, rows, False)[0]
        return F

    s = finish(Q, exact, singular, fk, T, kind, chain.length_scale, x, 1e-9, p.family, True)
    return others(s.q[s.exact], x), not fixed


def robot_solutions(robot: Any, target: Any, x: Array) -> tuple[Array, bool] | None:
    """:func:`chain_solutions` for a robot (one arm): ``ikine_all`` with the target's
    mask; ``None`` without a closed form."""
    from acdm.ik.closed.every import ikine_all

    kind = _kind(target)
    lower, upper = robot.qlim
    fixed = held(kind, x, lower, upper)
    if fixed is None:
        return None
    mask = (1, 1, 1, 0, 0, 0) if target.position_only else None
    try:
        s = ikine_all(robot.ik_context, target.pose, x, mask=mask, fixed=fixed or None)
    except ModelError:
        return None
    if s.method != "closed form":
        return None
    return others(s.q[s.exact], x), not fixed
