"""The inverse kinematics behind :meth:`acdm.parallel.mechanism.ClosedChain.ikine`.

- Platform target (or a tool target on a tail without joints, which fixes the
  platform pose): the per-leg IK of :mod:`acdm.parallel.ik` (closed form for
  prismatic legs, numeric otherwise).
- Tool target on a hybrid (joints after the platform), or a target with some
  directions masked out (e.g. the position only): every joint and the platform pose
  together (:mod:`acdm.parallel.hybrid`), from ``q0`` then random restarts.

The prefix joints (a serial arm carrying the closed part) are not solved for: they
stay at ``q0`` and place the carrier frame.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from acdm.errors import ModelError
from acdm.ik.newton import levenberg_marquardt
from acdm.kinematics import forward
from acdm.kinematics.chain import Chain
from acdm.kinematics.compiled import CompiledChain
from acdm.parallel.constraints import LoopState, loop_equations
from acdm.parallel.hybrid import ToolProblem
from acdm.parallel.ik import LegSolution, PrismaticLeg, platform_ik
from acdm.parallel.model import ClosedChainModel
from acdm.parallel.results import ParallelIKResult

__all__ = ["ikine"]

Array = NDArray[np.float64]


def _mask(mask: ArrayLike | None) -> Array:
    if mask is None:
        return np.ones(6)
    try:
        w = np.asarray(mask, dtype=np.float64)
    except (TypeError, ValueError):
        raise ModelError(f"mask must be 6 weights, got {mask!r}") from None
    if w.shape != (6,) or not np.all(np.isfinite(w)) or np.any(w < 0) or not np.any(w > 0):
        raise ModelError(f"mask must be 6 finite non-negative weights, not all zero; got {mask!r}")
    return w


def _result(m: ClosedChainModel, q: Array, X: Array, C: Array, legs: tuple[LegSolution, ...],
            residual: float, reason: str, success: bool) -> ParallelIKResult:
    return ParallelIKResult(
        success=success, q=q, q_actuated=q[list(m.actuated_joints)],
        passive={m.joint_names[j]: float(q[j]) for j in m.passive_joints}, platform=C @ X,
        legs=legs, residual=residual, reason=reason)


def _coupled(m: ClosedChainModel, target: Array, chain: Chain, tail_joints: tuple[int, ...],
             q0: Array, mask: Array, tol: float, restarts: int,
             rng: np.random.Generator) -> ParallelIKResult:
    C = m.carrier(q0)
    problem = ToolProblem(m, CompiledChain.of(chain), tail_joints, np.linalg.inv(C) @ target,
                          mask)
    leg0 = m.legs[0]
    free = [*m.leg_joints, *tail_joints]
    best = None
    for attempt in range(restarts + 1):
        q = q0.copy()
        if attempt:
            for j in free:
                q[j] += rng.normal(0.0, 0.5) if m.joint_kinds[j] == "R" \
                    else rng.normal(0.0, 0.1 * m.scale)
        X = leg0.compiled.end(q[list(leg0.joints)]) @ np.linalg.inv(leg0.anchor_matrix)
        out = levenberg_marquardt(problem.evaluate, problem.retract, LoopState(q, X), tol=tol)
        if best is None or out.error < best.error:
            best = out
        if out.converged:
            break
    assert best is not None
    state = LoopState(m.wrap_near(best.state.q, q0, tuple(free)), best.state.X)
    eq = loop_equations(m, state.q, state.X)
    legs = []
    for i, leg in enumerate(m.legs):
        r = eq.residual[6 * i:6 * i + 6]
        ep, er = float(np.linalg.norm(r[:3])), float(np.linalg.norm(r[3:]))
        ok = max(ep, er) <= tol
        legs.append(LegSolution(leg.name, state.q[list(leg.joints)], ok, ep, er, "numeric",
                                "solved" if ok else f"leg {leg.name} does not close"))
    if best.converged:
        reason = "solved"
    else:
        reason = (f"the tool target is out of reach: the best of {restarts + 1} starts leaves "
                  f"{best.err_pos:.3g} {m.length_unit} and {best.err_rot:.3g} rad")
    return _result(m, state.q, state.X, C, tuple(legs), best.error, reason, best.converged)


def ikine(m: ClosedChainModel, closed: tuple[PrismaticLeg | None, ...], target: Array,
          frame: str, end_effector: str | None, q0: Array, mask: ArrayLike | None, tol: float,
          restarts: int, rng: np.random.Generator) -> ParallelIKResult:
    """See :meth:`acdm.parallel.mechanism.ClosedChain.ikine` (arguments already checked;
    ``closed``: each leg's closed-form data)."""
    weights = _mask(mask)
    ee = m.tail.branch(end_effector).name
    C = m.carrier(q0)
    tail_q = q0[list(m.tail_joints)]
    if frame == "tool" and m.tail.joints(ee):
        tail_joints = tuple(m.tail_joints[k] for k in m.tail.joints(ee))
        return _coupled(m, target, m.tail.chain(ee), tail_joints, q0, weights, tol,
                        restarts, rng)
    if not np.all(weights > 0):
        chain = Chain(()) if frame == "platform" else m.tail.chain(ee)
        return _coupled(m, target, chain, (), q0, weights, tol, restarts, rng)
    X = np.linalg.inv(C) @ target
    if frame == "tool":
        X = X @ np.linalg.inv(forward.fkine(m.tail, tail_q, ee))
    q, legs = platform_ik(m, X, q0, closed=closed, rng=rng, tol=tol,
                          restarts=restarts)
    success = all(s.success for s in legs)
    residual = max((max(s.err_pos, s.err_rot) for s in legs), default=0.0)
    reason = "solved" if success else "; ".join(s.reason for s in legs if not s.success)
    return _result(m, q, X, C, legs, residual, reason, success)
