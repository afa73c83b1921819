"""``ikine_all``: every solution of one target, closed form where the family has one.

Flow: the chain's axes and family are derived once per end effector (cached on the
:class:`~acdm.ik.context.IKContext`). A family with a closed form here (spherical wrist
with 2 ∥ 3 or 1 ∩ 2; 2 ∥ 3 ∥ 4 with 5 ∩ 6; either read from the tool back) gives up
to 8 angle sets in ``(−π, π]``; the joint ranges then act as geometry: each angle
takes every whole-turn shift that lands in its range, and a set with an angle that
lands in none is dropped. Every solution is checked by the compiled forward
kinematics; ``exact`` needs every subproblem solved and the pose within ``tol`` of
the reach. The families "spherical" and "three parallel" have closed forms by
subproblems 5 and 6; "two parallel", "two intersecting" and "general 6R" are solved
by IK-Geo's sampled searches (``method="search"``, same check). Any other chain gets
the union of numeric solves from many starts (``method="numeric"``, ``exact``
False). Solutions come sorted by distance to ``q0``.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from acdm.errors import ModelError
from acdm.ik.closed import compiled
from acdm.ik.closed.dispatch import (
    CLOSED,
    CLOSED_FAMILIES,
    MAX_TURN_COMBINATIONS,
    ClosedForm,
    closed_form,
    unique_rows,
    whole_turns,
)
from acdm.ik.closed.screws import ScrewChain, screw_chain
from acdm.ik.closed.search_families import isolated, search_ik
from acdm.ik.closed.solutions import IKSolutions
from acdm.ik.closed.structure import ChainStructure, Family, chain_structure, family_of
from acdm.ik.closed.wrist import Candidate
from acdm.ik.context import IKContext, as_context
from acdm.ik.error import rotation_vector
from acdm.kinematics import evaluate
from acdm.kinematics.kernels import backend

__all__ = ["CLOSED", "CLOSED_FAMILIES", "EXACT_TOL", "SEARCH_FAMILIES", "ClosedForm",
           "closed_form", "closed_solver", "ikine_all", "ikine_all_batch", "prepared_chain",
           "prepared_structure"]

Array = NDArray[np.float64]
_ACTIVE = backend.ACTIVE

EXACT_TOL = 1e-9
"""A solution is exact when its pose is within ``EXACT_TOL`` × reach and rad."""

SEARCH_FAMILIES: tuple[Family, ...] = ("two parallel", "two intersecting", "general 6R")
"""The families solved by IK-Geo's 1D/2D searches (:mod:`acdm.ik.closed.search_families`;
prismatic chains, ``"not 6R"``: the numeric union)."""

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


def closed_solver(robot: IKContext | Any, end_effector: str | int | None = None
                  ) -> compiled.ClosedSolver | None:
    """The low-level compiled closed form of ``end_effector``'s chain
    (:class:`~acdm.ik.closed.compiled.ClosedSolver`: the angle sets of a target into a
    preallocated array), or ``None`` when the compiled kernels are not the active
    backend or the chain's family has no kernel."""
    ik = robot if type(robot) is IKContext else as_context(robot)
    call = ik.prepared.get(("closed all", end_effector))
    if call is None:
        call = _closed_call(ik, end_effector)
    if not call or not compiled.active():
        return None
    return compiled.compiled_solver(call)


def ikine_all(robot: IKContext | Any, T: ArrayLike, q0: ArrayLike | None = None, *,
              end_effector: str | int | None = None, tol: float = EXACT_TOL,
              starts: int = 64, seed: int = 0, mask: ArrayLike | None = None,
              pointing: bool = False, fixed: Mapping[int, float] | None = None
              ) -> IKSolutions:
    """Every joint vector that puts the tool at pose ``T``, nearest to ``q0`` first.

    Args:
        robot: An :class:`~acdm.ik.context.IKContext`, or a robot.
        T: ``(4, 4)`` target tool pose in the base frame (length unit).
        q0: ``(dof,)`` joint values to sort by (Euclidean distance) and to take for a
            free angle at a singular pose; ``None``: zeros. For a tree, the joints off
            the branch keep ``q0``'s values.
        end_effector: For a tree, the end effector's name or index.
        tol: Relative tolerance of ``exact`` (position: ``tol`` × reach; rotation: rad).
        starts: Numeric starts for a family without a closed form here, and for a
            search family whose solutions form a continuum (a Jacobian rank-deficient
            at every pose, :func:`~acdm.ik.closed.search_families.isolated`).
        seed: Seed of those starts.
        mask: Robotics Toolbox's task weights ``x y z ωx ωy ωz``: ``None`` or all
            positive for the pose, ``[1, 1, 1, 0, 0, 0]`` for the tool position only.
        pointing: The tool position and the tool's z axis (``T[:3, 2]``), the roll
            about it free: a 5-DOF task.
        fixed: Joints held at given values (index into ``q`` → value): IKFast's free
            parameters, the redundant joints of an arm with more joints than the task
            (:mod:`acdm.ik.closed.partial`).

    Returns:
        An :class:`~acdm.ik.closed.solutions.IKSolutions` (possibly empty).

    Raises:
        ModelError: ``T`` not a finite ``(4, 4)``, ``q0`` of the wrong shape, a bad
            ``mask`` or ``fixed``, or a task with more free joints than dimensions.

    >>> import acdm
    >>> robot = acdm.load("examples/spherical-wrist-6dof.yaml")
    >>> T = robot.fkine([0.1, 0.2, 0.3, 0.4, 0.5, 0.6])
    >>> s = ikine_all(robot, T)
    >>> s.family, s.method, bool(s.exact.all()), len(s) >= 1
    ('spherical + two parallel', 'closed form', True, True)
    """
    if mask is not None or pointing or fixed:
        from acdm.ik.closed.partial import task_solutions

        return task_solutions(robot, T, q0, mask=mask, pointing=pointing, fixed=fixed,
                              end_effector=end_effector, tol=tol, starts=starts, seed=seed)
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
        if found is not None:  # None: a candidate to polish, on the numpy path below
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
    elif family in SEARCH_FAMILIES and isolated(s):
        candidates, method = search_ik(s, target, local0), "search"
    else:  # no closed form, or a chain whose solutions form a continuum at every pose
        # (its Jacobian rank-deficient everywhere: the searches find no roots there and
        # can take seconds): the numeric solves, never flagged exact
        method = "numeric"
    rows, exact, singular = [], [], []
    if method != "numeric":
        for q, e, d in candidates:
            for shifted in whole_turns(q, b.lower, b.upper, revolute):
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
    if method != "numeric":
        ex = ex & (err_pos <= tol * scale) & (err_rot <= tol)
    else:  # keep the solves that met the numeric tolerance, merge repeats
        near = (err_pos <= 1e-6 * scale) & (err_rot <= 1e-6)
        full, ex, sg, err_pos, err_rot = full[near], ex[near], sg[near], err_pos[near], \
            err_rot[near]
    order = np.argsort(np.linalg.norm(full - full0, axis=1), kind="stable")
    full, ex, sg = full[order], ex[order], sg[order]
    err_pos, err_rot = err_pos[order], err_rot[order]
    dedupe_tol = {"closed form": 1e-9, "search": 1e-7}.get(method, 1e-5)
    kept = unique_rows(full, ex, dedupe_tol)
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
        found = compiled.compiled_batch(call, T, np.ascontiguousarray(starts), float(tol),
                                        threads)
        return [ikine_all(ik, t, s, end_effector=end_effector, tol=tol) if f is None else f
                for f, t, s in zip(found, T, starts, strict=True)]
    return [ikine_all(ik, t, s, end_effector=end_effector, tol=tol)
            for t, s in zip(T, starts, strict=True)]
