"""The robots :func:`acdm.load` returns: :class:`Robot` (serial chains and trees) and
:class:`ParallelRobot` (closed chains), on the shared contract of
:mod:`acdm.robots.base`; :func:`load` is the one place that decides which."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from acdm.robots.base import RobotBase
    from acdm.robots.closed import ParallelRobot
    from acdm.robots.dispatch import load, robot_of
    from acdm.robots.serial import Robot

__all__ = ["ParallelRobot", "Robot", "RobotBase", "load", "robot_of"]


def __getattr__(name: str) -> Any:
    # Lazy, so that importing the serial robot does not import the closed-chain package.
    if name == "Robot":
        from acdm.robots.serial import Robot

        return Robot
    if name == "ParallelRobot":
        from acdm.robots.closed import ParallelRobot

        return ParallelRobot
    if name == "RobotBase":
        from acdm.robots.base import RobotBase

        return RobotBase
    if name in ("load", "robot_of"):
        from acdm.robots import dispatch

        return getattr(dispatch, name)
    raise AttributeError(f"module 'acdm.robots' has no attribute {name!r}")
