"""Inverse kinematics of simple legs: platform pose → the leg's joints, leg by leg.

A *simple* leg (:attr:`~acdm.parallel.model.Arc.simple`) is a serial chain from its
sum's carrier to the platform, shared with no other leg: given the platform pose
``X`` and the carrier frame ``C`` (which the joints before the sum fix), it must put its
end frame at ``C⁻¹ · X · A`` in the carrier frame, alone.

- **Closed form** for a *prismatic leg*: one D joint, with R joints before it whose
  axes meet in one point ``a`` (fixed in the carrier frame: a U, an S, or one R) and R
  joints after it whose axes meet in one point ``b`` (fixed in the leg's end frame).
  That is the leg of a UPS (Stewart–Gough) or RPR platform. The distance from ``a`` to
  ``b`` depends on the D value ``d`` alone: ``|b − a|² = d² + 2βd + c²`` with constants
  from the leg at ``q = 0``, so ``d = −β ± √(β² − c² + |b − a|²)`` (the longer root
  first: the leg pointing from ``a`` towards ``b``; the other when the first is outside
  the joint's range). No real root: the pose is out of the leg's reach. The leg's
  other joints then follow numerically with ``d`` fixed.
- **Numeric** otherwise: damped Newton on the leg's six pose equations from the seed,
  then from ``q = 0``, then from random starts (angles uniform in [−π, π], D values in
  [0, scale]) until one meets the tolerance and the joint limits
  (:mod:`acdm.parallel.limits`).

>>> import acdm
>>> robot = acdm.load("examples/stewart-6ups.yaml")  # doctest: +SKIP
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from acdm.ik.newton import Outcome, levenberg_marquardt
from acdm.parallel.constraints import LoopProblem, LoopState
from acdm.parallel.limits import Limits
from acdm.parallel.model import ClosedChainModel

__all__ = ["LegSolution", "PrismaticLeg", "carrier_frame", "platform_ik", "prismatic_leg",
           "solve_leg"]

Array = NDArray[np.float64]


@dataclass(frozen=True)
class PrismaticLeg:
    """Closed-form data of a prismatic leg.

    Attributes:
        joint: Index into ``q`` of its D joint.
        a: The base-side centre, carrier frame (length unit).
        b: The platform-side centre, in the leg's end frame.
        beta: ``u · c`` (``u`` the D axis, ``c = b − a`` at ``q = 0``).
        c2: ``|c|²``.
    """

    joint: int
    a: Array
    b: Array
    beta: float
    c2: float

    def lengths(self, end: Array) -> tuple[float, float] | None:
        """The two D values that give the end frame ``end`` (carrier frame) its centre
        distance, longer first; ``None`` when none does (the pose is out of reach)."""
        L2 = float(np.sum((end[:3, :3] @ self.b + end[:3, 3] - self.a) ** 2))
        disc = self.beta**2 - self.c2 + L2
        if disc < 0.0:
            return None
        root = math.sqrt(disc)
        return (-self.beta + root, -self.beta - root)

    def distance2(self, d: float) -> float:
        """``|b − a|²`` for the D value ``d``."""
        return d * d + 2 * self.beta * d + self.c2


def _meeting_point(z: Array, o: Array, tol: float) -> Array | None:
    """The point all lines ``o_k + t z_k`` pass through (the first line's point for one
    line); ``None`` when they do not meet within ``tol``."""
    if len(z) == 1:
        return np.array(o[0], dtype=np.float64)
    P = [np.eye(3) - np.outer(zk, zk) for zk in z]
    A = np.sum(P, axis=0)
    rhs = np.sum([Pk @ ok for Pk, ok in zip(P, o, strict=True)], axis=0)
    if np.linalg.matrix_rank(A, tol=1e-9) < 3:
        return None
    point = np.linalg.solve(A, rhs)
    if max(float(np.linalg.norm(Pk @ (point - ok))) for Pk, ok in zip(P, o, strict=True)) > tol:
        return None
    return np.asarray(point, dtype=np.float64)


def prismatic_leg(model: ClosedChainModel, arc: int) -> PrismaticLeg | None:
    """The closed-form data of arc ``arc``'s leg, or ``None`` when it is not a simple
    prismatic leg.

    The detection is geometric (the axes at ``q = 0``) and checked at a second,
    random configuration.
    """
    leg = model.arcs[arc]
    if not leg.simple:
        return None
    chain = leg.local
    kinds = chain.joint_kinds
    if kinds.count("D") != 1:
        return None
    m = kinds.index("D")
    if m == 0 or m == len(kinds) - 1:
        return None
    z, o = chain.axis_lines(np.zeros(chain.dof))
    tol = 1e-9 * model.scale
    a = _meeting_point(z[:m], o[:m], tol)
    E0 = chain.end(np.zeros(chain.dof))
    Rt = E0[:3, :3].T
    zb = (Rt @ z[m + 1:].T).T
    ob = (Rt @ (o[m + 1:] - E0[:3, 3]).T).T
    b = _meeting_point(zb, ob, tol)
    if a is None or b is None:
        return None
    c = E0[:3, :3] @ b + E0[:3, 3] - a
    pl = PrismaticLeg(joint=leg.local_joints[m], a=a, b=b, beta=float(z[m] @ c),
                      c2=float(c @ c))
    q = np.random.default_rng(1).uniform(-1.0, 1.0, chain.dof)
    q[m] = 0.37 * model.scale
    E = chain.end(q)
    distance = float(np.linalg.norm(E[:3, :3] @ b + E[:3, 3] - a))
    expected = math.sqrt(max(pl.distance2(q[m]), 0.0))
    return pl if abs(distance - expected) <= 1e-9 * model.scale else None


@dataclass(frozen=True, eq=False)
class LegSolution:
    """The inverse kinematics of one leg.

    Attributes:
        leg: The leg's name.
        q: The leg's joint values, in the leg's chain order (``Arc.local_joints``).
        success: Both errors within the tolerance and every joint within its limits.
        err_pos: Position error of the leg's end frame (length unit).
        err_rot: Rotation error (rad).
        method: ``"closed-form"`` (the actuated length from the formula) or ``"numeric"``.
        reason: ``"solved"`` or why not, in words.
    """

    leg: str
    q: Array
    success: bool
    err_pos: float
    err_rot: float
    method: str
    reason: str


def carrier_frame(model: ClosedChainModel, arc: int, q: Array, X: Array) -> Array:
    """The carrier frame of arc ``arc``'s leg in the base frame."""
    leg = model.arcs[arc]
    carrier = leg.carrier_chain()
    from acdm.kinematics.chain import fk

    n = carrier.dof
    return model.root_pose(X, leg.root) @ fk(carrier, q[list(leg.joints[:n])])


def _seeds(model: ClosedChainModel, joints: tuple[int, ...], first: Array,
           rng: np.random.Generator, restarts: int) -> list[Array]:
    zero = first.copy()
    zero[list(joints)] = 0.0
    seeds = [first, zero]
    for _ in range(restarts):
        q = first.copy()
        for j in joints:
            q[j] = rng.uniform(-math.pi, math.pi) if model.joint_kinds[j] == "R" \
                else rng.uniform(0.0, model.scale)
        seeds.append(q)
    return seeds


def solve_leg(model: ClosedChainModel, arc: int, X: Array, q_seed: Array, *,
              closed: PrismaticLeg | None = None, rng: np.random.Generator | None = None,
              tol: float = 1e-9, restarts: int = 8, limits: Limits | None = None,
              length: float | None = None) -> LegSolution:
    """Joint values of arc ``arc``'s simple leg that put its end frame at
    ``X[target] · A``.

    Args:
        model: The closed-chain model.
        arc: Index of the arc (a simple leg).
        X: Platform poses ``(P, 4, 4)``, base frame.
        q_seed: Full joint vector whose leg entries are the first start (its carrier
            joints place the carrier).
        closed: The leg's closed-form data, if it is a prismatic leg.
        rng: Random starts (default: seeded with 0).
        tol: Position (length unit) and rotation (rad) tolerance.
        restarts: Random starts after the seed and ``q = 0``.
        limits: Joint limits the solution must keep (wrapped by whole turns first).
        length: For a prismatic leg, the D value to keep (the root nearest it is used):
            the completion of an assembly mode whose leg lengths are given.
    """
    leg = model.arcs[arc]
    joints = leg.local_joints
    rng = rng if rng is not None else np.random.default_rng(0)
    start = np.array(q_seed, dtype=np.float64)
    lengths: list[float | None] = [None]
    method = "numeric"
    if closed is not None:
        C = carrier_frame(model, arc, start, X)
        roots = closed.lengths(np.linalg.inv(C) @ X[leg.target] @ leg.anchor_matrix)
        if roots is None:
            return LegSolution(leg.name, start[list(joints)], False, math.inf, math.inf,
                               "closed-form", f"leg {leg.name} cannot reach the platform anchor: "
                               "its centres are farther apart than any length gives")
        lengths, method = list(roots), "closed-form"
        if length is not None:
            keep = float(length)
            lengths = [min(roots, key=lambda d: abs(d - keep))]
    best: Outcome[LoopState] | None = None
    out_of_range = ""
    for length in lengths:
        fixed = {closed.joint} if closed is not None and length is not None else set()
        problem = LoopProblem(model, tuple(j for j in joints if j not in fixed), (), (arc,))
        for seed in _seeds(model, joints, start, rng, restarts):
            if closed is not None and length is not None:
                seed[closed.joint] = length
            out = levenberg_marquardt(problem.evaluate, problem.retract, LoopState(seed, X),
                                      tol=tol)
            q = model.wrap_near(out.state.q, start, joints)
            if limits is not None:
                q = limits.wrap(q, joints)
            out = Outcome(LoopState(q, X), out.err_pos, out.err_rot, out.iterations,
                          out.converged)
            bad = limits.violations(q, joints) if limits is not None and out.converged else ()
            if bad:
                out_of_range = out_of_range or "; ".join(bad)
                continue
            if best is None or out.error < best.error:
                best = out
            if out.converged:
                return LegSolution(leg.name, q[list(joints)], True, out.err_pos, out.err_rot,
                                   method, "solved")
    if best is None:
        return LegSolution(leg.name, start[list(joints)], False, math.inf, math.inf, method,
                           f"leg {leg.name} reaches the platform anchor only outside its joint "
                           f"limits ({out_of_range})")
    reason = (f"leg {leg.name} cannot reach the platform anchor: the best of {restarts + 2} "
              f"starts leaves {best.err_pos:.3g} {model.length_unit} and {best.err_rot:.3g} rad")
    if out_of_range:
        reason += f"; it reaches it only outside its joint limits ({out_of_range})"
    return LegSolution(leg.name, best.state.q[list(joints)], False, best.err_pos, best.err_rot,
                       method, reason)


def platform_ik(model: ClosedChainModel, X: Array, q0: Array, *,
                closed: tuple[PrismaticLeg | None, ...], rng: np.random.Generator,
                tol: float = 1e-9, restarts: int = 8, limits: Limits | None = None,
                arcs: tuple[int, ...] | None = None) -> tuple[Array, tuple[LegSolution, ...]]:
    """Every simple leg's joints for platform poses ``X`` (base frame).

    Args:
        arcs: The arcs to solve (default: all; each must be simple).

    Returns:
        The full joint vector (``q0`` with the legs' joints replaced) and each leg's
        solution (``success`` per leg).
    """
    q = np.array(q0, dtype=np.float64)
    solutions = []
    for a in range(len(model.arcs)) if arcs is None else arcs:
        sol = solve_leg(model, a, X, q, closed=closed[a], rng=rng, tol=tol, restarts=restarts,
                        limits=limits)
        q[list(model.arcs[a].local_joints)] = sol.q
        solutions.append(sol)
    return q, tuple(solutions)
