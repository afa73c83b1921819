"""What surrounds a robot: obstacles, each a shape posed in the robot's base frame.

>>> from acdm.catalog.parts import Shape, translation
>>> table = Obstacle("table", Shape("box", (800, 800, 20), translation(600, 0, -10)), "mm")
>>> table.in_length_unit("m").shape.dims
(0.8, 0.8, 0.02)
"""

from __future__ import annotations

from dataclasses import dataclass, replace

from acdm.catalog.parts import Shape
from acdm.catalog.types import metres_per

__all__ = ["Obstacle"]


@dataclass(frozen=True)
class Obstacle:
    """A fixed shape in the robot's surroundings.

    Attributes:
        name: Its name (``obstacle1`` … when the file gives none).
        shape: Box, cylinder, sphere or mesh, posed in the robot's base frame (the
            frame ``fkine`` reports poses in), lengths in :attr:`length_unit`.
        length_unit: ``mm``, ``cm`` or ``m``.
    """

    name: str
    shape: Shape
    length_unit: str

    def in_length_unit(self, unit: str) -> Obstacle:
        """The same obstacle with lengths in ``unit``."""
        factor = metres_per(self.length_unit) / metres_per(unit)
        if factor == 1:
            return self
        return replace(self, shape=self.shape.scaled(float(factor)), length_unit=unit)
