"""Closed-chain (parallel) and hybrid robots: the ``+`` of the algebra followed by a
platform, ``B · (C1 + … + Ck) · P``.

:func:`acdm.load` returns a :class:`~acdm.parallel.robot.ParallelRobot` for such an
expression. Importing this package is cheap (numpy loads with the robot).

>>> from acdm.algebra.parser import parse
>>> closes_loops(parse("(R1 · D2 · R3 + R4 · D5 · R6) · L7"))
True
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from acdm.algebra.structure import closed_structure, closes_loops

if TYPE_CHECKING:
    from acdm.parallel.robot import ParallelRobot

__all__ = ["ParallelRobot", "closed_structure", "closes_loops"]


def __getattr__(name: str) -> Any:
    if name == "ParallelRobot":
        from acdm.parallel.robot import ParallelRobot

        return ParallelRobot
    raise AttributeError(f"module 'acdm.parallel' has no attribute {name!r}")
