"""Results of forward and inverse kinematics of a closed-chain robot.

Both say whether they succeeded and why not (``success``, ``reason``); neither
raises on a pose or actuator values that cannot be assembled.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from acdm.errors import ModelError
from acdm.parallel.ik import LegSolution

__all__ = ["AssemblyMode", "ParallelFKResult", "ParallelIKResult"]

Array = NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class AssemblyMode:
    """One solution of forward kinematics.

    Attributes:
        q: Full joint vector (``robot.joint_names`` order).
        platform: Main platform pose ``(4, 4)`` in the base frame.
        residual: Its largest loop-closure error (length unit or rad).
        platforms: Every platform's pose by name (base frame).
        violations: The joint limits it breaks, in words (empty for a valid mode).
    """

    q: Array
    platform: Array
    residual: float
    platforms: Mapping[str, Array] = field(default_factory=dict)
    violations: tuple[str, ...] = ()


def _single(tool: Mapping[str, Array]) -> Array:
    if len(tool) != 1:
        raise ModelError(f"this robot has end effectors {', '.join(tool)}; use .tool[name]")
    return next(iter(tool.values()))


@dataclass(frozen=True, eq=False)
class ParallelFKResult:
    """Forward kinematics: actuated joints → platform pose and passive joints.

    Attributes:
        success: The loops close within the tolerance from some start.
        q_actuated: The actuated joint values given (``robot.actuated`` order).
        q: Full joint vector of the answer (the best attempt when ``success`` is False).
        passive: Passive joint values by name.
        platform: Platform pose ``(4, 4)``, base frame (length unit).
        tool: Tool pose ``(4, 4)`` of each end effector, base frame.
        residual: Largest loop-closure error of the answer: ``max(position error,
            rotation error)`` over the legs (length unit and rad).
        residual_position: Largest position error (length unit).
        residual_rotation: Largest rotation error (rad).
        iterations: Newton steps over all starts.
        starts: Starts tried.
        modes: The distinct assembly modes found within the joint limits (platform
            poses), the answer first.
        reason: ``"converged"`` or why not, in words.
        rejected: Assembly modes found that break a joint limit (each with its
            ``violations``); never the answer.
        platforms: Every platform's pose by name, base frame (``platform`` is the main
            one's).
        search: How the modes were sought: ``"starts"`` (the starts given), or with
            ``modes="all"`` ``"sextic"`` (every real root of the planar 3-RPR's
            polynomial, of each stage's for stacked ones), ``"circle-circle"`` (a planar
            loop with three passive R joints) or ``"multi-start"`` (random starts until
            no new mode appears).
    """

    success: bool
    q_actuated: Array
    q: Array
    passive: Mapping[str, float]
    platform: Array
    tool: Mapping[str, Array]
    residual: float
    residual_position: float
    residual_rotation: float
    iterations: int
    starts: int
    modes: tuple[AssemblyMode, ...]
    reason: str
    rejected: tuple[AssemblyMode, ...] = ()
    platforms: Mapping[str, Array] = field(default_factory=dict)
    search: str = "starts"

    @property
    def pose(self) -> Array:
        """The tool pose of the only end effector (``tool[name]`` for a tree)."""
        return _single(self.tool)

    def __str__(self) -> str:
        state = "assembled" if self.success else "FAILED"
        out = "" if not self.rejected else f", {len(self.rejected)} outside the joint limits"
        return (f"FK {state}: residual {self.residual:.3g}, {len(self.modes)} assembly mode(s)"
                f"{out} from {self.starts} starts ({self.reason})")


@dataclass(frozen=True, eq=False)
class ParallelIKResult:
    """Inverse kinematics: a platform (or tool) pose → every joint.

    Attributes:
        success: Every leg reaches its anchor (and the tool its target) within the
            tolerance.
        q: Full joint vector.
        q_actuated: The actuated joint values (``robot.actuated`` order).
        passive: Passive joint values by name.
        platform: The main platform pose ``(4, 4)`` solved for (base frame).
        legs: Each leg's solution (method ``closed-form`` or ``numeric``).
        residual: Largest loop-closure (and tool) error (length unit or rad).
        reason: ``"solved"`` or why not, in words.
        platforms: Every platform's pose by name (base frame).
    """

    success: bool
    q: Array
    q_actuated: Array
    passive: Mapping[str, float]
    platform: Array
    legs: tuple[LegSolution, ...]
    residual: float
    reason: str
    platforms: Mapping[str, Array] = field(default_factory=dict)

    def __str__(self) -> str:
        state = "solved" if self.success else "FAILED"
        return (f"IK {state}: q_actuated = {np.round(self.q_actuated, 9).tolist()}, "
                f"residual {self.residual:.3g} ({self.reason})")
