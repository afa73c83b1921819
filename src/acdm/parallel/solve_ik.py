"""The inverse kinematics behind :meth:`acdm.parallel.mechanism.ClosedChain.ikine`.

- A platform target (or a tool target on a chain without joints from the main
  platform, which fixes the platform pose) of a mechanism with one closed sum of simple
  legs: the per-leg IK of :mod:`acdm.parallel.ik` (closed form for prismatic legs,
  numeric otherwise).
- Anything else — a tool target with joints after the platform (a hybrid), a target
  with some directions masked out (e.g. the position only), nested or stacked loops:
  every free joint and every platform pose together (:mod:`acdm.parallel.hybrid`), from
  ``q0`` then random restarts, until a solution within the joint limits is found.

Every success of the coupled solve is confirmed in the assembly mode of the start
(``q0``, else the reference assembly; :mod:`acdm.parallel.mode_track`): the forward
kinematics of the returned actuated values, followed from the start, must put the
platforms where the solution has them. A solution in another mode is replaced by one
found by following the target from the start's tool pose in small steps (each solved
from the one before, so the start's mode is kept); when that fails too the answer is
``success=False`` saying so. ``mode="any"`` accepts any mode. (A target that fixes
every platform pose leaves no mode to choose: the per-leg IK is exact.)

The serial joints that carry a closed sum (an arm before it, the joints between two
stages) are not solved for: they stay at ``q0`` and place the sum's carrier. Serial
joints on the tool's chain after the platforms are solved for.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
from numpy.typing import ArrayLike, NDArray

from acdm.errors import ModelError
from acdm.ik.newton import levenberg_marquardt
from acdm.kinematics.chain import Chain
from acdm.kinematics.compiled import CompiledChain
from acdm.parallel.constraints import LoopState, loop_equations
from acdm.parallel.geometry import pose_error
from acdm.parallel.hybrid import ToolProblem
from acdm.parallel.ik import LegSolution, PrismaticLeg, platform_ik
from acdm.parallel.limits import Limits
from acdm.parallel.mode_track import STEPS, same_mode, track_fk
from acdm.parallel.model import ClosedChainModel
from acdm.parallel.results import ParallelIKResult

__all__ = ["carrying_joints", "ikine"]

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


def carrying_joints(m: ClosedChainModel) -> tuple[int, ...]:
    """The serial joints that carry a closed sum (on the path to some leg's carrier)."""
    out: set[int] = set()
    for arc in m.arcs:
        n = arc.carrier_chain().dof
        out.update(j for j in arc.joints[:n] if not m.loop[j])
    return tuple(sorted(out))


def _target_chain(m: ClosedChainModel, frame: str, end_effector: str | None
                  ) -> tuple[int, Chain, tuple[int, ...]]:
    """Where a target hangs: the root platform, the chain from it to the target frame and
    that chain's joints (none for the platform frame itself)."""
    if frame == "platform":
        return m.main, Chain(()), ()
    ee = m.end_effector(end_effector)
    return ee.root, ee.chain, ee.joints


def _free_joints(m: ClosedChainModel, tail_joints: tuple[int, ...]) -> tuple[int, ...]:
    """The joints the coupled solve moves: every loop joint and the tool chain's joints
    that carry no closed sum."""
    held = set(carrying_joints(m))
    return tuple(dict.fromkeys([*m.leg_joints, *(j for j in tail_joints if j not in held)]))


def _result(m: ClosedChainModel, q: Array, X: Array, legs: tuple[LegSolution, ...],
            residual: float, reason: str, success: bool) -> ParallelIKResult:
    return ParallelIKResult(
        success=success, q=q, q_actuated=q[list(m.actuated_joints)],
        passive={m.joint_names[j]: float(q[j]) for j in m.passive_joints},
        platform=X[m.main].copy(), legs=legs, residual=residual, reason=reason,
        platforms={m.platforms[p]: X[p].copy() for p in range(m.n_platforms)})


def _leg_report(m: ClosedChainModel, state: LoopState, tol: float) -> tuple[LegSolution, ...]:
    eq = loop_equations(m, state.q, state.X)
    legs = []
    for i, arc in enumerate(m.arcs):
        r = eq.residual[6 * i:6 * i + 6]
        ep, er = float(np.linalg.norm(r[:3])), float(np.linalg.norm(r[3:]))
        ok = max(ep, er) <= tol
        legs.append(LegSolution(arc.name, state.q[list(arc.local_joints)], ok, ep, er,
                                "numeric", "solved" if ok else f"leg {arc.name} does not close"))
    return tuple(legs)


def _coupled(m: ClosedChainModel, target: Array, root: int, chain: Chain,
             tail_joints: tuple[int, ...], q0: Array, mask: Array, tol: float, restarts: int,
             rng: np.random.Generator, limits: Limits | None) -> ParallelIKResult:
    free = _free_joints(m, tail_joints)
    problem = ToolProblem(m, root, CompiledChain.of(chain), tail_joints, free, target, mask)
    best = None
    out_of_range = ""
    for attempt in range(restarts + 1):
        q = q0.copy()
        if attempt:
            for j in free:
                q[j] += rng.normal(0.0, 0.5) if m.joint_kinds[j] == "R" \
                    else rng.normal(0.0, 0.1 * m.scale)
        out = levenberg_marquardt(problem.evaluate, problem.retract,
                                  LoopState(q, m.platform_poses(q)), tol=tol)
        state = LoopState(m.wrap_near(out.state.q, q0, free), out.state.X)
        if limits is not None:
            state = LoopState(limits.wrap(state.q, free), state.X)
        bad = limits.violations(state.q) if limits is not None and out.converged else ()
        if bad:
            out_of_range = out_of_range or "; ".join(bad)
            continue
        if best is None or out.error < best[1].error:
            best = (state, out)
        if out.converged:
            break
    if best is None:
        q = q0.copy()
        X = m.platform_poses(q)
        return _result(m, q, X, _leg_report(m, LoopState(q, X), tol), float("inf"),
                       f"the target is reached only outside the joint limits ({out_of_range})",
                       False)
    state, out = best
    if out.converged:
        reason = "solved"
    else:
        reason = (f"the target is out of reach: the best of {restarts + 1} starts leaves "
                  f"{out.err_pos:.3g} {m.length_unit} and {out.err_rot:.3g} rad")
        if out_of_range:
            reason += f"; it is reached only outside the joint limits ({out_of_range})"
    return _result(m, state.q, state.X, _leg_report(m, state, tol), out.error, reason,
                   out.converged)


def _in_mode(m: ClosedChainModel, q0: Array, r: ParallelIKResult) -> bool:
    a = track_fk(m, q0, m.platform_poses(q0), r.q_actuated)
    X = np.array([r.platforms[n] for n in m.platforms])
    return a is not None and same_mode(m, a, X)


def _tracked(m: ClosedChainModel, target: Array, root: int, chain: Chain,
             tail_joints: tuple[int, ...], q0: Array, mask: Array, tol: float,
             limits: Limits | None) -> ParallelIKResult | None:
    """The target followed from the start's tool pose in :data:`STEPS` steps, each
    solved from the one before (so the start's assembly mode is kept); ``None`` when a
    step does not converge or the end breaks a limit."""
    from scipy.spatial.transform import Rotation

    free = _free_joints(m, tail_joints)
    compiled = CompiledChain.of(chain)
    X0 = m.platform_poses(q0)
    T0 = m.root_pose(X0, root) @ compiled.end(q0[list(tail_joints)])
    step = pose_error(target, T0)
    state = LoopState(q0.copy(), X0)
    for s in range(1, STEPS + 1):
        T = np.eye(4)
        T[:3, 3] = T0[:3, 3] + step[:3] * (s / STEPS)
        T[:3, :3] = Rotation.from_rotvec(step[3:] * (s / STEPS)).as_matrix() @ T0[:3, :3]
        problem = ToolProblem(m, root, compiled, tail_joints, free, target if s == STEPS
                              else T, mask)
        out = levenberg_marquardt(problem.evaluate, problem.retract, state, tol=tol)
        if not out.converged:
            return None
        state = LoopState(m.wrap_near(out.state.q, q0, free), out.state.X)
    if limits is not None:
        state = LoopState(limits.wrap(state.q, free), state.X)
        if limits.violations(state.q):
            return None
    return _result(m, state.q, state.X, _leg_report(m, state, tol), out.error, "solved", True)


def ikine(m: ClosedChainModel, closed: tuple[PrismaticLeg | None, ...], target: Array,
          frame: str, end_effector: str | None, q0: Array, mask: ArrayLike | None, tol: float,
          restarts: int, rng: np.random.Generator,
          limits: Limits | None = None, mode: str = "start") -> ParallelIKResult:
    """See :meth:`acdm.parallel.mechanism.ClosedChain.ikine` (arguments already checked;
    ``closed``: each arc's closed-form data; ``mode``: ``"start"`` or ``"any"``)."""
    r, coupled = _solve(m, closed, target, frame, end_effector, q0, mask, tol, restarts, rng,
                        limits)
    # a target that fixes every platform pose (the per-leg IK) leaves no mode to choose
    if not r.success or not coupled or mode == "any" or _in_mode(m, q0, r):
        return r
    root, chain, tail_joints = _target_chain(m, frame, end_effector)
    again = _tracked(m, target, root, chain, tail_joints, q0, _mask(mask), tol, limits)
    if again is not None and _in_mode(m, q0, again):
        return again
    tilt = np.degrees(np.linalg.norm(pose_error(r.platform, m.platform_poses(q0)[m.main])[3:]))
    return replace(r, success=False, reason=(
        "the target is reached only in another assembly mode than the start's (the platform "
        f"turned {tilt:.3g}° from the start's; the forward kinematics of these actuated "
        "values, followed from the start, does not reach the target); pass q0 in the mode "
        "wanted, or mode='any'"))


def _solve(m: ClosedChainModel, closed: tuple[PrismaticLeg | None, ...], target: Array,
           frame: str, end_effector: str | None, q0: Array, mask: ArrayLike | None,
           tol: float, restarts: int, rng: np.random.Generator,
           limits: Limits | None = None) -> tuple[ParallelIKResult, bool]:
    """The solution, and whether it came from the coupled solve (every joint and
    platform together) rather than the per-leg IK of a fixed platform pose."""
    weights = _mask(mask)
    root, chain, tail_joints = _target_chain(m, frame, end_effector)
    held = set(carrying_joints(m))
    moving = [j for j in tail_joints if j not in held]
    single = m.n_platforms == 1 and all(a.simple for a in m.arcs)
    if moving or not np.all(weights > 0) or root != m.main or not single:
        return _coupled(m, target, root, chain, tail_joints, q0, weights, tol, restarts, rng,
                        limits), True
    X = m.platform_poses(q0)
    tail = CompiledChain.of(chain).end(q0[list(tail_joints)])
    X[m.main] = target @ np.linalg.inv(tail)
    q, legs = platform_ik(m, X, q0, closed=closed, rng=rng, tol=tol, restarts=restarts,
                          limits=limits)
    success = all(s.success for s in legs)
    residual = max((max(s.err_pos, s.err_rot) for s in legs), default=0.0)
    reason = "solved" if success else "; ".join(s.reason for s in legs if not s.success)
    return _result(m, q, X, legs, residual, reason, success), False
