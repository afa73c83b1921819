"""What the solvers need about one end effector of a robot, built once and cached on
the :class:`~acdm.robot.Robot` (its ``_ik_cache``; never pickled)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from acdm.ik.kernel import CompiledChain

if TYPE_CHECKING:
    from acdm.robot import Robot

__all__ = ["BranchContext", "branch_context"]


@dataclass(frozen=True, eq=False)
class BranchContext:
    """One end effector's chain in solver form.

    Attributes:
        end_effector: Its name.
        kernel: The compiled chain base → tool.
        joints: Indices into the full ``q`` of the branch's joints (chain order).
        lower: Lower limits of those joints.
        upper: Upper limits.
        reach: An upper bound on the distance of the tool origin from :attr:`origin`
            (length unit): :attr:`CompiledChain.reach` plus the largest travel of each
            D joint.
        origin: ``(3,)`` a point on the first joint's axis (base frame): no tool
            position farther than :attr:`reach` from it can be reached.
        length_scale: Characteristic length (length unit, > 0): :attr:`reach`, or 1
            when that is 0 (a robot of pure rotations about one point).
    """

    end_effector: str
    kernel: CompiledChain
    joints: tuple[int, ...]
    lower: NDArray[np.float64]
    upper: NDArray[np.float64]
    reach: float
    origin: NDArray[np.float64]
    length_scale: float


def branch_context(robot: Robot, end_effector: str | int | None = None) -> BranchContext:
    """The (cached) context of ``end_effector`` of ``robot``.

    Raises:
        NotSupportedError: unknown end effector, or none named on a tree.
    """
    model = robot.model
    branch = model.branch(end_effector)
    cache = robot._ik_cache
    found = cache.get(branch.name)
    if isinstance(found, BranchContext):
        return found
    kernel = CompiledChain.from_chain(model.chain(branch.name))
    joints = model.joints(branch.name)
    qlim = robot.qlim
    lower, upper = qlim[0, list(joints)].copy(), qlim[1, list(joints)].copy()
    travel = sum(max(abs(lo), abs(hi)) for lo, hi, rev
                 in zip(lower, upper, kernel.revolute, strict=True) if not rev)
    reach = kernel.reach + float(travel)
    ctx = BranchContext(branch.name, kernel, joints, lower, upper, reach,
                        kernel.consts[0, :3, 3].copy(),
                        reach if reach > 0 and np.isfinite(reach) else 1.0)
    cache[branch.name] = ctx
    return ctx
