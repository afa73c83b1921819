"""What every robot :func:`acdm.load` returns has in common.

:class:`RobotBase` is the shared contract of :class:`~acdm.robots.serial.Robot` (serial
chains and trees) and :class:`~acdm.robots.closed.ParallelRobot` (closed chains): the
description and what is read off it (name, expression, units, instances, joint names,
joint limits), the output frame of every instance (:meth:`fkine_all`) and the exports
(:meth:`to_urdf`, :meth:`to_mjcf`), and a picture (:meth:`plot`, drawn by
:func:`acdm.viz.plot.plot` through the hook of :mod:`acdm.robots.drawing`, since this
layer sits below the pictures). Reports (:mod:`acdm.report`) take either kind.

Where the two contracts differ, and why:

- ``dof``: a serial robot's joint variables; a closed chain's *actuated* joints (its
  mobility when fully actuated) — its passive joints follow from the loops.
- ``fkine``: a serial robot has one pose per ``q`` (arrays, batched); a closed chain
  may assemble in several ways for the same actuated values, so its ``fkine`` returns a
  result with every assembly mode found, the platform and tool poses, and whether
  the loops closed at all.
- ``ikine``: a closed chain solves each leg (in closed form where possible) and the
  platform's tool or platform frame (``frame=``); a serial robot has joint-space
  restarts and batches (``ikine_batch``).
- ``to_urdf``: URDF holds trees only, so a closed chain refuses it (MJCF closes loops).
- ``torque_report``, ``jtraj``, ``simulate``: a closed chain's take its assembled full
  ``q`` (or its actuated joints' motion) and its forces come from the loops
  (``dynamics``: the spanning tree's Newton–Euler with Lagrange multipliers); passive
  joints carry none.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from acdm.algebra.ast import Expr
from acdm.description import Instance, RobotDescription, Units
from acdm.kinematics.limits import JointLimit, RangeCheck, joint_limits

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = ["RobotBase"]


@dataclass(frozen=True)
class RobotBase:
    """A robot described by an ACDM expression (see the module docstring).

    Attributes:
        description: The checked description (expression, bindings, units, base, tool).
    """

    description: RobotDescription

    @property
    def kind(self) -> str:
        """``"serial"``, ``"tree"`` or ``"closed chain"``."""
        raise NotImplementedError

    @property
    def name(self) -> str:
        """The robot's name (the paper's ``N_0x``)."""
        return self.description.name

    @property
    def expression(self) -> Expr:
        """The configuration expression, canonical."""
        return self.description.expression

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
        """Names of every joint, in the order of the full joint vector ``q``."""
        return self.description.joint_names

    @cached_property
    def limits(self) -> tuple[JointLimit, ...]:
        """Range, speed and effort limits of each joint (from the module types)."""
        return joint_limits(self.description)

    @cached_property
    def range_check(self) -> RangeCheck:
        """The joint ranges ready to check joint values against (``check_limits=``)."""
        return RangeCheck.of(self.limits, self.units.length)

    @property
    def qlim(self) -> NDArray[np.float64]:
        """Joint ranges of every joint as a ``(2, n)`` array (row 0 lower, row 1 upper),
        as in RTB."""
        return np.array([[lim.lower for lim in self.limits], [lim.upper for lim in self.limits]],
                        dtype=np.float64).reshape(2, len(self.limits))

    @property
    def end_effectors(self) -> tuple[str, ...]:
        """Names of the end effectors."""
        raise NotImplementedError

    def fkine_all(self, q: ArrayLike) -> NDArray[np.float64]:
        """Base frame and the output frame of every instance: ``(n + 1, 4, 4)`` for the
        full joint vector ``q`` (index ``i`` is the ``i``-th instance's output frame)."""
        raise NotImplementedError

    def to_urdf(self) -> str:
        """The robot as URDF text (SI units)."""
        raise NotImplementedError

    def to_mjcf(self) -> str:
        """The robot as MJCF (MuJoCo) text (SI units)."""
        raise NotImplementedError

    def plot(self, q: ArrayLike | None = None, **options: Any) -> Figure:
        """A matplotlib figure of the robot at ``q``, as the Robotics Toolbox's
        ``robot.plot(q)`` (not shown: ``fig.savefig("robot.png")``).

        ``q``: every joint of a serial robot (default zeros), the actuated joints of a
        closed chain (default its reference assembly). ``options``: ``views``
        (``("iso", "front", "side", "top")``), ``frames``, ``labels``, ``title``,
        ``dpi`` (see :func:`acdm.viz.plot.plot`).

        The drawing lives in :mod:`acdm.viz`, a layer above this one; :mod:`acdm`
        registers it (:mod:`acdm.robots.drawing`), so this module imports nothing of
        it and ``import acdm`` loads no matplotlib.
        """
        from acdm.robots.drawing import plotter

        figure: Figure = plotter()(self, q, **options)
        return figure

    def __getstate__(self) -> dict[str, Any]:
        return {"description": self.description}  # what is derived is rebuilt

    def __setstate__(self, state: dict[str, Any]) -> None:
        object.__setattr__(self, "description", state["description"])
