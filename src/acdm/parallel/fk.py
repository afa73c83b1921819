"""Assembly and forward kinematics of the closed part by Newton iteration.

Forward kinematics: the actuated joints are given; the unknowns are the passive
joints and the platform pose ``X``. Damped Newton on the loop-closure equations
(:mod:`acdm.parallel.constraints`) runs from each start until the largest position
error is ≤ ``tol`` (length unit) and the largest rotation error ≤ ``tol`` (rad);
``tol`` is 1e-9 by default. A start is a platform pose whose leg joints come from
the per-leg inverse kinematics at that pose (:func:`~acdm.parallel.ik.platform_ik`),
with the actuated joints then set to the given values.

Starts, in order: the caller's ``q0`` (a full configuration) if given, the reference
assembly, the caller's platform poses, then random starts (passive joints at random,
the platform where one leg puts it), so that other assembly modes are met. Distinct
solutions are the *assembly modes* found; the first solution in start order is the
answer. When no start converges the best attempt is returned with ``converged``
False: the actuated values cannot be assembled (or the starts were too far).

The reference assembly (used for mobility, for the first FK start, and for the
report) is a configuration that closes every loop: the per-leg IK at the robot
file's ``platform_home`` when given, else damped Newton on all leg joints and the
platform pose from ``q = 0`` (an underdetermined system: the least-norm steps find a
nearby assembled configuration), with a few random restarts.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from acdm.ik.newton import levenberg_marquardt
from acdm.parallel.constraints import (
    RANK_TOL,
    LoopProblem,
    LoopState,
    loop_equations,
    null_space,
    scaled_jacobian,
)
from acdm.parallel.geometry import log_so3
from acdm.parallel.ik import PrismaticLeg, platform_ik
from acdm.parallel.model import ClosedChainModel

__all__ = [
    "Assembly",
    "distinct",
    "fk_starts",
    "forward",
    "motion_basis",
    "reference_assembly",
    "solve",
]

Array = NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class Assembly:
    """A configuration of the closed part and how well it closes the loops.

    Attributes:
        q: Full joint vector.
        X: Platform pose in the carrier frame.
        err_pos: Largest loop position error (length unit).
        err_rot: Largest loop rotation error (rad).
        converged: Both within the tolerance.
        iterations: Newton steps taken.
    """

    q: Array
    X: Array
    err_pos: float
    err_rot: float
    converged: bool
    iterations: int

    @property
    def error(self) -> float:
        """``max(err_pos, err_rot)``."""
        return max(self.err_pos, self.err_rot)


def solve(model: ClosedChainModel, q: Array, X: Array, free: Sequence[int], *,
          tol: float = 1e-9, max_iterations: int = 100) -> Assembly:
    """Close the loops from ``(q, X)`` solving for the joints ``free`` and the platform."""
    problem = LoopProblem(model, tuple(free), platform=True)
    out = levenberg_marquardt(problem.evaluate, problem.retract, LoopState(q.copy(), X.copy()),
                              tol=tol, max_iterations=max_iterations)
    return Assembly(out.state.q, out.state.X, out.err_pos, out.err_rot, out.converged,
                    out.iterations)


def motion_basis(model: ClosedChainModel, q: Array, X: Array) -> Array:
    """Orthonormal basis ``(6, m)`` of the platform twists the loops allow at an
    assembled configuration (scaled: ``v`` divided by the model's scale)."""
    _, null = null_space(scaled_jacobian(model, q, X))
    platform = null[-6:]
    if platform.size == 0:
        return np.zeros((6, 0))
    U, sv, _ = np.linalg.svd(platform, full_matrices=False)
    return np.asarray(U[:, sv > RANK_TOL], dtype=np.float64)


def reference_assembly(model: ClosedChainModel, home: Array | None, *,
                       closed: tuple[PrismaticLeg | None, ...], tol: float = 1e-9,
                       restarts: int = 4) -> Assembly:
    """A configuration that closes every loop (see the module docstring)."""
    rng = np.random.default_rng(0)
    q0 = np.zeros(model.n_joints)
    starts: list[tuple[Array, Array]] = []
    if home is not None:
        q, sols = platform_ik(model, home, q0, closed=closed, rng=rng, tol=tol)
        if all(s.success for s in sols):
            eq = loop_equations(model, q, home)
            return Assembly(q, home.copy(), eq.err_pos, eq.err_rot, True, 0)
        starts.append((q, home))
    first = model.legs[0]
    E0 = loop_equations(model, q0, np.eye(4), legs=(0,)).ends[0]
    starts.append((q0, E0 @ np.linalg.inv(first.anchor_matrix)))
    for _ in range(restarts):
        q = q0.copy()
        for j in model.leg_joints:
            q[j] = rng.uniform(-math.pi, math.pi) if model.joint_kinds[j] == "R" \
                else rng.uniform(0.0, model.scale)
        E = loop_equations(model, q, np.eye(4), legs=(0,)).ends[0]
        starts.append((q, E @ np.linalg.inv(first.anchor_matrix)))
    best: Assembly | None = None
    for q, X in starts:
        found = solve(model, q, X, model.leg_joints, tol=tol)
        if best is None or found.error < best.error:
            best = found
        if found.converged:
            return found
    assert best is not None
    return best


def forward(model: ClosedChainModel, q_given: Array, starts: Sequence[tuple[Array, Array]], *,
            tol: float = 1e-9, max_iterations: int = 100) -> list[Assembly]:
    """Forward kinematics from each start ``(q, X)``: the actuated entries of ``q_given``
    replace the start's, the passive joints and the platform are solved for. Passive
    angles are returned within π of the first start's (whole turns removed)."""
    actuated = list(model.actuated_joints)
    out = []
    near = starts[0][0] if starts else q_given
    for q, X in starts:
        start = q.copy()
        start[actuated] = q_given[actuated]
        a = solve(model, start, X, model.passive_joints, tol=tol, max_iterations=max_iterations)
        out.append(Assembly(model.wrap_near(a.q, near, model.passive_joints), a.X, a.err_pos,
                            a.err_rot, a.converged, a.iterations))
    return out


def fk_starts(model: ClosedChainModel, q_given: Array, reference: Assembly,
              poses: Sequence[Array], n_random: int, *, closed: tuple[PrismaticLeg | None, ...],
              rng: np.random.Generator) -> list[tuple[Array, Array]]:
    """Starts for :func:`forward`: the reference, each platform pose (carrier frame; leg
    joints from the per-leg IK there), then ``n_random`` random ones: passive joints
    uniform in [−π, π] (D joints spread around the reference), the platform where one
    leg (in turn) puts it."""
    starts = [(reference.q, reference.X)]
    for X in poses:
        q, _ = platform_ik(model, X, reference.q, closed=closed, rng=rng, restarts=0)
        starts.append((q, X))
    actuated = list(model.actuated_joints)
    L = model.scale
    for k in range(n_random):
        q = reference.q.copy()
        q[actuated] = q_given[actuated]
        for j in model.passive_joints:
            q[j] = rng.uniform(-math.pi, math.pi) if model.joint_kinds[j] == "R" \
                else q[j] + rng.normal(0.0, 0.2 * L)
        leg = model.legs[k % len(model.legs)]
        X = leg.compiled.end(q[list(leg.joints)]) @ np.linalg.inv(leg.anchor_matrix)
        starts.append((q, X))
    return starts


def _same(a: Assembly, b: Assembly, model: ClosedChainModel) -> bool:
    if np.linalg.norm(a.X[:3, 3] - b.X[:3, 3]) > 1e-6 * model.scale:
        return False
    return bool(np.linalg.norm(log_so3(a.X[:3, :3] @ b.X[:3, :3].T)) <= 1e-6)


def distinct(solutions: Sequence[Assembly], model: ClosedChainModel) -> tuple[Assembly, ...]:
    """The converged solutions with distinct platform poses (1e-6 of the scale, 1e-6
    rad), in the order given: the assembly modes found. Solutions that differ only in
    the passive joints (e.g. the two angle sets of a spherical joint) count once."""
    out: list[Assembly] = []
    for s in solutions:
        if s.converged and not any(_same(s, t, model) for t in out):
            out.append(s)
    return tuple(out)
