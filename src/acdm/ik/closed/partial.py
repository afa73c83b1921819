"""Every solution of a position, a pointing (5-DOF) or a pose task, with joints held
fixed: the task forms of :func:`acdm.ik.closed.every.ikine_all`.

Flow: the joints in ``fixed`` (IKFast's free parameters; for a 7R arm, IK-Geo's fixed
joint) are folded into the chain (:func:`~acdm.ik.closed.reduce.fix_joints`); the last
joints that cannot change the task are set aside (:func:`~acdm.ik.closed.reduce.idle_tail`:
a spherical wrist for the position of its centre, the roll joint of a pointing task)
and keep ``q0``'s values; what is left must have as many joints as the task has
dimensions (pose 6, position 3, pointing 5; more is an infinite family: a
:class:`~acdm.errors.ModelError` asks for joints to fix). Those joints are solved:

- pose, six R joints of a family with a closed form: :func:`~acdm.ik.closed.dispatch.closed_form`;
  of a search family (two parallel, two intersecting, general 6R) with isolated
  solutions (:func:`~acdm.ik.closed.search_families.isolated`): IK-Geo's searches
  (:func:`~acdm.ik.closed.search_families.search_ik`, ``method="search"``), as
  ``ikine_all`` without a mask;
- position, three R joints: :func:`~acdm.ik.closed.position.position_ik`;
- pointing, five R joints: :func:`~acdm.ik.closed.pointing.pointing_ik` (axes 4 ∩ 5 on
  the tool axis), else :func:`~acdm.ik.closed.pointing5.pointing6_ik` (the tool axis as
  a sixth joint: a 6R family's closed form or search);
- anything else: the union of least-squares solves from many starts
  (:mod:`acdm.ik.closed.fallback`), ``method="numeric"``, never flagged exact.

Ranges, the forward-kinematics check and the order are those of ``ikine_all``.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from acdm.errors import ModelError
from acdm.ik.closed.dispatch import CLOSED_FAMILIES, closed_form, unique_rows, whole_turns
from acdm.ik.closed.fallback import TaskKind, numeric_union
from acdm.ik.closed.pointing import pointing_ik, pointing_structure
from acdm.ik.closed.pointing5 import SEARCHED, pointing6_ik, pointing6_structure
from acdm.ik.closed.position import position_ik, position_structure
from acdm.ik.closed.reduce import fix_joints, idle_tail
from acdm.ik.closed.screws import ScrewChain, screw_chain
from acdm.ik.closed.search_families import isolated, search_ik
from acdm.ik.closed.solutions import IKSolutions
from acdm.ik.closed.structure import FAMILIES, Family, family_of
from acdm.ik.closed.wrist import Candidate
from acdm.ik.context import IKContext, as_context
from acdm.ik.error import rotation_vector
from acdm.kinematics import evaluate

__all__ = ["DIMENSIONS", "Plan", "plan", "solve_plan", "task_kind", "task_solutions"]

Array = NDArray[np.float64]

DIMENSIONS: dict[TaskKind, int] = {"pose": 6, "position": 3, "pointing": 5}
"""How many joints a task fixes (pose, tool point, tool point and axis)."""


def task_kind(mask: ArrayLike | None, pointing: bool) -> TaskKind:
    """The task a mask (Robotics Toolbox's ``x y z ωx ωy ωz`` weights) or ``pointing``
    asks for: the whole pose, the position only (``[1, 1, 1, 0, 0, 0]``), or the
    position and the tool's z axis."""
    if pointing:
        if mask is not None:
            raise ModelError("give either mask or pointing=True, not both")
        return "pointing"
    if mask is None:
        return "pose"
    try:
        w = np.asarray(mask, dtype=np.float64).reshape(-1)
    except (TypeError, ValueError):
        raise ModelError(f"mask must be 6 weights (x y z ωx ωy ωz), got {mask!r}") from None
    if w.shape != (6,) or not np.all(np.isfinite(w)) or np.any(w < 0):
        raise ModelError(f"mask must be 6 finite weights ≥ 0 (x y z ωx ωy ωz), got {mask!r}")
    on = w > 0
    if on.all():
        return "pose"
    if on[:3].all() and not on[3:].any():
        return "position"
    raise ModelError(f"ikine_all solves the whole pose (mask [1, 1, 1, 1, 1, 1]) or the "
                     f"position only ([1, 1, 1, 0, 0, 0]); got {w.tolist()} (a tool-axis "
                     "task: pointing=True)")


@dataclass(frozen=True, eq=False)
class Plan:
    """How one chain solves one kind of task (computed once per chain and task).

    Attributes:
        chain: The chain of the joints left to solve (fixed ones folded in, the idle
            tail dropped).
        solved: Positions (in the branch's joints) of those joints.
        idle: Positions of the joints the task does not see (they keep ``q0``).
        kind: The task.
        family: What the structure reading found (e.g. ``"position: 1 ∩ 2"``).
        closed: Whether a closed form applies (else IK-Geo's search, :attr:`method`
            ``"search"``, or the numeric union).
        reverse: For a pose, or a pointing task as a 6R pose: the closed form reads
            the chain from the tool back.
        method: ``"closed form"``, ``"search"`` (IK-Geo's searches) or ``"numeric"``.
        six: For a pointing task solved with the tool axis as a sixth joint: that
            6R chain's family (else ``""``).
    """

    chain: ScrewChain
    solved: list[int]
    idle: list[int]
    kind: TaskKind
    family: str
    closed: bool
    reverse: bool
    method: str = "closed form"
    six: Family | Literal[""] = ""

    @property
    def pose_family(self) -> Family:
        """For a pose: the IK-Geo family of :attr:`chain` as solved (else ``"not 6R"``)."""
        return self.family if self.family in FAMILIES else "not 6R"


def plan(s: ScrewChain, kind: TaskKind, fixed: Mapping[int, float],
         names: Sequence[int] | None = None) -> Plan:
    """The :class:`Plan` of chain ``s`` (all its joints) for ``kind`` with the joints
    ``fixed`` (positions in ``s`` → value); ``names``: the joints' indices into ``q``
    (for the messages).

    Raises:
        ModelError: more joints left than the task has dimensions.
    """
    reduced = fix_joints(s, fixed)
    rest = [j for j in range(s.dof) if j not in fixed]
    n_idle = idle_tail(reduced, kind == "pointing") if kind != "pose" else 0
    solved, idle = rest[:len(rest) - n_idle], rest[len(rest) - n_idle:]
    chain = fix_joints(reduced, dict.fromkeys(range(len(solved), len(rest)), 0.0))
    need = DIMENSIONS[kind]
    if len(solved) > need:
        ids = [names[j] for j in solved] if names is not None else solved
        raise ModelError(
            f"a {kind} task fixes {need} joints, but {len(solved)} joints move the tool "
            f"(joints {ids}, indices into q): its solutions form a continuum; hold "
            f"{len(solved) - need} of them with fixed={{index: value, ...}}")
    six: Family | Literal[""] = ""
    searched = False
    if kind == "pose":
        family: str = family_of(chain)
        reverse = False
        if family not in CLOSED_FAMILIES and family != "not 6R":
            back = family_of(chain.reversed())
            if back in CLOSED_FAMILIES:
                chain, family, reverse = chain.reversed(), back, True
        closed = family in CLOSED_FAMILIES
        searched = not closed and family in SEARCHED and isolated(chain)
    elif kind == "position":
        how = position_structure(chain) if len(solved) == 3 else None
        family, closed, reverse = f"position: {how or 'no closed form'}", how is not None, \
            False
    else:
        how = pointing_structure(chain) if len(solved) == 5 else None
        reverse = False
        found = pointing6_structure(chain) if how is None and len(solved) == 5 else None
        if found is not None:
            six, reverse = found
            how = f"the tool axis as joint 6: {six}" + (" (from the tool back)" * reverse)
        family = f"pointing: {how or 'no closed form'}"
        closed = how is not None and (not six or six in CLOSED_FAMILIES)
    method = "closed form" if closed else ("search" if six or searched else "numeric")
    return Plan(chain, solved, idle, kind, family, closed, reverse, method, six)


def _candidates(p: Plan, T: Array, free: Array, compiled_only: bool) -> list[Candidate]:
    s = p.chain
    if p.kind == "position":
        return position_ik(s, s.M[:3, 3], T[:3, 3], free)
    if p.kind == "pointing":
        if p.six:
            return pointing6_ik(s, p.six, p.reverse, T[:3, 3], T[:3, 2], free)
        return pointing_ik(s, T[:3, 3], T[:3, 2], free)
    if p.method == "search":  # a pose of a search family (read from the base: reverse
        # is only taken for a closed family)
        return search_ik(s, T, free, compiled_only=compiled_only)
    if p.reverse:
        Ti = np.asarray(np.linalg.inv(T), dtype=np.float64)
        return [(-q[::-1], e, d) for q, e, d in closed_form(s, p.pose_family, Ti, -free[::-1])]
    return closed_form(s, p.pose_family, T, free)


def solve_plan(p: Plan, T: Array, local0: Array, fixed: Mapping[int, float], lower: Array,
               upper: Array, revolute: NDArray[np.bool_], starts: int, seed: int, *,
               compiled_only: bool = False
               ) -> tuple[Array, NDArray[np.bool_], NDArray[np.bool_]]:
    """Joint vectors of the whole branch (``(m, n)``: fixed joints at their values, idle
    ones at ``local0`` within range, the solved ones every whole turn in range), with
    ``exact`` (the solver's claim, before the pose check) and ``singular`` flags;
    ``compiled_only``: a pose search only where it is compiled
    (:func:`~acdm.ik.closed.search_families.search_ik`)."""
    base = np.clip(local0, lower, upper)
    for j, v in fixed.items():
        base[j] = v
    sv = p.solved
    rows, exact, singular = [], [], []
    if p.method != "numeric":
        for q, e, d in _candidates(p, T, local0[sv], compiled_only):
            for shifted in whole_turns(q, lower[sv], upper[sv], revolute[sv]):
                row = base.copy()
                row[sv] = shifted
                rows.append(row)
                exact.append(e)
                singular.append(d)
    else:
        for q in numeric_union(p.chain, T, p.kind, lower[sv], upper[sv], starts, seed):
            row = base.copy()
            row[sv] = q
            rows.append(row)
            exact.append(False)
            singular.append(False)
    return (np.array(rows, dtype=np.float64).reshape(-1, len(base)),
            np.array(exact, dtype=bool), np.array(singular, dtype=bool))


def task_errors(F: Array, T: Array, kind: TaskKind) -> tuple[Array, Array]:
    """Position error ``(m,)`` of poses ``F`` ``(m, 4, 4)`` from ``T``, and the task's
    angular error: the rotation (pose), the angle between the z axes (pointing), 0
    (position)."""
    err_pos = np.linalg.norm(F[:, :3, 3] - T[:3, 3], axis=1)
    if kind == "pose":
        err_rot = np.linalg.norm(
            rotation_vector(T[None, :3, :3] @ np.swapaxes(F[:, :3, :3], 1, 2)), axis=1)
    elif kind == "pointing":
        z = F[:, :3, 2]
        err_rot = np.arctan2(np.linalg.norm(np.cross(z, T[:3, 2]), axis=1), z @ T[:3, 2])
    else:
        err_rot = np.zeros(len(F))
    return err_pos, err_rot


def finish(Q: Array, exact: NDArray[np.bool_], singular: NDArray[np.bool_],
           fk: Callable[[Array], Array], T: Array, kind: TaskKind, scale: float,
           q0: Array, tol: float, family: str, closed: bool,
           idle: tuple[int, ...] = (), method: str | None = None) -> IKSolutions:
    """The checked, sorted, de-duplicated :class:`IKSolutions` of candidate rows ``Q``
    (``fk``: rows → ``(m, 4, 4)`` poses; ``method``: the name given, by default
    ``"closed form"`` or ``"numeric"`` by ``closed``)."""
    method = method or ("closed form" if closed else "numeric")
    if len(Q):
        err_pos, err_rot = task_errors(fk(np.ascontiguousarray(Q)), T, kind)
    else:
        err_pos = err_rot = np.zeros(0)
    if closed:
        exact = exact & (err_pos <= tol * scale) & (err_rot <= tol)
    else:
        near = (err_pos <= 1e-6 * scale) & (err_rot <= 1e-6)
        Q, exact, singular, err_pos, err_rot = Q[near], exact[near], singular[near], \
            err_pos[near], err_rot[near]
    order = np.argsort(np.linalg.norm(Q - q0, axis=1), kind="stable")
    Q, exact, singular = Q[order], exact[order], singular[order]
    err_pos, err_rot = err_pos[order], err_rot[order]
    kept = unique_rows(Q, exact, {"closed form": 1e-9, "search": 1e-7}.get(method, 1e-5))
    return IKSolutions(Q[kept], exact[kept], singular[kept], err_pos[kept], err_rot[kept],
                       family, method, tol, kind, idle)


def _fixed_positions(fixed: Mapping[Any, Any], joints: list[int], lower: Array,
                     upper: Array) -> dict[int, float]:
    out = {}
    for key, value in fixed.items():
        if isinstance(key, bool) or not isinstance(key, int | np.integer):
            raise ModelError(f"fixed: keys are joint indices (0-based into q), got {key!r}")
        if int(key) not in joints:
            raise ModelError(f"fixed: joint {key} is not a joint of this chain (its "
                             f"joints: {joints})")
        pos = joints.index(int(key))
        try:
            v = float(value)
        except (TypeError, ValueError):
            raise ModelError(f"fixed: the value of joint {key} must be a number, got "
                             f"{value!r}") from None
        if not np.isfinite(v) or v < lower[pos] - 1e-12 or v > upper[pos] + 1e-12:
            raise ModelError(f"fixed: joint {key} = {v!r} is outside its range "
                             f"[{lower[pos]:.6g}, {upper[pos]:.6g}]")
        out[pos] = v
    return out


def task_solutions(robot: IKContext | Any, T: ArrayLike, q0: ArrayLike | None = None, *,
                   mask: ArrayLike | None = None, pointing: bool = False,
                   fixed: Mapping[int, float] | None = None,
                   end_effector: str | int | None = None, tol: float = 1e-9,
                   starts: int = 64, seed: int = 0, compiled_only: bool = False
                   ) -> IKSolutions:
    """Every solution of a pose, position or pointing task with joints held fixed (the
    module docstring; the arguments of :func:`acdm.ik.closed.every.ikine_all`, which
    calls this when ``mask``, ``pointing`` or ``fixed`` is given; ``compiled_only``: a
    pose search only where it is compiled, as :func:`solve_plan`).

    >>> import acdm
    >>> robot = acdm.load("examples/spherical-wrist-6dof.yaml")
    >>> T = robot.fkine([0.1, 0.2, 0.3, 0.4, 0.5, 0.6])
    >>> s = task_solutions(robot, T, pointing=True)  # joint 6 only rolls the tool
    >>> s.family, s.method, s.idle, bool(s.exact.all())
    ('pointing: 1 ∩ 2; 4 ∩ 5 on the tool axis', 'closed form', (5,), True)
    """
    ik = as_context(robot)
    target = np.asarray(T, dtype=np.float64)
    if target.shape != (4, 4) or not np.all(np.isfinite(target)):
        raise ModelError(f"T must be a finite (4, 4) pose, got shape {target.shape}")
    full0 = np.zeros(ik.dof) if q0 is None else np.asarray(q0, dtype=np.float64)
    if full0.shape != (ik.dof,) or not np.all(np.isfinite(full0)):
        raise ModelError(f"q0 must be {ik.dof} finite joint values, got shape {full0.shape}")
    kind = task_kind(mask, pointing)
    b = ik.branch(end_effector)
    joints = list(b.joints)
    local_fixed = _fixed_positions(fixed or {}, joints, b.lower, b.upper)
    key = ("task form", b.end_effector, kind, tuple(sorted(local_fixed.items())))
    p = ik.prepared.get(key)
    if p is None:
        s = ik.prepared.get(("screws", b.end_effector))
        if s is None:
            s = ik.prepared["screws", b.end_effector] = screw_chain(ik.model.chain(
                b.end_effector))
        p = ik.prepared[key] = plan(s, kind, local_fixed, joints)
    local0 = full0[joints]
    revolute = ik.revolute[joints]
    Q, exact, singular = solve_plan(p, target, local0, local_fixed, b.lower, b.upper,
                                    revolute, starts, seed, compiled_only=compiled_only)
    full = np.tile(full0, (len(Q), 1))
    full[:, joints] = Q

    def fk(rows: Array) -> Array:
        out: Array = evaluate.fkine(ik.model, rows, b.end_effector)
        return out

    return finish(full, exact, singular, fk, target, kind, b.length_scale, full0, tol,
                  p.family, p.method != "numeric", tuple(joints[j] for j in p.idle),
                  p.method)
