"""The one place that decides what kind of robot a description is.

:func:`load` reads a robot file, a mapping or YAML text (or a URDF file) and returns a
:class:`~acdm.robots.serial.Robot` (serial chain or tree) or a
:class:`~acdm.robots.closed.ParallelRobot` (the expression closes loops). The command
line, the web page and the design search all go through it.
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Any

from acdm.algebra.structure import closes_loops
from acdm.description import RobotDescription
from acdm.io.urdf_import import UrdfImport
from acdm.io.urdf_import import import_urdf as read_urdf_robot
from acdm.robots.closed import ParallelRobot
from acdm.robots.serial import Robot

__all__ = ["UrdfRobot", "import_urdf", "load", "robot_of"]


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


def robot_of(description: RobotDescription) -> Robot | ParallelRobot:
    """The robot of a checked description: a :class:`ParallelRobot` when the expression
    closes loops (``B · (C1 + … + Ck) · P``), else a :class:`Robot`."""
    if closes_loops(description.expression):
        return ParallelRobot(description)
    return Robot(description)


def load(source: str | os.PathLike[str] | Mapping[str, Any], *,
         allow_paths: Sequence[str | os.PathLike[str]] = ()) -> Robot | ParallelRobot:
    """Load a robot from a robot file (YAML/JSON path, YAML text), a mapping, or a URDF
    file (a path ending in ``.urdf``; see :mod:`acdm.io.urdf_import`).

    Files the robot file names (``catalogs:``) must be in its folder or below, or in one
    of ``allow_paths`` (see :mod:`acdm.documents.paths`).

    Returns:
        A :class:`Robot` (serial or tree), or a :class:`ParallelRobot` when the expression
        closes loops.

    Raises:
        RobotFileError: invalid content, with the key path and line.
        CatalogError: an invalid user catalog named by the file.
        UrdfError: an invalid URDF file.
    """
    if isinstance(source, str | os.PathLike) and Path(source).suffix.lower() == ".urdf":
        return Robot(read_urdf_robot(source).description)
    from acdm.io.robot_file import load_description

    return robot_of(load_description(source, allow_paths=allow_paths))
