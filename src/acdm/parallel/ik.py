"""Inverse kinematics of the closed part: platform pose → every leg joint, leg by leg.

Given the platform pose ``X`` (carrier frame), leg ``i`` must put its end frame at
``X · A_i``; the legs are independent, so each is solved alone.

- **Closed form** for a *prismatic leg*: one D joint, with R joints before it whose
  axes meet in one point ``a`` (fixed in the carrier frame: a U, an S, or one R) and R
  joints after it whose axes meet in one point ``b`` (fixed in the leg's end frame).
  That is the leg of a UPS (Stewart–Gough) or RPR platform. The distance from ``a`` to
  ``b`` depends on the D value ``d`` alone: ``|b − a|² = d² + 2βd + c²`` with constants
  from the leg at ``q = 0``, so ``d = −β + √(β² − c² + |b − a|²)`` (the longer of the two
  roots: the leg pointing from ``a`` towards ``b``). No real root: the pose is out of
  the leg's reach. The leg's other joints then follow numerically with ``d`` fixed.
- **Numeric** otherwise: damped Newton on the leg's six pose equations from the seed,
  then from ``q = 0``, then from random starts (angles uniform in [−π, π], D values in
  [0, scale]) until one meets the tolerance.

>>> import acdm
>>> robot = acdm.load("examples/stewart-6ups.yaml")  # doctest: +SKIP
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from acdm.ik.newton import levenberg_marquardt
from acdm.parallel.constraints import LoopState, leg_problem
from acdm.parallel.model import ClosedChainModel

__all__ = ["LegSolution", "PrismaticLeg", "platform_ik", "prismatic_leg", "solve_leg"]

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
        """The two D values that give the end frame ``end`` its centre distance, longer
        first; ``None`` when none does (the pose is out of reach)."""
        L2 = float(np.sum((end[:3, :3] @ self.b + end[:3, 3] - self.a) ** 2))
        disc = self.beta**2 - self.c2 + L2
        if disc < 0.0:
            return None
        root = math.sqrt(disc)
        return (-self.beta + root, -self.beta - root)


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


def prismatic_leg(model: ClosedChainModel, leg: int) -> PrismaticLeg | None:
    """The closed-form data of leg ``leg``, or ``None`` when it is not a prismatic leg.

    The detection is geometric (the axes at ``q = 0``) and checked at a second,
    random configuration.
    """
    chain = model.legs[leg].compiled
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
    pl = PrismaticLeg(joint=model.legs[leg].joints[m], a=a, b=b, beta=float(z[m] @ c),
                      c2=float(c @ c))
    q = np.random.default_rng(1).uniform(-1.0, 1.0, chain.dof)
    q[m] = 0.37 * model.scale
    E = chain.end(q)
    distance = float(np.linalg.norm(E[:3, :3] @ b + E[:3, 3] - a))
    expected = math.sqrt(max(q[m] ** 2 + 2 * pl.beta * q[m] + pl.c2, 0.0))
    return pl if abs(distance - expected) <= 1e-9 * model.scale else None


@dataclass(frozen=True, eq=False)
class LegSolution:
    """The inverse kinematics of one leg.

    Attributes:
        leg: The leg's name (its first instance).
        q: The leg's joint values, in the leg's chain order.
        success: Both errors within the tolerance.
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


def _seeds(model: ClosedChainModel, leg: int, first: Array, rng: np.random.Generator,
           restarts: int) -> list[Array]:
    joints = model.legs[leg].joints
    seeds = [first, np.zeros(model.n_joints)]
    for _ in range(restarts):
        q = first.copy()
        for j in joints:
            q[j] = rng.uniform(-math.pi, math.pi) if model.joint_kinds[j] == "R" \
                else rng.uniform(0.0, model.scale)
        seeds.append(q)
    return seeds


def solve_leg(model: ClosedChainModel, leg: int, X: Array, q_seed: Array, *,
              closed: PrismaticLeg | None = None, rng: np.random.Generator | None = None,
              tol: float = 1e-9, restarts: int = 8) -> LegSolution:
    """Joint values of leg ``leg`` that put its end frame at ``X · A_leg``.

    Args:
        model: The closed-chain model.
        leg: Index of the leg.
        X: Platform pose in the carrier frame.
        q_seed: Full joint vector whose leg entries are the first start.
        closed: The leg's closed-form data, if it is a prismatic leg.
        rng: Random starts (default: seeded with 0).
        tol: Position (length unit) and rotation (rad) tolerance.
        restarts: Random starts after the seed and ``q = 0``.
    """
    L = model.legs[leg]
    rng = rng if rng is not None else np.random.default_rng(0)
    fixed: tuple[int, ...] = ()
    start = np.array(q_seed, dtype=np.float64)
    method = "numeric"
    length = None
    if closed is not None:
        roots = closed.lengths(X @ L.anchor_matrix)
        if roots is None:
            return LegSolution(L.name, start[list(L.joints)], False, math.inf, math.inf,
                               "closed-form", f"leg {L.name} cannot reach the platform anchor: "
                               "its centres are farther apart than any length gives")
        length = (closed.joint, roots[0])
        start[closed.joint] = roots[0]
        fixed, method = (closed.joint,), "closed-form"
    problem = leg_problem(model, leg, fixed)
    best = None
    for seed in _seeds(model, leg, start, rng, restarts):
        if length is not None:
            seed[length[0]] = length[1]
        out = levenberg_marquardt(problem.evaluate, problem.retract, LoopState(seed, X), tol=tol)
        if best is None or out.error < best.error:
            best = out
        if out.converged:
            break
    assert best is not None
    q = model.wrap_near(best.state.q, np.asarray(q_seed, dtype=np.float64), L.joints)
    q = q[list(L.joints)]
    if best.converged:
        return LegSolution(L.name, q, True, best.err_pos, best.err_rot, method, "solved")
    return LegSolution(L.name, q, False, best.err_pos, best.err_rot, method,
                       f"leg {L.name} cannot reach the platform anchor: the best of "
                       f"{restarts + 2} starts leaves {best.err_pos:.3g} {model.length_unit} "
                       f"and {best.err_rot:.3g} rad")


def platform_ik(model: ClosedChainModel, X: Array, q0: Array, *,
                closed: tuple[PrismaticLeg | None, ...], rng: np.random.Generator,
                tol: float = 1e-9, restarts: int = 8) -> tuple[Array, tuple[LegSolution, ...]]:
    """Every leg's joints for platform pose ``X`` (carrier frame).

    Returns:
        The full joint vector (``q0`` with the leg joints replaced) and each leg's
        solution (``success`` per leg).
    """
    q = np.array(q0, dtype=np.float64)
    solutions = []
    for i, leg in enumerate(model.legs):
        sol = solve_leg(model, i, X, q, closed=closed[i], rng=rng, tol=tol, restarts=restarts)
        q[list(leg.joints)] = sol.q
        solutions.append(sol)
    return q, tuple(solutions)
