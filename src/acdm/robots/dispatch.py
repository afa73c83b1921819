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
from typing import TYPE_CHECKING, Any

from acdm.algebra.structure import closes_loops
from acdm.robots.serial import Robot

if TYPE_CHECKING:  # the closed-chain package loads only for a closed chain
    from acdm.description import RobotDescription
    from acdm.robots.closed import ParallelRobot
    from acdm.robots.urdf_robot import UrdfRobot, import_urdf

__all__ = ["UrdfRobot", "import_urdf", "load", "robot_of"]


def robot_of(description: RobotDescription) -> Robot | ParallelRobot:
    """The robot of a checked description: a :class:`ParallelRobot` when the expression
    closes loops (``B · (C1 + … + Ck) · P``), else a :class:`Robot`."""
    if closes_loops(description.expression):
        from acdm.robots.closed import ParallelRobot

        return ParallelRobot(description)
    return Robot(description)


def load(source: str | os.PathLike[str] | Mapping[str, Any], *,
         allow_paths: Sequence[str | os.PathLike[str]] = (),
         cache: bool = False) -> Robot | ParallelRobot:
    """Load a robot from a robot file (YAML/JSON path, YAML text), a mapping, or a URDF
    file (a path ending in ``.urdf``; see :mod:`acdm.io.urdf_import`).

    Files the robot file names (``catalogs:``) must be in its folder or below, or in one
    of ``allow_paths`` (see :mod:`acdm.documents.paths`). With ``cache``, a robot file
    given by its path is read through :mod:`acdm.io.robot_cache` (the command line does:
    an unchanged file is not read again).

    Returns:
        A :class:`Robot` (serial or tree), or a :class:`ParallelRobot` when the expression
        closes loops.

    Raises:
        RobotFileError: invalid content, with the key path and line.
        CatalogError: an invalid user catalog named by the file.
        UrdfError: an invalid URDF file.
    """
    if isinstance(source, str | os.PathLike) and Path(source).suffix.lower() == ".urdf":
        from acdm.io.urdf_import import import_urdf as read_urdf_robot

        return Robot(read_urdf_robot(source).description)
    if cache and isinstance(source, str | os.PathLike) and (
            isinstance(source, os.PathLike) or "\n" not in source) and os.path.isfile(source):
        from acdm.io.robot_cache import cached_description

        return robot_of(cached_description(source, allow_paths=allow_paths))
    from acdm.io.robot_file import load_description

    return robot_of(load_description(source, allow_paths=allow_paths))


def __getattr__(name: str) -> Any:
    # UrdfRobot and import_urdf live in acdm.robots.urdf_robot: the URDF reader (and the
    # XML modules it needs) loads only when a URDF is read.
    if name in ("UrdfRobot", "import_urdf"):
        from acdm.robots import urdf_robot

        return getattr(urdf_robot, name)
    raise AttributeError(f"module 'acdm.robots.dispatch' has no attribute {name!r}")
