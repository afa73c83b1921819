"""The symbolic ``T`` evaluated numerically, vectorised over a batch of ``q``.

Each factor is turned into numpy code by ``sympy.lambdify`` (not by
:mod:`acdm.symbolic.codegen`, which is checked separately) and the factors are
multiplied with ``numpy.matmul``; the reference is the numeric FK (``Robot.fkine``),
which never sees sympy.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
import sympy
from numpy.typing import NDArray

from acdm.robot import Robot
from acdm.symbolic.model import SymbolicModel

TOL = 1e-12
"""Rotation entries: absolute; translations: relative to max(1, the largest |p| of the
batch in the robot's length unit) — the products add up terms of that size."""


def matrix_values(M: Any, symbols: Sequence[Any], values: NDArray[np.float64]
                  ) -> NDArray[np.float64]:
    """A 4×4 sympy matrix at every row of ``values`` (one column per symbol): ``(N, 4, 4)``."""
    fn = sympy.lambdify(list(symbols), [[M[r, c] for c in range(4)] for r in range(4)], "numpy")
    rows = fn(*values.T)
    out = np.empty((values.shape[0], 4, 4))
    for r in range(4):
        for c in range(4):
            out[:, r, c] = rows[r][c]
    return out


def symbol_values(robot: Robot, sym: SymbolicModel, key: int | None,
                  q: NDArray[np.float64]) -> NDArray[np.float64]:
    """The joint symbols' values (offsets added) of the branch ``key`` at the full ``q``."""
    joints = list(robot.model.joints(key))
    return q[:, joints] + np.array([float(o) for o in sym.offsets])


def product_values(factors: Sequence[Any], sym: SymbolicModel,
                   values: NDArray[np.float64]) -> NDArray[np.float64]:
    """The product of the factors' matrices at every row of ``values``."""
    out = matrix_values(factors[0].matrix, sym.symbols, values)
    for f in factors[1:]:
        out = out @ matrix_values(f.matrix, sym.symbols, values)
    return out


def worst_error(got: NDArray[np.float64], ref: NDArray[np.float64]) -> float:
    """The largest error, measured as :data:`TOL` says (rotation absolute, translation
    relative to the batch's scale); the last rows must be exactly ``0 0 0 1``."""
    scale = max(1.0, float(np.abs(ref[:, :3, 3]).max()))
    rot = float(np.abs(got[:, :3, :3] - ref[:, :3, :3]).max())
    pos = float(np.abs(got[:, :3, 3] - ref[:, :3, 3]).max()) / scale
    assert np.array_equal(got[:, 3], ref[:, 3])
    return max(rot, pos)
