"""A modified (Craig) D-H table as data: rows, base and tool transforms, and its text,
Markdown, CSV, LaTeX and JSON forms (:mod:`acdm.kinematics.dh_format`).

>>> t = MDHTable((MDHRow(0.0, 0.0, 0.0, 100.0),), np.eye(4), np.eye(4))
>>> t.to_chain().dof, t.rows[0].d
(1, 100.0)
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from acdm.errors import ModelError, quote
from acdm.kinematics import dh_format
from acdm.kinematics.chain import Chain
from acdm.kinematics.steps import MDH, FixedMatrix, JointKind, Step

__all__ = ["MDHRow", "MDHTable"]


def _rigid(value: ArrayLike, what: str) -> NDArray[np.float64]:
    try:
        M = np.array(FixedMatrix.from_array(value).matrix)
    except ModelError as exc:
        raise ModelError(f"MDHTable.{what}: {exc}") from None
    M.setflags(write=False)
    return M


@dataclass(frozen=True)
class MDHRow:
    """One modified D-H row. Angles rad, lengths in the table's length unit.

    Attributes:
        alpha: ``alpha_{i-1}``.
        a: ``a_{i-1}``.
        theta: ``theta_i`` (the joint offset for an R row).
        d: ``d_i`` (the joint offset for a D row).
        kind: ``"R"`` or ``"D"``.
    """

    alpha: float
    a: float
    theta: float
    d: float
    kind: JointKind = "R"

    def __post_init__(self) -> None:
        for name in ("alpha", "a", "theta", "d"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int | float):
                raise ModelError(f"MDHRow.{name} must be a float, got {quote(value)}")
            if not math.isfinite(value):
                raise ModelError(f"MDHRow.{name} must be finite, got {quote(value)}")
            object.__setattr__(self, name, float(value))
        if self.kind not in ("R", "D"):
            raise ModelError(f"MDHRow.kind must be 'R' or 'D', got {quote(self.kind)}")

    def to_step(self) -> MDH:
        """The row as a chain step."""
        return MDH(self.alpha, self.a, self.theta, self.d, joint=self.kind)


@dataclass(frozen=True, eq=False)
class MDHTable:
    """A modified D-H table with base and tool transforms.

    Attributes:
        rows: One row per joint, in joint order.
        base: 4×4 pose of frame 0 in the chain's base (world) frame (read-only array).
        tool: 4×4 pose of the tool (chain end) frame in frame n (read-only array).
        length_unit: Unit of ``a``, ``d`` and the translations of ``base`` and ``tool``.
        notes: What was changed while deriving it (values snapped to 0, ±π/2, ±π,
            :mod:`acdm.kinematics.dh_snap`), one sentence each; not compared.
    """

    rows: tuple[MDHRow, ...]
    base: NDArray[np.float64]
    tool: NDArray[np.float64]
    length_unit: str = "mm"
    notes: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        rows = tuple(self.rows)
        if not all(isinstance(r, MDHRow) for r in rows):
            raise ModelError("MDHTable.rows must be MDHRow values")
        object.__setattr__(self, "rows", rows)
        object.__setattr__(self, "base", _rigid(self.base, "base"))
        object.__setattr__(self, "tool", _rigid(self.tool, "tool"))

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, MDHTable):
            return NotImplemented
        return (self.rows == other.rows and self.length_unit == other.length_unit
                and np.array_equal(self.base, other.base)
                and np.array_equal(self.tool, other.tool))

    def __hash__(self) -> int:
        return hash((self.rows, self.base.tobytes(), self.tool.tobytes(), self.length_unit))

    def to_chain(self) -> Chain:
        """``FixedMatrix(base) · MDH rows · FixedMatrix(tool)`` (identities left out)."""
        steps: list[Step] = [row.to_step() for row in self.rows]
        if not np.array_equal(self.base, np.eye(4)):
            steps.insert(0, FixedMatrix.from_array(self.base))
        if not np.array_equal(self.tool, np.eye(4)):
            steps.append(FixedMatrix.from_array(self.tool))
        return Chain(tuple(steps))

    def to_dict(self) -> dict[str, Any]:
        """Plain data (JSON-ready): convention, units, rows, base and tool."""
        return dh_format.to_dict(self)

    def to_text(self) -> str:
        """Aligned plain-text table, then base and tool."""
        return dh_format.to_text(self)

    def to_markdown(self) -> str:
        """A Markdown table, then base and tool."""
        return dh_format.to_markdown(self)

    def to_csv(self) -> str:
        """CSV of the rows (full float precision); base and tool are not included."""
        return dh_format.to_csv(self)

    def to_latex(self) -> str:
        """A LaTeX ``tabular`` of the rows."""
        return dh_format.to_latex(self)

    def to_json(self) -> str:
        """:meth:`to_dict` as JSON text."""
        return dh_format.to_json(self)
