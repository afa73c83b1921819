"""What each physical operation costs (docs/reconfiguration.md, "Operations").

>>> Costs().attach, Costs.of({"swap": 3}).swap
(1.0, 3.0)
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, fields

from acdm.errors import ModelError

__all__ = ["OPERATIONS", "Costs"]

#: The operations, in the order a plan does them.
OPERATIONS = ("detach", "turn", "swap", "attach")


@dataclass(frozen=True)
class Costs:
    """Cost of one operation of each kind (any unit: minutes, or just a count).

    Attributes:
        detach: Undo one connector; what lies beyond it comes off in one piece.
        attach: Make one connector: a piece (or a spare module) mounted on a module.
        turn: Re-seat one connector on another surface of the same module (or switch
            ``·`` and ``×``, or re-mount per new D-H parameters), the part beyond it held.
        swap: Exchange one module for one of another type in place, its neighbours held.
    """

    detach: float = 1.0
    attach: float = 1.0
    turn: float = 1.0
    swap: float = 2.0

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            if isinstance(value, bool) or not isinstance(value, int | float):
                raise ModelError(f"cost of '{f.name}' must be a number, got {value!r}")
            if not math.isfinite(value) or value < 0:
                raise ModelError(f"cost of '{f.name}' must be finite and ≥ 0, got {value}")
            object.__setattr__(self, f.name, float(value))

    @classmethod
    def of(cls, values: Mapping[str, float] | None) -> Costs:
        """Costs from a mapping (missing operations keep their default).

        Raises:
            ModelError: An unknown operation name or a bad value.
        """
        values = dict(values or {})
        unknown = [k for k in values if k not in OPERATIONS]
        if unknown:
            raise ModelError(f"unknown operation {unknown[0]!r} in the costs; operations: "
                             f"{', '.join(OPERATIONS)}")
        return cls(**values)

    @property
    def symmetric(self) -> bool:
        """Whether undoing a connector costs what making one does (then the distance
        from A to B is the distance from B to A)."""
        return self.detach == self.attach
