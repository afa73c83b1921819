"""Every real assembly mode of a closed chain (``fkine(..., modes="all")``).

By the mechanism's structure (never its name):

- **Planar 3-RPR** (one closed sum of three simple ``R · D · R`` legs in one plane, the
  D joints actuated): Gosselin's univariate sextic (:mod:`acdm.parallel.sextic`), exact.
- **Stacked planar 3-RPRs** (every closed sum one, each on the base or a platform): the
  product of the stages' modes, each stage's sextic in its carrier frame.
- **A planar loop with three passive R joints** (e.g. the five-bar): a circle–circle
  intersection (:mod:`acdm.parallel.triangle`), exact.
- **Distance legs** (one closed sum whose legs are all simple prismatic legs of six
  joints, e.g. UPS: each leg only fixes the distance of its two centres, the D joints
  actuated): Newton in the platform's six pose coordinates alone, vectorised over
  batches of 512 random poses (positions within the mechanism's size of the reference,
  orientations uniform), until two batches in a row find no new mode.
- **Anything else**: random joint-space starts (:func:`acdm.parallel.batch.random_joints`),
  :data:`BATCH` at a time, each batch one damped Newton in the spanning tree's
  coordinates (:mod:`acdm.parallel.batch_tree`), until :data:`QUIET` starts in a row find
  no new mode (at most :data:`MAX_STARTS`); with several platforms each start first
  closes the loops of all but the main one. Then the combinations of independent legs'
  configurations not met are added (:mod:`acdm.parallel.mode_product`).

The legs of a pose found by a polynomial or the pose search are completed leg by leg
with the platform held (one batch per leg: the reference's passive joints and random
ones as starts),
then everything is polished by the loop-closure Newton, so every mode returned closes
the loops to ``tol``; the joint limits sort them into valid and rejected ones. Of the
solutions with one platform pose (e.g. the two angle sets of a spherical joint), one
within the limits is kept when there is one.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray
from scipy.spatial.transform import Rotation

from acdm.ik.damped import damped_solve
from acdm.parallel.batch import (
    BatchOutcome,
    BatchProblem,
    assembly,
    close_all,
    random_joints,
    solve_batch,
)
from acdm.parallel.batch_tree import TreeProblem
from acdm.parallel.fk import Assembly, forward
from acdm.parallel.geometry import log_so3_batch
from acdm.parallel.ik import PrismaticLeg, solve_leg
from acdm.parallel.limits import Limits
from acdm.parallel.mode_product import Factors, missing_combinations
from acdm.parallel.model import ClosedChainModel
from acdm.parallel.sextic import PlanarRPR, planar_rpr, sextic
from acdm.parallel.triangle import Triangle, triangle
from acdm.parallel.triangle import starts as tri_starts

__all__ = ["BATCH", "MAX_BATCHES", "MAX_STARTS", "QUIET", "PlanarRPR", "all_modes",
           "planar_rpr", "sextic"]

Array = NDArray[np.float64]

MAX_BATCHES = 20
"""Most batches of random poses (distance legs) before the search gives up on
saturation."""

BATCH = 256
"""Random joint-space starts solved together (larger batches cost less per start)."""

QUIET = 128
"""The joint-space search stops when this many starts in a row, in start order, found
no new mode (two of the earlier batches of 64)."""

MAX_STARTS = 1280
"""Most joint-space starts before the search gives up on saturation."""

TRIES = 8
"""Starts per leg when a platform pose is completed (the reference's, then random)."""


def _complete(model: ClosedChainModel, closed: tuple[PrismaticLeg | None, ...],
              reference: Assembly, q_given: Array, X_main: Array, limits: Limits,
              tol: float, rng: np.random.Generator) -> Assembly:
    """The full configuration of a platform pose (every leg simple), polished."""
    X = reference.X.copy()
    X[model.main] = X_main
    q = reference.q.copy()
    actuated = list(model.actuated_joints)
    q[actuated] = q_given[actuated]
    for a, arc in enumerate(model.arcs):
        pl = closed[a]
        sol = solve_leg(model, a, X, q, closed=pl, rng=rng, tol=tol, restarts=2,
                        length=None if pl is None else float(q_given[pl.joint]))
        q[list(arc.local_joints)] = sol.q
    return forward(model, q_given, [(q, X)], tol=tol, limits=limits)[0]


def _distance_legs(model: ClosedChainModel, closed: tuple[PrismaticLeg | None, ...]) -> bool:
    if model.n_platforms != 1 or any(c is None for c in closed):
        return False
    loop_actuated = {j for j in model.actuated_joints if model.loop[j]}
    if loop_actuated != {c.joint for c in closed if c is not None}:
        return False
    return all(a.simple and a.local.dof == 6 for a in model.arcs)


def _pose_newton(model: ClosedChainModel, closed: tuple[PrismaticLeg, ...], C: Array,
                 rho2: Array, p: Array, R: Array, tol: float
                 ) -> tuple[Array, Array, NDArray[np.bool_]]:
    """Batched Newton on ``|R B_i + p − a_i|² = ρ_i²`` (carrier frame): poses and
    whether each converged (distance error ≤ tol)."""
    a = np.array([c.a for c in closed])
    B = np.array([(arc.anchor_matrix @ np.append(c.b, 1.0))[:3]
                  for arc, c in zip(model.arcs, closed, strict=True)])
    rho = np.sqrt(np.maximum(rho2, 0.0))
    for _ in range(40):
        RB = np.einsum("nij,kj->nki", R, B)
        w = RB + p[:, None, :] - a[None]
        f = np.einsum("nki,nki->nk", w, w) - rho2
        J = np.concatenate([2 * w, 2 * np.cross(RB, w)], axis=2)
        step = damped_solve(J, f, np.full(len(p), 1e-12 * float(np.max(rho2))))
        p = p - step[:, :3]
        R = Rotation.from_rotvec(-step[:, 3:]).as_matrix() @ R
    RB = np.einsum("nij,kj->nki", R, B)
    dist = np.linalg.norm(RB + p[:, None, :] - a[None], axis=2)
    ok = np.all(np.abs(dist - rho) <= 1e3 * tol * max(1.0, float(rho.max())), axis=1)
    return p, R, ok



def _matches(X: Array, Y: Array, scale: float) -> NDArray[np.bool_]:
    """Which rows of ``X`` ``(n, P, 4, 4)`` have every platform where ``Y`` ``(P, 4, 4)``
    has it (1e-6 of the scale, 1e-6 rad: :func:`acdm.parallel.fk.same_pose`)."""
    ok = np.ones(len(X), dtype=bool)
    for p in range(Y.shape[0]):
        ok &= np.linalg.norm(X[:, p, :3, 3] - Y[p, :3, 3], axis=1) <= 1e-6 * scale
        R = X[:, p, :3, :3] @ Y[p, :3, :3].T
        ok &= np.linalg.norm(log_so3_batch(R), axis=1) <= 1e-6
    return ok


def _merge(found: list[Assembly], model: ClosedChainModel, out: BatchOutcome, near: Array,
           limits: Limits, factors: Factors | None = None) -> int:
    """Add the converged rows of ``out`` with new platform poses to ``found`` (one
    within the limits per pose when there is one; a known pose outside them is
    replaced by such a row); the row where the last new pose first appears (−1: none),
    or with ``factors``, the last new factor of the leg product."""
    pending = np.nonzero(out.converged)[0]
    added = -1
    while len(pending):
        same = _matches(out.X[pending], out.X[pending[0]], model.scale)
        members, pending = pending[same], pending[~same]
        if factors is not None and factors.add(out.X[members[0]]):
            added = max(added, int(members[0]))
        known = list(np.nonzero(_matches(np.array([a.X for a in found]), out.X[members[0]],
                                         model.scale))[0]) if found else []
        if known and not found[known[0]].violations:
            continue
        best = None
        for i in members:
            a = assembly(model, out, int(i), near, limits)
            if best is None:
                best = a
            if not a.violations:
                best = a
                break
        assert best is not None
        if not known:
            found.append(best)
            if factors is None:
                added = max(added, int(members[0]))
        elif not best.violations:
            found[known[0]] = best
    return added


def _inner_first(model: ClosedChainModel, q: Array) -> Array:
    """Random starts of a mechanism with several platforms (nested or stacked sums) with
    the loops of every platform but the main one closed first (a few loose steps): more
    of them converge (the Delta with parallelograms: about half rather than a sixth)."""
    inner = {p for p in range(model.n_platforms) if p != model.main}
    mine = [a for a, arc in enumerate(model.arcs) if arc.target in inner]
    arcs = tuple(a for a in mine if a not in model.hangs)
    if not arcs:
        return q
    free = tuple(sorted({j for a in mine for j in model.arcs[a].joints
                         if not model.actuated_flags[j]}))
    problem = TreeProblem(model, free, arcs)
    first = solve_batch(problem, q, problem.starts(q), tol=1e-6 * model.scale,
                        max_iterations=30)
    return first.q


def _joint_search(model: ClosedChainModel, reference: Assembly, limits: Limits,
                  q_given: Array, tol: float, rng: np.random.Generator) -> list[Assembly]:
    problem = TreeProblem(model, model.passive_joints)
    factors = Factors.of(model)  # the leg product's: the search saturates those
    found: list[Assembly] = []
    done = last = 0  # starts solved; starts up to the last new mode
    n = BATCH
    while done < MAX_STARTS:
        q0 = random_joints(model, q_given, reference.q, n, rng)
        q0 = _inner_first(model, q0)
        out = solve_batch(problem, q0, problem.starts(q0), tol=tol)
        k = _merge(found, model, out, reference.q, limits, factors)
        last = done + k + 1 if k >= 0 else last
        done += n
        if done - last >= QUIET:
            break
        n = max(QUIET - (done - last), BATCH // 4)  # enough to end the quiet run
    extra = missing_combinations(model, found, tol=tol)
    if extra is not None:
        _merge(found, model, extra, reference.q, limits)
    return found


def complete(model: ClosedChainModel, closed: tuple[PrismaticLeg | None, ...],
             reference: Assembly, q_given: Array, poses: list[Array], limits: Limits,
             tol: float, rng: np.random.Generator) -> list[Assembly]:
    """The full configurations of platform poses (``(P, 4, 4)`` each, base frame; every
    leg simple), polished (module docstring)."""
    if not poses:
        return []
    M = len(poses)
    act = list(model.actuated_joints)
    q = np.tile(reference.q, (M * TRIES, 1))
    q[:, act] = q_given[act]
    X = np.repeat(np.array(poses), TRIES, axis=0)
    rand = np.arange(M * TRIES) % TRIES != 0
    for j in model.passive_joints:
        if model.joint_kinds[j] == "R":
            q[rand, j] = rng.uniform(-math.pi, math.pi, int(rand.sum()))
    held = np.zeros(M, dtype=bool)
    qm = q[::TRIES].copy()
    for a, arc in enumerate(model.arcs):
        free = tuple(j for j in arc.local_joints if not model.actuated_flags[j])
        if not free:
            continue
        out = solve_batch(BatchProblem(model, free, (), (a,)), q, X, tol=tol)
        ok = out.converged.reshape(M, TRIES)
        first = np.argmax(ok, axis=1)
        held |= ~ok.any(axis=1)
        qm[:, list(free)] = out.q.reshape(M, TRIES, -1)[np.arange(M), first][:, list(free)]
    result = close_all(model, qm, X[::TRIES], tol=tol)
    modes = []
    for m in range(M):
        if (held[m] or not result.converged[m]) and model.n_platforms == 1:
            # the leg-by-leg numeric IK instead
            modes.append(_complete(model, closed, reference, q_given, poses[m][0], limits,
                                   tol, rng))
        elif held[m] or not result.converged[m]:  # the loop closure from that start
            modes.append(forward(model, q_given, [(qm[m], poses[m])], tol=tol,
                                 limits=limits)[0])
        else:
            modes.append(assembly(model, result, m, reference.q, limits))
    return modes


def _pose_search(model: ClosedChainModel, closed: tuple[PrismaticLeg, ...],
                 reference: Assembly, q_given: Array, tol: float,
                 rng: np.random.Generator) -> list[Array]:
    C = model.carrier(q_given, model.follow(q_given, reference.q, reference.X), 0)
    rho2 = np.array([c.distance2(float(q_given[c.joint])) for c in closed])
    centre = (np.linalg.inv(C) @ reference.X[model.main])[:3, 3]
    found: list[Array] = []
    quiet = 0
    for _ in range(MAX_BATCHES):
        n = 512
        p0 = centre + rng.uniform(-1.0, 1.0, (n, 3)) * model.scale
        R0 = Rotation.random(n, random_state=rng).as_matrix()  # uniform orientations
        p, R, ok = _pose_newton(model, closed, C, rho2, p0, R0, tol)
        Y = np.tile(np.eye(4), (int(ok.sum()), 1, 1))
        Y[:, :3, :3], Y[:, :3, 3] = R[ok], p[ok]
        X = (C @ Y)[:, None]
        before = len(found)
        for F in found:
            X = X[~_matches(X, F, model.scale)]
        while len(X):
            found.append(X[0])
            X = X[~_matches(X, X[0], model.scale)]
        quiet = quiet + 1 if len(found) == before else 0
        if quiet >= 2:
            break
    return found


def _stages(model: ClosedChainModel, closed: tuple[PrismaticLeg | None, ...],
            reference: Assembly, q_given: Array) -> list[Array] | None:
    """Every platform's poses ``(P, 4, 4)`` of a mechanism whose closed sums are all
    planar 3-RPRs stacked on one another (each on the base or on a platform): the
    product of the stages' modes, each stage's from its own sextic in its carrier frame
    (a stage's modes relative to its carrier do not depend on the modes below it);
    ``None`` for any other mechanism."""
    if model.n_platforms < 2:
        return None
    rprs = [planar_rpr(model, closed, reference, q_given, p) for p in range(model.n_platforms)]
    if any(s is None for s in rprs):
        return None
    combos = [model.follow(q_given, reference.q, reference.X)]
    for piece in model.pieces[1:]:  # a stage after the one it stands on
        p = piece.root
        s = rprs[p]
        assert s is not None
        relative = s.relative(s.distances2(q_given))
        out = []
        for X in combos:
            C = model.carrier(q_given, X, s.arcs[0])
            for Y in relative:
                X2 = X.copy()
                X2[p] = C @ Y
                out.append(X2)
        combos = out
    return combos


def _circle_circle(model: ClosedChainModel, tri: Triangle, reference: Assembly,
                   limits: Limits, q_given: Array, tol: float) -> list[Assembly] | None:
    """The modes of a planar loop with three passive R joints (:mod:`acdm.parallel.triangle`),
    polished; ``None`` when one does not close (then the general search runs)."""
    cands = tri_starts(model, tri, reference, q_given)
    if not cands:
        return []
    out = close_all(model, np.array([c[0] for c in cands]), np.array([c[1] for c in cands]),
                    tol=tol)
    if not out.converged.all():
        return None
    found: list[Assembly] = []
    _merge(found, model, out, reference.q, limits)
    return found


def all_modes(model: ClosedChainModel, closed: tuple[PrismaticLeg | None, ...],
              reference: Assembly, limits: Limits, q_given: Array, *, tol: float,
              rng: np.random.Generator) -> tuple[list[Assembly], str]:
    """Every real assembly mode for the actuated values of ``q_given`` (see the module
    docstring), and how they were found (``"sextic"``, ``"circle-circle"`` or
    ``"multi-start"``)."""
    rpr = planar_rpr(model, closed, reference, q_given)
    if rpr is not None:
        _, poses = rpr.poses(rpr.distances2(q_given))
        return complete(model, closed, reference, q_given, [X[None] for X in poses], limits,
                        tol, rng), "sextic"
    stages = _stages(model, closed, reference, q_given)
    if stages is not None:
        return complete(model, closed, reference, q_given, stages, limits, tol, rng), "sextic"
    tri = triangle(model, reference)
    if tri is not None:
        found = _circle_circle(model, tri, reference, limits, q_given, tol)
        if found is not None:
            return found, "circle-circle"
    if _distance_legs(model, closed):
        legs = tuple(c for c in closed if c is not None)
        poses = _pose_search(model, legs, reference, q_given, tol, rng)
        return complete(model, closed, reference, q_given, poses, limits, tol, rng), \
            "multi-start"
    return _joint_search(model, reference, limits, q_given, tol, rng), "multi-start"
