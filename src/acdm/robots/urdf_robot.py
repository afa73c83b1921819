"""A URDF file read into an acdm robot: the import's maps and notes plus the
:class:`~acdm.robots.serial.Robot` (:func:`import_urdf`)."""

from __future__ import annotations

import os
from collections.abc import Sequence
from dataclasses import dataclass, fields

from acdm.io.urdf_import import UrdfImport
from acdm.io.urdf_import import import_urdf as read_urdf_robot
from acdm.robots.serial import Robot

__all__ = ["UrdfRobot", "import_urdf"]


@dataclass(frozen=True)
class UrdfRobot(UrdfImport):
    """A URDF import with its robot: :class:`~acdm.io.urdf_import.UrdfImport` (the
    description, catalog, link and joint maps, notes) plus ``robot``, the
    :class:`Robot` of the description (lengths in m)."""

    robot: Robot | None = None

    def __post_init__(self) -> None:
        if self.robot is None:
            object.__setattr__(self, "robot", Robot(self.description))


def import_urdf(source: str | os.PathLike[str], *, text: str | None = None,
                mimic: str = "error",
                package_paths: Sequence[str | os.PathLike[str]] = ()) -> UrdfRobot:
    """Read a URDF file (or ``text``) into an acdm robot and what the import found (see
    :func:`acdm.io.urdf_import.import_urdf` for the rules and errors).

    >>> import acdm
    >>> text = ('<robot name="p"><link name="base"/><link name="arm"/><joint name="j" '
    ...         'type="revolute"><parent link="base"/><child link="arm"/><axis xyz="0 1 0"/>'
    ...         '<limit lower="-1" upper="1" effort="10" velocity="2"/></joint></robot>')
    >>> result = acdm.import_urdf("p.urdf", text=text)
    >>> result.robot.joint_names, result.joints["R1"]
    (('R1',), 'j')
    """
    found = read_urdf_robot(source, text=text, mimic=mimic, package_paths=package_paths)
    return UrdfRobot(**{f.name: getattr(found, f.name) for f in fields(UrdfImport)})
