"""``ikine_all``: every solution of one target, closed form where the family has one.

Flow: the chain's axes and family are derived once per end effector (cached on the
:class:`~acdm.ik.context.IKContext`). A family with a closed form here (spherical wrist
with 2 ∥ 3 or 1 ∩ 2; 2 ∥ 3 ∥ 4 with 5 ∩ 6; either read from the tool back) gives up
to 8 angle sets in ``(−π, π]``; the joint ranges then act as geometry: each angle
takes every whole-turn shift that lands in its range, and a set with an angle that
lands in none is dropped. Every solution is checked by the compiled forward
kinematics; ``exact`` needs every subproblem solved and the pose within ``tol`` of
the reach. Any other chain gets the union of numeric solves from many starts
(``method="numeric"``, ``exact`` False). Solutions come sorted by distance to ``q0``.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from acdm.errors import ModelError
from acdm.ik.closed import compiled
from acdm.ik.closed.screws import ScrewChain, screw_chain
from acdm.ik.closed.solutions import IKSolutions
from acdm.ik.closed.spherical import spherical_ik
from acdm.ik.closed.structure import ChainStructure, Family, chain_structure, family_of
from acdm.ik.closed.three_parallel import three_parallel_ik
from acdm.ik.closed.wrist import Candidate
from acdm.ik.context import IKContext, as_context
from acdm.ik.error import rotation_vector
from acdm.kinematics import evaluate
from acdm.kinematics.kernels import backend

__all__ = ["CLOSED", "CLOSED_FAMILIES", "EXACT_TOL", "ClosedForm", "closed_form", "ikine_all",
           "ikine_all_batch",
           "prepared_chain", "prepared_structure"]

Array = NDArray[np.float64]
_ACTIVE = backend.ACTIVE

EXACT_TOL = 1e-9
"""A solution is exact when its pose is within ``EXACT_TOL`` × reach and rad."""

MAX_TURN_COMBINATIONS = 4096
"""At most this many whole-turn variants of one angle set (ranges wider than 2π)."""

Solver = Callable[[ScrewChain, Array, Array], list[Candidate]]


@dataclass(frozen=True)
class ClosedForm:
    """How one family is solved in closed form.

    Attributes:
        solve: ``solve(chain, T, free)``: every angle set ``(q, exact, degenerate)`` of
            the target ``T`` (numpy; the reference).
        kernel: The family's code in :mod:`acdm.ik.kernels.closed_kernel` (the compiled
            path, :mod:`acdm.ik.closed.compiled`), 0 for none (numpy only).
    """

    solve: Solver
    kernel: int = 0


def _spherical_parallel(s: ScrewChain, T: Array, free: Array) -> list[Candidate]:
    return spherical_ik(s, T, True, free)


def _spherical_intersecting(s: ScrewChain, T: Array, free: Array) -> list[Candidate]:
    return spherical_ik(s, T, False, free)


#: The families solved in closed form here, and how (the dispatch table).
CLOSED: dict[Family, ClosedForm] = {
    "spherical + two parallel": ClosedForm(_spherical_parallel, 1),
    "spherical + two intersecting": ClosedForm(_spherical_intersecting, 2),
    "three parallel + two intersecting": ClosedForm(three_parallel_ik, 3),
}

CLOSED_FAMILIES: tuple[Family, ...] = tuple(CLOSED)
"""The families solved in closed form here (the others: numeric union)."""


def prepared_chain(ik: IKContext, name: str) -> tuple[ScrewChain, Family, bool]:
    """The axes of end effector ``name``'s chain, its family and whether the closed
    form reads it from the tool back (then the axes are the reversed chain's); cached
    on ``ik``."""
    key = ("closed form", name)
    found = ik.prepared.get(key)
    if found is None:
        s = screw_chain(ik.model.chain(name))
        family = family_of(s)
        reverse = False
        if family not in CLOSED and family != "not 6R":
            back = family_of(s.reversed())
            if back in CLOSED:
                s, family, reverse = s.reversed(), back, True
        found = ik.prepared[key] = (s, family, reverse)
    return found


def prepared_structure(ik: IKContext, name: str) -> ChainStructure:
    """The :class:`~acdm.ik.closed.structure.ChainStructure` of end effector ``name``'s
    chain (exact for exact models), cached on ``ik`` (behind ``Robot.ik_structure``)."""
    key = ("structure", name)
    found: ChainStructure | None = ik.prepared.get(key)
    if found is None:
        found = ik.prepared[key] = chain_structure(ik.model.chain(name))
    return found


def closed_form(s: ScrewChain, family: Family, T: Array, free: Array) -> list[Candidate]:
    """The closed-form angle sets of ``family`` for the target ``T`` (``[]`` for a
    family without one here)."""
    form = CLOSED.get(family)
    return [] if form is None else form.solve(s, T, free)


def _turns(q: Array, lower: Array, upper: Array, revolute: NDArray[np.bool_]
           ) -> list[Array]:
    """Every whole-turn shift of ``q``'s rotary angles inside the ranges (plain floats:
    this runs for every solution)."""
    options: list[list[float]] = []
    count = 1
    turn = 2 * math.pi
    for v, lo, hi, r in zip(q.tolist(), lower.tolist(), upper.tolist(), revolute.tolist(),
                            strict=True):
        if not r:
            values = [v] if lo <= v <= hi else []
        else:
            first = math.ceil((lo - v) / turn - 1e-12)
            last = math.floor((hi - v) / turn + 1e-12)
            values = [min(max(v + turn * n, lo), hi) for n in range(first, last + 1)]
        if not values:
            return []
        count *= len(values)
        options.append(values)
    if count > MAX_TURN_COMBINATIONS:
        raise compiled.too_many_turns(count, MAX_TURN_COMBINATIONS)
    if count == 1:
        return [np.array([o[0] for o in options])]
    return [np.array(c) for c in itertools.product(*options)]


def _numeric(ik: IKContext, T: Array, name: str, starts: int, seed: int
             ) -> tuple[Array, NDArray[np.bool_]]:
    from acdm.ik.api import ikine_batch

    b = ik.branch(name)
    rng = np.random.default_rng(seed)
    q0 = rng.uniform(ik.qlim[0], ik.qlim[1], (starts, ik.dof))
    r = ikine_batch(ik, np.broadcast_to(T, (starts, 4, 4)).copy(), q0, restarts=2,
                    seed=seed, end_effector=name, workers=1)
    q = r.q[r.success][:, list(b.joints)]
    return q, np.zeros(len(q), dtype=bool)


def _unique(q: Array, exact: NDArray[np.bool_], tol: float) -> list[int]:
    """Indices (ascending) of the rows of ``q`` kept when rows within ``tol`` (max over
    joints) are one solution: an exact row before an approximate one, else the first."""
    keep: list[int] = []
    for i in np.argsort(~exact, kind="stable").tolist():  # exact ones first
        if not keep or bool(np.all(np.max(np.abs(q[keep] - q[i]), axis=1) > tol)):
            keep.append(i)
    keep.sort()
    return keep


def _closed_call(ik: IKContext, end_effector: str | int | None
                 ) -> compiled.ClosedCall | Literal[False]:
    """The compiled call of ``end_effector``'s chain, or False when its family has no
    kernel; cached on ``ik`` by the argument itself (the lookup of the fast path)."""
    b = ik.branch(end_effector)
    s, family, reverse = prepared_chain(ik, b.end_effector)
    form = CLOSED.get(family)
    found: compiled.ClosedCall | Literal[False] = False
    if form is not None and form.kernel:
        found = compiled.closed_call(ik, b, s, family, reverse, form.kernel,
                                     MAX_TURN_COMBINATIONS)
    ik.prepared[("closed all", end_effector)] = found
    return found


def ikine_all(robot: IKContext | Any, T: ArrayLike, q0: ArrayLike | None = None, *,
              end_effector: str | int | None = None, tol: float = EXACT_TOL,
              starts: int = 64, seed: int = 0) -> IKSolutions:
    """Every joint vector that puts the tool at pose ``T``, nearest to ``q0`` first.

    Args:
        robot: An :class:`~acdm.ik.context.IKContext`, or a robot.
        T: ``(4, 4)`` target tool pose in the base frame (length unit).
        q0: ``(dof,)`` joint values to sort by (Euclidean distance) and to take for a
            free angle at a singular pose; ``None``: zeros. For a tree, the joints off
            the branch keep ``q0``'s values.
        end_effector: For a tree, the end effector's name or index.
        tol: Relative tolerance of ``exact`` (position: ``tol`` × reach; rotation: rad).
        starts: Numeric starts for a family without a closed form here.
        seed: Seed of those starts.

    Returns:
        An :class:`~acdm.ik.closed.solutions.IKSolutions` (possibly empty).

    Raises:
        ModelError: ``T`` not a finite ``(4, 4)``, or ``q0`` of the wrong shape.

    >>> import acdm
    >>> robot = acdm.load("examples/spherical-wrist-6dof.yaml")
    >>> T = robot.fkine([0.1, 0.2, 0.3, 0.4, 0.5, 0.6])
    >>> s = ikine_all(robot, T)
    >>> s.family, s.method, bool(s.exact.all()), len(s) >= 1
    ('spherical + two parallel', 'closed form', True, True)
    """
    ik = robot if type(robot) is IKContext else as_context(robot)
    call = ik.prepared.get(("closed all", end_effector))
    if call is None:
        call = _closed_call(ik, end_effector)
    if call and _ACTIVE and _ACTIVE[0].name == "numba":  # the compiled path, unconverted
        fast = compiled.compiled_all(call, T, call.zeros if q0 is None else q0, tol)
        if fast is not None:
            return fast
    target = np.asarray(T, dtype=np.float64)
    if target.shape != (4, 4) or not np.all(np.isfinite(target)):
        raise ModelError(f"T must be a finite (4, 4) pose, got shape {target.shape}")
    full0 = np.zeros(ik.dof) if q0 is None else np.asarray(q0, dtype=np.float64)
    if full0.shape != (ik.dof,) or not np.all(np.isfinite(full0)):
        raise ModelError(f"q0 must be {ik.dof} finite joint values, got shape {full0.shape}")
    b = ik.branch(end_effector)
    joints = list(b.joints)
    s, family, reverse = prepared_chain(ik, b.end_effector)
    form = CLOSED.get(family)
    if call and compiled.active():
        found = compiled.compiled_all(call, np.ascontiguousarray(target),
                                      np.ascontiguousarray(full0), float(tol))
        assert found is not None  # the arguments are checked and converted
        return found
    revolute = ik.revolute[joints]
    local0 = full0[joints]
    candidates: list[Candidate] = []
    if form is not None:
        if reverse:
            Ti = np.asarray(np.linalg.inv(target), dtype=np.float64)
            candidates = [(-q[::-1], e, d) for q, e, d in
                          closed_form(s, family, Ti, -local0[::-1])]
        else:
            candidates = closed_form(s, family, target, local0)
        method = "closed form"
    else:
        method = "numeric"
    rows, exact, singular = [], [], []
    if method == "closed form":
        for q, e, d in candidates:
            for shifted in _turns(q, b.lower, b.upper, revolute):
                rows.append(shifted)
                exact.append(e)
                singular.append(d)
        qs = np.array(rows).reshape(-1, len(joints))
        ex = np.array(exact, dtype=bool)
        sg = np.array(singular, dtype=bool)
    else:
        qs, ex = _numeric(ik, target, b.end_effector, starts, seed)
        sg = np.zeros(len(qs), dtype=bool)
    full = np.tile(full0, (len(qs), 1))
    full[:, joints] = qs
    if len(full):
        F = evaluate.fkine(ik.model, np.ascontiguousarray(full), b.end_effector)
        err_pos = np.linalg.norm(F[:, :3, 3] - target[:3, 3], axis=1)
        err_rot = np.linalg.norm(
            rotation_vector(target[None, :3, :3] @ np.swapaxes(F[:, :3, :3], 1, 2)), axis=1)
    else:
        err_pos = err_rot = np.zeros(0)
    scale = b.length_scale
    if method == "closed form":
        ex = ex & (err_pos <= tol * scale) & (err_rot <= tol)
    else:  # keep the solves that met the numeric tolerance, merge repeats
        near = (err_pos <= 1e-6 * scale) & (err_rot <= 1e-6)
        full, ex, sg, err_pos, err_rot = full[near], ex[near], sg[near], err_pos[near], \
            err_rot[near]
    order = np.argsort(np.linalg.norm(full - full0, axis=1), kind="stable")
    full, ex, sg = full[order], ex[order], sg[order]
    err_pos, err_rot = err_pos[order], err_rot[order]
    dedupe_tol = 1e-9 if method == "closed form" else 1e-5
    kept = _unique(full, ex, dedupe_tol)
    return IKSolutions(full[kept], ex[kept], sg[kept], err_pos[kept], err_rot[kept], family,
                       method, tol)


def ikine_all_batch(robot: IKContext | Any, targets: ArrayLike, q0: ArrayLike | None = None,
                    *, end_effector: str | int | None = None, tol: float = EXACT_TOL,
                    threads: int | None = None) -> list[IKSolutions]:
    """:func:`ikine_all` of each of ``N`` targets (compiled, threads sharing the batch,
    where the chain has a kernel and the compiled kernels are active; else one call per
    target).

    Args:
        robot: An :class:`~acdm.ik.context.IKContext`, or a robot.
        targets: ``(N, 4, 4)`` target tool poses (length unit).
        q0: ``(N, dof)`` or ``(dof,)`` joint values per target (see :func:`ikine_all`);
            ``None``: zeros.
        end_effector: For a tree, the end effector's name or index.
        tol: Relative tolerance of ``exact``.
        threads: Threads for a large batch (``None``: every core,
            :func:`acdm.kinematics.kernels.threads.available_threads`).

    Returns:
        ``N`` :class:`~acdm.ik.closed.solutions.IKSolutions`, in the order of ``targets``.

    Raises:
        ModelError: targets not finite ``(N, 4, 4)``, or ``q0`` of the wrong shape.
    """
    ik = robot if type(robot) is IKContext else as_context(robot)
    T = np.ascontiguousarray(targets, dtype=np.float64)
    if T.ndim != 3 or T.shape[1:] != (4, 4) or not np.all(np.isfinite(T)):
        raise ModelError(f"targets must be finite (N, 4, 4) poses, got shape {T.shape}")
    starts = np.zeros((len(T), ik.dof)) if q0 is None else np.asarray(q0, dtype=np.float64)
    if starts.shape == (ik.dof,):
        starts = np.broadcast_to(starts, (len(T), ik.dof))
    if starts.shape != (len(T), ik.dof) or not np.all(np.isfinite(starts)):
        raise ModelError(f"q0 must be ({len(T)}, {ik.dof}) finite joint values, got shape "
                         f"{starts.shape}")
    call = ik.prepared.get(("closed all", end_effector))
    if call is None:
        call = _closed_call(ik, end_effector)
    if call and compiled.active():
        return compiled.compiled_batch(call, T, np.ascontiguousarray(starts), float(tol),
                                       threads)
    return [ikine_all(ik, t, s, end_effector=end_effector, tol=tol)
            for t, s in zip(T, starts, strict=True)]
