"""Inverse kinematics of every joint together: the loops plus a tool (or platform)
target.

When the target does not fix every platform pose by itself (a hybrid's tool with
joints after its platform, a masked target, nested or stacked loops) the unknowns are
the free joints and every platform pose, solved together from a start by damped
Newton on the loop-closure equations plus the target's pose error

    ``e_tool = [p(X_r · S(q_s)) − p*; log(R(X_r · S(q_s)) · R*ᵀ)]``  (base frame)

(``X_r`` the frame the tool's chain ``S`` grows from: a platform, or the base), each
tool row weighted by ``mask`` (e.g. ``1 1 0 0 0 1`` for a planar task). A redundant
robot (more joints than the task needs) gets the least-norm step, so the solution
stays near the start.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from acdm.ik.newton import Evaluation
from acdm.kinematics.compiled import CompiledChain
from acdm.parallel.constraints import LoopProblem, LoopState, end_jacobian
from acdm.parallel.geometry import pose_error, skew
from acdm.parallel.model import BASE, ClosedChainModel

__all__ = ["ToolProblem"]

Array = NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class ToolProblem:
    """Loops plus a target, for :func:`~acdm.ik.newton.levenberg_marquardt`.

    Attributes:
        model: The closed-chain model.
        root: The frame the tool chain grows from (platform index, or ``BASE``).
        tail: The chain from that frame to the tool (compiled on its own joints).
        tail_joints: Indices into ``q`` of its joints, in chain order.
        free: Indices into ``q`` of the joints solved for.
        target: Target ``(4, 4)`` in the base frame.
        mask: Six weights for the tool rows ``x y z ωx ωy ωz`` (base axes).
    """

    model: ClosedChainModel
    root: int
    tail: CompiledChain
    tail_joints: tuple[int, ...]
    free: tuple[int, ...]
    target: Array
    mask: Array
    _loops: LoopProblem = field(init=False, repr=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "_loops",
                           LoopProblem.all_platforms(self.model, self.free))

    def tool(self, state: LoopState) -> Array:
        """The tool pose in the base frame."""
        return self.model.root_pose(state.X, self.root) @ \
            self.tail.end(state.q[list(self.tail_joints)])

    def evaluate(self, state: LoopState) -> Evaluation:
        """Loop rows then the masked tool rows (scaled like the loops)."""
        loops = self._loops.evaluate(state)
        L = self.model.scale
        S, J_s = end_jacobian(self.tail, state.q[list(self.tail_joints)])
        Xr = self.model.root_pose(state.X, self.root)
        T = Xr @ S
        R = Xr[:3, :3]
        e = pose_error(T, self.target) * self.mask
        J = np.zeros((6, loops.J.shape[1]))
        column = {j: c for c, j in enumerate(self.free)}
        for k, j in enumerate(self.tail_joints):
            if j in column:
                unit = L if self.model.joint_kinds[j] == "D" else 1.0
                J[:3, column[j]] += R @ J_s[:3, k] * unit / L
                J[3:, column[j]] += R @ J_s[3:, k] * unit
        if self.root != BASE:
            x = len(self.free) + 6 * self.root
            J[:3, x:x + 3] = np.eye(3)
            J[:3, x + 3:x + 6] = -skew(T[:3, 3] - Xr[:3, 3]) / L
            J[3:, x + 3:x + 6] = np.eye(3)
        J = J * self.mask[:, None]
        row = np.array([1.0 / L] * 3 + [1.0] * 3)
        r = np.concatenate([loops.r, e * row])
        err_pos = max(loops.err_pos, float(np.linalg.norm(e[:3])))
        err_rot = max(loops.err_rot, float(np.linalg.norm(e[3:])))
        return Evaluation(r, np.concatenate([loops.J, J]), err_pos, err_rot)

    def retract(self, state: LoopState, dx: Array) -> LoopState:
        """Apply a scaled step to the joints and the platforms."""
        return self._loops.retract(state, dx)
