"""Every IK solution of a target, for the design search's reach check.

The search solves each target numerically (one solution per solve). Where the
candidate's chain has every solution of the target (:mod:`acdm.ik.closed`: six R
joints and a whole pose, in closed form for the closed families and by IK-Geo's 1D/2D
searches for the search families "two parallel", "two intersecting" and "general
6R", where the chain has isolated solutions
(:func:`~acdm.ik.closed.search_families.isolated`: not a chain whose Jacobian is rank
deficient everywhere, as many of the README example's two-parallel candidates are;
the search finds nothing there and can take seconds) and only where the search is
compiled; three R joints and a position), a solution ``x`` that fails a check (ranges,
torques, the workspace box, collisions) is followed by every other solution of that
target, nearest to ``x`` first: the target counts as reached when *any* of them
passes. Only exact solutions count (the forward kinematics meets the target to
:data:`~acdm.ik.closed.every.EXACT_TOL` of the reach and rad; a search's least-squares
sample of an unreachable target does not). A closed form's solutions are all of the
target's: the target is then settled (no further numeric solves). A search samples
its angle (1D: 360 samples, 2D: 72 × 72) and could miss a root between samples, so
a target it leaves unsolved keeps the numeric attempts (``ik.attempts``), each failed
one followed by the search again; the search (7 to 33 ms a target) runs only after a
failed check, never up front. A chain with more joints than the target fixes
(a position on a 6-DOF arm: a continuum of solutions) gets the solutions with the
joints after the first 3 (6 for a pose) held at ``x``'s values — the other arm
branches (elbow up/down, shoulder left/right) of ``x``'s wrist; the numeric attempts
(``ik.attempts``) go on for it, each followed by its own arm branches. Other targets
keep the numeric attempts (``ik.attempts``). Tasks can turn this off (``ik:
{every_solution: false}``).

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
        every = p is not None and p.method != "numeric"  # closed form or search
        if fixed:  # the held values change the chain: not cached
            return p if every else None
        if len(_PLANS) > 4096:
            _PLANS.clear()
        _PLANS[key] = p if every else None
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
    ``x`` first, without ``x`` itself, and whether that is all of them (a closed form,
    no joint held at ``x``'s values); ``None`` where the chain has neither a closed
    form nor a search for the target."""
    kind = _kind(target)
    fixed = held(kind, x, chain.lower, chain.upper)
    p = None if fixed is None else _chain_plan(chain, kind, fixed)
    if p is None or fixed is None:
        return None
    revolute = chain.kinds == KIND_R
    T = target.pose
    Q, exact, singular = solve_plan(p, T, x, fixed, chain.lower, chain.upper, revolute, 0,
                                    0, compiled_only=True)
    index = np.arange(chain.dof)

    def fk(rows: Array) -> Array:
        F: Array = fk_jacobian_batch(chain.consts, chain.kinds, index, rows, False)[0]
        return F

    s = finish(Q, exact, singular, fk, T, kind, chain.length_scale, x, 1e-9, p.family, True,
               method=p.method)
    return others(s.q[s.exact], x), not fixed and p.closed


def robot_solutions(robot: Any, target: Any, x: Array) -> tuple[Array, bool] | None:
    """:func:`chain_solutions` for a robot (one arm): ``ikine_all`` with the target's
    mask (:func:`~acdm.ik.closed.partial.task_solutions`, the search only where it is
    compiled); ``None`` without a closed form or a search (``method`` ``"numeric"``)."""
    from acdm.ik.closed.every import SEARCH_FAMILIES, ikine_all, prepared_chain
    from acdm.ik.closed.partial import task_solutions
    from acdm.ik.closed.search_families import isolated

    kind = _kind(target)
    lower, upper = robot.qlim
    fixed = held(kind, x, lower, upper)
    if fixed is None:
        return None
    mask = (1, 1, 1, 0, 0, 0) if target.position_only else None
    ik = robot.ik_context
    try:
        if mask is not None or fixed:  # what ikine_all(mask=, fixed=) calls
            s = task_solutions(ik, target.pose, x, mask=mask, fixed=fixed,
                               compiled_only=True)
        elif (found := prepared_chain(ik, ik.branch(None).end_effector))[1] in \
                SEARCH_FAMILIES:
            if not isolated(found[0]):  # a continuum at every pose: nothing to search
                return None
            s = task_solutions(ik, target.pose, x, compiled_only=True)
        else:
            s = ikine_all(ik, target.pose, x)
    except ModelError:
        return None
    if s.method not in ("closed form", "search"):
        return None
    return others(s.q[s.exact], x), not fixed and s.method == "closed form"
