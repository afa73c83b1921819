"""Snapping a derived D-H table's near values: ``-5e-9`` shown as ``0``.

A robot read from a file with rounded numbers (a URDF's ``1.5708`` for π/2) has axes
that are nearly but not exactly perpendicular; its exact derived table then holds
values such as ``d = -5e-9`` m. :func:`snap_near` sets every angle within
:data:`NEAR_TOL` of 0, ±π/2 or ±π to it, every length within :data:`NEAR_TOL` of 0
(table length unit) to 0, the translations of ``base`` and ``tool`` likewise, and a
rotation of ``base`` or ``tool`` within :data:`NEAR_TOL` (every entry) of a signed
permutation (a quarter-turn frame) to it. What it changed is said in the table's
``notes``, with how far the snapped table's FK then is from the exact one (sampled).
The derivation itself (:func:`acdm.kinematics.dh.derive_mdh`) snaps only what costs
no accuracy; this goes further, for the reader, and says so.

>>> import numpy as np
>>> from acdm.kinematics.dh_table import MDHRow, MDHTable
>>> t = snap_near(MDHTable((MDHRow(1.5707963, 0.05, 0.0, -5e-9),), np.eye(4), np.eye(4), "m"))
>>> t.rows[0].d, t.rows[0].alpha == 1.5707963, len(t.notes)
(0.0, True, 1)
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
from numpy.typing import NDArray

from acdm.kinematics.chain import fk
from acdm.kinematics.dh_table import MDHRow, MDHTable

__all__ = ["NEAR_TOL", "snap_near"]

#: Values this close to 0, ±π/2, ±π (angles, rad) or to 0 (lengths, table unit) snap.
NEAR_TOL = 1e-8

_ANGLES = ((0.0, "0"), (math.pi / 2, "pi/2"), (-math.pi / 2, "-pi/2"), (math.pi, "pi"),
           (-math.pi, "pi"))


def _angle(v: float, tol: float) -> tuple[float, str | None]:
    for target, text in _ANGLES:
        if v != target and abs(v - target) <= tol:
            return abs(target) if abs(target) == math.pi else target + 0.0, text
    return v, None


def _length(v: float, tol: float) -> tuple[float, str | None]:
    return (0.0, "0") if v != 0 and abs(v) <= tol else (v, None)


def _frame(M: NDArray[np.float64], tol: float, what: str, unit: str,
           changes: list[str]) -> NDArray[np.float64]:
    out = np.array(M, dtype=np.float64)
    R = out[:3, :3]
    nearest = np.round(R)
    if (not np.array_equal(R, nearest) and np.abs(R - nearest).max() <= tol
            and np.array_equal(np.abs(nearest).sum(axis=0), np.ones(3))
            and np.array_equal(np.abs(nearest).sum(axis=1), np.ones(3))
            and round(float(np.linalg.det(nearest))) == 1):
        changes.append(f"{what} rotation (entries off by {np.abs(R - nearest).max():.1g}) "
                       "to a quarter-turn frame")
        out[:3, :3] = nearest + 0.0
    for k, axis in enumerate("xyz"):
        value, text = _length(float(out[k, 3]), tol)
        if text is not None:
            changes.append(f"{what} {axis} = {out[k, 3]:.3g} {unit} to 0")
            out[k, 3] = value
    return out


def snap_near(table: MDHTable, tol: float = NEAR_TOL) -> MDHTable:
    """The table with its near values snapped, and a note saying what and at what cost
    (the table unchanged, without a note, when nothing is that near)."""
    changes: list[str] = []
    rows = []
    unit = table.length_unit
    for i, r in enumerate(table.rows, start=1):
        values = {}
        for name, value, is_angle in (("alpha", r.alpha, True), ("a", r.a, False),
                                      ("theta", r.theta, True), ("d", r.d, False)):
            new, text = _angle(value, tol) if is_angle else _length(value, tol)
            if text is not None:
                sub = f"{i - 1}" if name in ("alpha", "a") else f"{i}"
                changes.append(f"{name}_{sub} = {value:.10g} to {text}")
            values[name] = new
        rows.append(MDHRow(values["alpha"], values["a"], values["theta"], values["d"], r.kind))
    base = _frame(table.base, tol, "base", unit, changes)
    tool = _frame(table.tool, tol, "tool", unit, changes)
    if not changes:
        return table
    snapped = MDHTable(tuple(rows), base, tool, unit)
    q = np.random.default_rng(30).uniform(-math.pi, math.pi, (8, len(rows)))
    q[0] = 0.0
    err = np.abs(fk(snapped.to_chain(), q) - fk(table.to_chain(), q))
    note = (f"values within {tol:g} of 0, ±pi/2 or ±pi snapped (rounded numbers in the "
            f"source, such as 1.5708 for pi/2): {'; '.join(changes)}; the snapped table's FK "
            f"differs from the robot's by up to {float(err[..., :3, 3].max()):.2g} {unit}, "
            f"{float(err[..., :3, :3].max()):.2g} in rotation")
    return replace(snapped, notes=(*table.notes, note))
