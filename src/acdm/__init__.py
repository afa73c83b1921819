"""acdm: Algebraic Configuration Description Method for modular reconfigurable robots.

>>> import acdm
>>> acdm.parse("R1 · (R2 × R3) · L4").dof
3
>>> robot = acdm.load("examples/paper-6dof.yaml")  # doctest: +SKIP
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from typing import TYPE_CHECKING, Any

from acdm.algebra.parser import parse

if TYPE_CHECKING:
    from acdm.parallel.robot import ParallelRobot
    from acdm.reconfig.api import Reconfiguration
    from acdm.robot import Robot

__all__ = ["ParallelRobot", "Robot", "load", "parse", "reconfiguration"]


def load(source: str | os.PathLike[str] | Mapping[str, Any]) -> Robot | ParallelRobot:
    """Load a robot from a robot file (YAML/JSON path, YAML text) or a mapping.

    Returns a :class:`~acdm.robot.Robot` (serial or tree), or a
    :class:`~acdm.parallel.robot.ParallelRobot` when the expression closes loops
    (``B · (C1 + … + Ck) · P``).

    Raises:
        RobotFileError: invalid content, with the key path and line.
        CatalogError: an invalid user catalog named by the file.
    """
    from acdm.io.robot_file import load_description
    from acdm.parallel.structure import closes_loops
    from acdm.robot import Robot

    description = load_description(source)
    if closes_loops(description.expression):
        from acdm.parallel.robot import ParallelRobot

        return ParallelRobot(description)
    return Robot(description)


def reconfiguration(a: Any, b: Any, *, costs: Any = None) -> Reconfiguration:
    """The cheapest build plan from robot ``a`` to robot ``b``: see
    :func:`acdm.reconfig.api.reconfiguration` and docs/reconfiguration.md."""
    from acdm.reconfig.api import reconfiguration as _plan

    return _plan(a, b, costs=costs)


def __getattr__(name: str) -> Any:
    # Lazy: ``import acdm`` stays fast; numpy, pydantic and sympy load on first use.
    if name == "Robot":
        from acdm.robot import Robot

        return Robot
    if name == "ParallelRobot":
        from acdm.parallel.robot import ParallelRobot

        return ParallelRobot
    raise AttributeError(f"module 'acdm' has no attribute {name!r}")
