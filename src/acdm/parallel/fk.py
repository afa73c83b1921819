"""Assembly and forward kinematics of the closed part by Newton iteration.

Forward kinematics: the actuated joints are given; the unknowns are the passive
joints and every platform pose. Damped Newton on the loop-closure equations
(:mod:`acdm.parallel.constraints`) runs from each start until the largest position
error is ≤ ``tol`` (length unit) and the largest rotation error ≤ ``tol`` (rad);
``tol`` is 1e-9 by default, and a few more steps polish the solution while they still
halve the residual.

Starts, in order: the caller's ``q0`` (a full configuration) if given, the reference
assembly, the caller's platform poses (the leg joints from the inverse kinematics
there), then random starts (passive joints at random, every platform where one of its
legs, in turn, puts it), so that other assembly modes are met. Distinct solutions
(distinct platform poses) are the *assembly modes* found; those that break a joint
limit (:mod:`acdm.parallel.limits`) are set apart, never returned as valid. The first
valid solution in start order is the answer. When no start converges the best attempt
is returned with ``converged`` False: the actuated values cannot be assembled (or the
starts were too far).

The reference assembly (used for mobility, for the first FK start, and for the
report) is a configuration that closes every loop: the legs solved for the robot
file's ``platform_home`` poses when given, else damped Newton on every loop joint and
platform from ``q = 0`` (an underdetermined system: the least-norm steps find a nearby
assembled configuration), with a few random restarts.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from acdm.ik.newton import levenberg_marquardt
from acdm.parallel.constraints import LoopProblem, LoopState, loop_equations
from acdm.parallel.geometry import log_so3
from acdm.parallel.ik import PrismaticLeg, platform_ik
from acdm.parallel.limits import Limits
from acdm.parallel.model import ClosedChainModel

__all__ = [
    "Assembly",
    "distinct",
    "finish",
    "fk_starts",
    "forward",
    "random_start",
    "reference_assembly",
    "same_pose",
    "solve",
]

Array = NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class Assembly:
    """A configuration of the mechanism and how well it closes the loops.

    Attributes:
        q: Full joint vector.
        X: Platform poses ``(P, 4, 4)`` in the base frame.
        err_pos: Largest loop position error (length unit).
        err_rot: Largest loop rotation error (rad).
        converged: Both within the tolerance.
        iterations: Newton steps taken.
        violations: Joint limits it breaks, in words (empty: within every limit).
    """

    q: Array
    X: Array
    err_pos: float
    err_rot: float
    converged: bool
    iterations: int
    violations: tuple[str, ...] = ()

    @property
    def error(self) -> float:
        """``max(err_pos, err_rot)``."""
        return max(self.err_pos, self.err_rot)

    @property
    def valid(self) -> bool:
        """Converged and within every limit."""
        return self.converged and not self.violations


def solve(model: ClosedChainModel, q: Array, X: Array, free: Sequence[int], *,
          platforms: Sequence[int] | None = None, tol: float = 1e-9,
          max_iterations: int = 100) -> Assembly:
    """Close the loops from ``(q, X)`` solving for the joints ``free`` and the
    ``platforms`` (default: all)."""
    chosen = tuple(range(model.n_platforms)) if platforms is None else tuple(platforms)
    problem = LoopProblem(model, tuple(free), chosen)
    out = levenberg_marquardt(problem.evaluate, problem.retract, LoopState(q.copy(), X.copy()),
                              tol=tol, max_iterations=max_iterations)
    return Assembly(out.state.q, out.state.X, out.err_pos, out.err_rot, out.converged,
                    out.iterations)


def _homes(model: ClosedChainModel, homes: dict[int, Array], q: Array) -> Array:
    X = model.platform_poses(q)
    for p, T in homes.items():
        X[p] = T
    return X


def reference_assembly(model: ClosedChainModel, homes: dict[int, Array], *,
                       closed: tuple[PrismaticLeg | None, ...], tol: float = 1e-9,
                       restarts: int = 4) -> Assembly:
    """A configuration that closes every loop (see the module docstring); ``homes``:
    nominal poses of some platforms (base frame)."""
    rng = np.random.default_rng(0)
    q0 = np.zeros(model.n_joints)
    loop = model.leg_joints
    starts: list[tuple[Array, Array]] = []
    if homes:
        X = _homes(model, homes, q0)
        mine = tuple(a for a, arc in enumerate(model.arcs) if arc.target in homes)
        if all(model.arcs[a].simple for a in mine) and len(homes) == model.n_platforms:
            q, sols = platform_ik(model, X, q0, closed=closed, rng=rng, tol=tol, arcs=mine)
            if all(s.success for s in sols):
                eq = loop_equations(model, q, X)
                if max(eq.err_pos, eq.err_rot) <= tol:
                    return Assembly(q, X, eq.err_pos, eq.err_rot, True, 0)
            starts.append((q, X))
        else:
            others = [p for p in range(model.n_platforms) if p not in homes]
            found = solve(model, q0, X, loop, platforms=others, tol=tol)
            if found.converged:
                return found
            starts.append((found.q, found.X))
    starts.append((q0, model.platform_poses(q0)))
    for _ in range(restarts):
        q = q0.copy()
        for j in loop:
            q[j] = rng.uniform(-math.pi, math.pi) if model.joint_kinds[j] == "R" \
                else rng.uniform(0.0, model.scale)
        starts.append((q, model.platform_poses(q)))
    best: Assembly | None = None
    for q, X in starts:
        found = solve(model, q, X, loop, tol=tol)
        if best is None or found.error < best.error:
            best = found
        if found.converged:
            return found
    assert best is not None
    return best


def forward(model: ClosedChainModel, q_given: Array, starts: Sequence[tuple[Array, Array]], *,
            tol: float = 1e-9, max_iterations: int = 100,
            limits: Limits | None = None) -> list[Assembly]:
    """Forward kinematics from each start ``(q, X)``: the actuated entries of ``q_given``
    replace the start's, the passive joints and the platforms are solved for. Passive
    angles are returned within π of the first start's (whole turns removed), then moved
    by whole turns into their ranges where that lands inside; the limits each solution
    breaks are recorded."""
    actuated = list(model.actuated_joints)
    passive = model.passive_joints
    out = []
    near = starts[0][0] if starts else q_given
    for q, X in starts:
        start = q.copy()
        start[actuated] = q_given[actuated]
        a = solve(model, start, model.follow(start, q, X), passive, tol=tol,
                  max_iterations=max_iterations)
        out.append(finish(model, a, near, limits))
    return out


def finish(model: ClosedChainModel, a: Assembly, near: Array, limits: Limits | None
           ) -> Assembly:
    """A solution of the forward kinematics as :func:`forward` returns it: passive
    angles within π of ``near`` (whole turns removed), then moved by whole turns into
    their ranges where that lands inside; the limits it breaks recorded (converged
    solutions only)."""
    passive = model.passive_joints
    qa = model.wrap_near(a.q, near, passive)
    bad: tuple[str, ...] = ()
    if limits is not None:
        qa = limits.wrap(qa, passive)
        bad = limits.violations(qa) if a.converged else ()
    return Assembly(qa, a.X, a.err_pos, a.err_rot, a.converged, a.iterations, bad)


def random_start(model: ClosedChainModel, q_given: Array, reference: Assembly, k: int,
                 rng: np.random.Generator) -> tuple[Array, Array]:
    """A random start: passive joints uniform in [−π, π] (D joints spread around the
    reference), every platform where its ``k``-th leg (cyclically) puts it."""
    actuated = list(model.actuated_joints)
    L = model.scale
    q = reference.q.copy()
    q[actuated] = q_given[actuated]
    for j in model.passive_joints:
        q[j] = rng.uniform(-math.pi, math.pi) if model.joint_kinds[j] == "R" \
            else q[j] + rng.normal(0.0, 0.2 * L)
    choice = tuple(model.arcs_of(p)[k % len(model.arcs_of(p))]
                   for p in range(model.n_platforms))
    return q, model.platform_poses(q, choice)


def fk_starts(model: ClosedChainModel, q_given: Array, reference: Assembly,
              poses: Sequence[Array], n_random: int, *, closed: tuple[PrismaticLeg | None, ...],
              rng: np.random.Generator) -> list[tuple[Array, Array]]:
    """Starts for :func:`forward`: the reference, each main-platform pose (base frame;
    the other platforms where their legs put them, the leg joints from the inverse
    kinematics at that pose), then ``n_random`` random ones (:func:`random_start`)."""
    starts = [(reference.q, reference.X)]
    for T in poses:
        X = reference.X.copy()
        X[model.main] = T
        mine = model.arcs_of(model.main)
        if all(model.arcs[a].simple for a in mine):
            q, _ = platform_ik(model, X, reference.q, closed=closed, rng=rng, restarts=0,
                               arcs=mine)
        else:
            others = [p for p in range(model.n_platforms) if p != model.main]
            found = solve(model, reference.q, X, model.leg_joints, platforms=others)
            q, X = found.q, found.X
        starts.append((q, X))
    starts.extend(random_start(model, q_given, reference, k, rng) for k in range(n_random))
    return starts


def same_pose(A: Array, B: Array, scale: float) -> bool:
    """Two sets of platform poses ``(P, 4, 4)`` equal to 1e-6 of the scale and 1e-6 rad."""
    for a, b in zip(A, B, strict=True):
        if np.linalg.norm(a[:3, 3] - b[:3, 3]) > 1e-6 * scale:
            return False
        if np.linalg.norm(log_so3(a[:3, :3] @ b[:3, :3].T)) > 1e-6:
            return False
    return True


def distinct(solutions: Sequence[Assembly], model: ClosedChainModel) -> tuple[Assembly, ...]:
    """The converged solutions with distinct platform poses (1e-6 of the scale, 1e-6
    rad), in the order given: the assembly modes found. Solutions that differ only in
    the passive joints (e.g. the two angle sets of a spherical joint) count once; of
    those, one within the limits is kept when there is one."""
    out: list[Assembly] = []
    for s in solutions:
        if not s.converged:
            continue
        k = next((i for i, t in enumerate(out) if same_pose(s.X, t.X, model.scale)), None)
        if k is None:
            out.append(s)
        elif out[k].violations and not s.violations:
            out[k] = s
    return tuple(out)
