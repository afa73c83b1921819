"""Inverse kinematics of a hybrid robot's tool: a serial arm on a closed-chain platform.

When joints follow the platform (``B · (C1 + … + Ck) · P · S`` with joints in ``S``), a
tool pose does not fix the platform pose; the unknowns are every leg joint, the
platform pose ``X`` and the arm's joints, solved together from a start by damped
Newton on the loop-closure equations plus the tool's pose error

    ``e_tool = [p(X · S(q_s)) − p*; log(R(X · S(q_s)) · R*ᵀ)]``  (carrier frame)

each tool row weighted by ``mask`` (e.g. ``1 1 0 0 0 1`` for a planar task). A
redundant robot (more joints than the task needs) gets the least-norm step, so the
solution stays near the start.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from acdm.ik.newton import Evaluation
from acdm.kinematics.compiled import CompiledChain
from acdm.parallel.constraints import LoopProblem, LoopState
from acdm.parallel.geometry import pose_error, skew
from acdm.parallel.model import ClosedChainModel

__all__ = ["ToolProblem"]

Array = NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class ToolProblem:
    """Loops plus a tool target, for :func:`~acdm.ik.newton.levenberg_marquardt`.

    Attributes:
        model: The closed-chain model.
        tail: The chain from the platform frame to the tool (compiled).
        tail_joints: Indices into ``q`` of its joints, in chain order.
        target: Tool target ``(4, 4)`` in the carrier frame.
        mask: Six weights for the tool rows ``x y z ωx ωy ωz`` (carrier axes).
    """

    model: ClosedChainModel
    tail: CompiledChain
    tail_joints: tuple[int, ...]
    target: Array
    mask: Array
    _loops: LoopProblem = field(init=False, repr=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "_loops", LoopProblem(
            self.model, (*self.model.leg_joints, *self.tail_joints), platform=True))

    def tool(self, state: LoopState) -> Array:
        """The tool pose in the carrier frame."""
        return state.X @ self.tail.end(state.q[list(self.tail_joints)])

    def evaluate(self, state: LoopState) -> Evaluation:
        """Loop rows then the masked tool rows (scaled like the loops)."""
        loops = self._loops.evaluate(state)
        L = self.model.scale
        S, J_s = self.tail.jacobian(state.q[list(self.tail_joints)])
        T = state.X @ S
        R = state.X[:3, :3]
        e = pose_error(T, self.target) * self.mask
        n_legs = len(self.model.leg_joints)
        J = np.zeros((6, loops.J.shape[1]))
        kinds = [self.model.joint_kinds[j] for j in self.tail_joints]
        col = np.array([L if k == "D" else 1.0 for k in kinds])
        J[:3, n_legs:n_legs + len(kinds)] = R @ J_s[:3] * col / L
        J[3:, n_legs:n_legs + len(kinds)] = R @ J_s[3:] * col
        x = len(self.tail_joints) + n_legs
        J[:3, x:x + 3] = np.eye(3)
        J[:3, x + 3:] = -skew(T[:3, 3] - state.X[:3, 3]) / L
        J[3:, x + 3:] = np.eye(3)
        J = J * self.mask[:, None]
        row = np.array([1.0 / L] * 3 + [1.0] * 3)
        r = np.concatenate([loops.r, e * row])
        err_pos = max(loops.err_pos, float(np.linalg.norm(e[:3])))
        err_rot = max(loops.err_rot, float(np.linalg.norm(e[3:])))
        return Evaluation(r, np.concatenate([loops.J, J]), err_pos, err_rot)

    def retract(self, state: LoopState, dx: Array) -> LoopState:
        """Apply a scaled step to the joints and the platform."""
        return self._loops.retract(state, dx)

