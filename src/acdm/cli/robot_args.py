"""Arguments shared by the commands that take a robot file."""

from __future__ import annotations

import argparse
import math
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from acdm.errors import ModelError, NotSupportedError, quote, shorten
from acdm.exact import parse_input
from acdm.robots.dispatch import load
from acdm.robots.serial import Robot

if TYPE_CHECKING:  # the closed-chain package loads only for a closed chain
    from acdm.description.obstacles import Obstacle
    from acdm.robots.closed import ParallelRobot


def add_robot_argument(p: argparse.ArgumentParser) -> None:
    """The positional robot file."""
    p.add_argument("file", help="robot file (.yaml, .yml or .json) or a URDF (.urdf)")


def add_end_effector_option(p: argparse.ArgumentParser) -> None:
    """``--ee`` for trees."""
    p.add_argument("--ee", metavar="NAME", default=None,
                   help="end effector of a tree (its last instance's name, e.g. R7)")


def load_robot(args: argparse.Namespace) -> Robot | ParallelRobot:
    """The robot named by ``args.file``, as :func:`acdm.load` decides: a
    :class:`~acdm.robots.closed.ParallelRobot` when it closes loops; the catalogs it names
    may also be in the folders of ``--allow-path``."""
    return load(args.file, allow_paths=getattr(args, "allow_path", None) or (), cache=True)


def load_serial(args: argparse.Namespace) -> Robot:
    """The robot named by ``args.file`` for a command that models serial chains and
    trees only.

    Raises:
        NotSupportedError: a closed chain, naming the commands that take one.
    """
    robot = load_robot(args)
    if not isinstance(robot, Robot):  # a ParallelRobot
        raise NotSupportedError(
            f"acdm {args.command} works on serial robots and trees; {robot.name} is a closed "
            f"chain ({robot.expression}). For closed chains use acdm model, check, fk, ik or "
            "export --mjcf")
    return robot


def parse_q(text: str, dof: int, *, degrees: bool, kinds: tuple[str, ...]) -> NDArray[np.float64]:
    """Joint values from ``"0.1, 0.2, pi/2"`` (commas or spaces); ``--deg`` converts the
    rotary ones from degrees. Each value is read by the safe number reader."""
    items = [t for t in text.replace(",", " ").split() if t]
    if len(items) != dof:
        raise ModelError(f"--q needs {dof} joint values (one per joint), got {len(items)}: "
                         f"{quote(text)}")
    values = []
    for i, item in enumerate(items):
        try:
            v = float(parse_input(item, angle=kinds[i] == "R"))
        except Exception as exc:  # ParseError: report which value
            raise ModelError(f"--q value {i + 1} ({quote(item)}) is not a number: "
                             f"{shorten(str(exc), 200)}") from None
        if degrees and kinds[i] == "R" and not item.endswith(("deg", "°", "rad")):
            v = math.radians(v)
        values.append(v)
    return np.array(values, dtype=np.float64)


def add_collision_options(p: argparse.ArgumentParser, what: str) -> None:
    """``--collisions`` and ``--obstacles FILE``."""
    p.add_argument("--collisions", action="store_true", help=what)
    p.add_argument("--obstacles", metavar="FILE", default=None,
                   help="obstacles besides the robot file's: a file with an 'obstacles:' "
                   "list (a task file may hold it), in its own length unit")


def collision_robot(args: argparse.Namespace, robot: Robot | ParallelRobot
                    ) -> tuple[Robot, tuple[Obstacle, ...]]:
    """The robot for a collision check and the extra obstacles of ``--obstacles``.

    Raises:
        NotSupportedError: a closed chain.
    """
    if not isinstance(robot, Robot):  # a ParallelRobot
        raise NotSupportedError(
            f"collision checks work on serial robots and trees; {robot.name} is a closed "
            f"chain ({robot.expression})")
    if args.obstacles is None:
        return robot, ()
    from acdm.io.obstacles import load_obstacles

    return robot, load_obstacles(args.obstacles, unit=robot.units.length)
