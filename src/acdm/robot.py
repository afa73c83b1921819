"""The serial or tree robot, :class:`~acdm.robots.serial.Robot` (this module keeps the
import path ``acdm.robot.Robot`` working)."""

from __future__ import annotations

from acdm.robots.serial import Robot

__all__ = ["Robot"]
