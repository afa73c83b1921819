"""Joint configurations that put the tool into a tolerated pose: a solver's goal
configurations, found by IK on poses inside the tolerance.

The robot computes in metres in its base frame; the base pose ``B`` (world ← base)
places it in the task's world. A configuration is kept when it lies within the joint
ranges, the tolerance accepts the tool pose ``B · fkine(q)`` (the judge's own test) and
``free(q)`` holds (no collision, as the caller decides). Where the tolerance leaves the
rotation free (:func:`~acdm.tasks.targets.orientation_free`) IK solves for the position
only. For a full pose on a chain of a closed family or of a search family
(:mod:`acdm.ik.closed`: ``CLOSED_FAMILIES``, and ``SEARCH_FAMILIES`` by IK-Geo's 1D/2D
searches, milliseconds a pose, on a chain with isolated solutions:
:func:`~acdm.ik.closed.search_families.isolated`) every exact solution of each aimed-at pose is a
candidate (``Robot.ikine_all``: every branch, elbow up and down, wrist flipped);
otherwise, and where none of them is kept, several IK starts give several branches. They
come sorted by their joint distance to ``near``.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numpy.typing import NDArray

from acdm.ik.closed.every import CLOSED_FAMILIES, SEARCH_FAMILIES, prepared_chain
from acdm.ik.closed.search_families import isolated
from acdm.kinematics.transforms import inv_transform
from acdm.robots.serial import Robot
from acdm.tasks.targets import candidate_poses, orientation_free
from acdm.tasks.tolerance import ToleratedPose

__all__ = ["configurations"]

Array = NDArray[np.float64]
IsFree = Callable[[Array], bool]

#: Two configurations closer than this (rad / m, max over joints) are the same branch.
SAME_BRANCH = 1e-3
_POSITION_ONLY = np.array([1, 1, 1, 0, 0, 0], dtype=np.float64)


def configurations(robot: Robot, base: Array, pose: ToleratedPose, free: IsFree,
                   rng: np.random.Generator, *, near: Array | None = None, count: int = 4,
                   targets: int = 3, starts: int = 4, restarts: int = 20
                   ) -> list[Array]:
    """Up to ``count`` distinct configurations whose tool pose ``pose`` accepts, nearest
    to ``near`` first.

    Args:
        robot: Computes in metres.
        base: 4×4 world ← base.
        pose: The tolerated goal pose (world).
        free: ``free(q)``: the configuration is collision-free.
        rng: Random starts and targets.
        near: The configuration to stay close to (the first IK start); ``None``: the
            robot's zero configuration.
        count: Configurations wanted.
        targets: Poses of the tolerance aimed at (:func:`candidate_poses`).
        starts: IK starts per target (``near`` first, then random ones in range).
        restarts: The IK's own restarts per start.
    """
    to_base = inv_transform(base)
    mask = _POSITION_ONLY if orientation_free(pose) else None
    lo, hi = (np.asarray(v, dtype=np.float64) for v in robot.qlim)
    lo, hi = np.maximum(lo, -2 * np.pi), np.minimum(hi, 2 * np.pi)
    first = np.zeros(robot.dof) if near is None else np.asarray(near, dtype=np.float64)
    found: list[Array] = []
    every_solution = False
    if mask is None:
        chain, family, _ = prepared_chain(robot.ik_context, robot.end_effectors[0])
        every_solution = family in CLOSED_FAMILIES or (family in SEARCH_FAMILIES
                                                       and isolated(chain))
    for T in candidate_poses(pose, rng, targets):
        before = len(found)
        if every_solution:
            every = robot.ikine_all(to_base @ T, first)
            _keep(robot, every.q[every.exact], base, pose, free, found)
        if len(found) == before:  # numeric starts, also where every exact one failed
            # (a singular pose: its free angle may take other values; a root a search
            # missed between its samples)
            _keep(robot, _numeric(robot, to_base @ T, first, mask, lo, hi, rng, starts,
                                  restarts), base, pose, free, found)
        if len(found) >= count:
            break
    found.sort(key=lambda q: float(np.linalg.norm(q - first)))
    return found[:count]


def _numeric(robot: Robot, T: Array, first: Array, mask: Array | None, lo: Array, hi: Array,
             rng: np.random.Generator, starts: int, restarts: int) -> list[Array]:
    """The solutions of numeric IK from ``first`` and ``starts − 1`` random starts."""
    out = []
    for k in range(starts):
        q0 = first if k == 0 else rng.uniform(lo, hi)
        result = robot.ikine(T, q0, mask=mask, restarts=restarts,
                             seed=int(rng.integers(1 << 31)))
        if result.success:
            out.append(result.q)
    return out


def _keep(robot: Robot, solved: Array | list[Array], base: Array, pose: ToleratedPose,
          free: IsFree, found: list[Array]) -> None:
    """Append to ``found`` each of ``solved`` that is a new branch, accepted and free."""
    for q in solved:
        q = np.ascontiguousarray(q, dtype=np.float64)
        if any(float(np.max(np.abs(q - f))) < SAME_BRANCH for f in found):
            continue
        if not pose.accepts(base @ robot.fkine(q, check_limits="ignore")):
            continue
        if free(q):
            found.append(q)
