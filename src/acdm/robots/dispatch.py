"""The one place that decides what kind of robot a description is.

:func:`load` reads a robot file, a mapping or YAML text (or a URDF file) and returns a
:class:`~acdm.robots.serial.Robot` (serial chain or tree) or a
:class:`~acdm.robots.closed.ParallelRobot` (the expression closes loops). The command
line, the web page and the design search all go through it.
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from acdm.algebra.structure import closes_loops
from acdm.description import RobotDescription
from acdm.robots.closed import ParallelRobot
from acdm.robots.serial import Robot

__all__ = ["load", "robot_of"]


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
        from acdm.io.urdf_import import import_urdf

        return Robot(import_urdf(source).description)
    from acdm.io.robot_file import load_description

    return robot_of(load_description(source, allow_paths=allow_paths))
