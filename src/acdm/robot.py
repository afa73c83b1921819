"""The user-facing robot: a description plus everything derived from it.

:class:`Robot` is a thin facade. It holds a checked
:class:`~acdm.description.RobotDescription`; every computation lives in its own
module and is reached through a method here with the Robotics Toolbox's names.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from functools import cached_property
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from acdm.algebra.ast import Expr
from acdm.description import Instance, RobotDescription, Units
from acdm.kinematics import forward
from acdm.kinematics.limits import JointLimit, joint_limits
from acdm.kinematics.model import KinematicModel, build_model

if TYPE_CHECKING:
    from acdm.kinematics.dh import MDHTable
    from acdm.symbolic.model import SymbolicModel

__all__ = ["Robot"]


@dataclass(frozen=True)
class Robot:
    """A modular robot described by an ACDM expression.

    Attributes:
        description: The checked description (expression, bindings, units, base, tool).
    """

    description: RobotDescription

    @property
    def name(self) -> str:
        """The robot's name (the paper's ``N_0x``)."""
        return self.description.name

    @property
    def expression(self) -> Expr:
        """The configuration expression, canonical."""
        return self.description.expression

    @property
    def dof(self) -> int:
        """Number of joint variables."""
        return self.description.dof

    @property
    def units(self) -> Units:
        """Units the robot computes in (length unit of every length it reports)."""
        return self.description.units

    @property
    def instances(self) -> tuple[Instance, ...]:
        """The module instances in expression order."""
        return self.description.instances

    @property
    def joint_names(self) -> tuple[str, ...]:
        """Names of the joints, in the order of the joint vector ``q``."""
        return self.description.joint_names

    @cached_property
    def model(self) -> KinematicModel:
        """The kinematic model (segments, branches, base, tool), built once."""
        return build_model(self.description)

    @property
    def end_effectors(self) -> tuple[str, ...]:
        """Names of the end effectors (one for a serial robot; several for a tree)."""
        return tuple(b.name for b in self.model.branches)

    @cached_property
    def limits(self) -> tuple[JointLimit, ...]:
        """Range, speed and effort limits of each joint (from the module types)."""
        return joint_limits(self.description)

    @property
    def qlim(self) -> NDArray[np.float64]:
        """Joint ranges as a ``(2, dof)`` array (row 0 lower, row 1 upper), as in RTB."""
        return np.array([[lim.lower for lim in self.limits], [lim.upper for lim in self.limits]],
                        dtype=np.float64).reshape(2, self.dof)

    def fkine(self, q: ArrayLike, end_effector: str | int | None = None) -> NDArray[np.float64]:
        """Tool pose in the base frame: ``(4, 4)`` for ``q`` of shape ``(dof,)``,
        ``(N, 4, 4)`` for ``(N, dof)``. Lengths in :attr:`units`; q in rad (R) and
        the length unit (D)."""
        return forward.fkine(self.model, q, end_effector)

    def fkine_all(self, q: ArrayLike) -> NDArray[np.float64]:
        """Base frame and the output frame of every instance: ``(n + 1, 4, 4)``."""
        return forward.fkine_all(self.model, q)

    def dh_table(self, end_effector: str | int | None = None) -> MDHTable:
        """The modified (Craig) D-H table, with base and tool transforms.

        Derived from the joint axes at ``q = 0`` (common normals); for a robot entered
        with explicit D-H parameters this gives that table back.
        """
        from acdm.kinematics.dh import derive_mdh

        return derive_mdh(self.model.chain(end_effector), self.units.length)

    def symbolic(self, *, simplify: bool = True,
                 end_effector: str | int | None = None) -> SymbolicModel:
        """Exact sympy matrices ``A_1 … A_n`` and ``T`` (for a tree: of one end effector).

        Joint symbols are the paper's ``θ_i`` (R) and ``d_i`` (D); for explicit D-H
        instances they include the offset (``θ_i = q_i + θ_offset_i``).
        """
        from acdm.symbolic.model import symbolic_model

        return symbolic_model(self.description, self.model, simplify=simplify,
                              end_effector=end_effector)

    def fk_function(self, end_effector: str | int | None = None
                    ) -> Callable[[ArrayLike], NDArray[np.float64]]:
        """A fast FK function generated from the symbolic model (CSE, numpy); it takes
        ``q`` of shape ``(dof_branch,)`` or ``(N, dof_branch)`` for the branch's joints."""
        from acdm.symbolic.codegen import generate_fk

        return generate_fk(self.symbolic(end_effector=end_effector))

    def home(self) -> NDArray[np.float64]:
        """The tool pose at ``q = 0`` (with the joint offsets of the D-H table)."""
        return self.fkine(np.zeros(self.dof), None if self.model.is_serial else 0)

    def __getstate__(self) -> dict[str, Any]:
        return {"description": self.description}

    def __setstate__(self, state: dict[str, Any]) -> None:
        object.__setattr__(self, "description", state["description"])

    def __str__(self) -> str:
        return f"{self.name}: {self.expression} ({self.dof} DOF, lengths in {self.units.length})"
