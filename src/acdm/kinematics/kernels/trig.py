"""Cosine and sine for the kernels: fdlibm's polynomials after a Cody–Waite reduction.

libm's ``cos`` and ``sin`` cost about 25 ns each here and do not vectorise; these agree
with them to 1 ulp (tested) for ``|x| ≤`` :data:`REDUCED_MAX` and take about 2 ns a
value in a vectorised loop. Larger arguments (over a hundred thousand turns of a joint)
go to libm.

Reduction: ``x = k·π/2 + r`` with ``|r| ≤ π/4``, ``π/2`` split in two 33-bit parts and a
tail, exact for ``|k| < 2²⁰``; then the minimax polynomials of fdlibm's
``__kernel_sin`` and ``__kernel_cos`` and the quadrant ``k mod 4``.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from acdm.kinematics.kernels.jit import jit, jit_inline

__all__ = ["REDUCED_MAX", "cos_sin", "cos_sin_into"]

REDUCED_MAX = 1e5
_INVPIO2 = 6.36619772367581382433e-01
_PIO2_1 = 1.57079632673412561417e00
_PIO2_2 = 6.07710050630396597660e-11
_PIO2_2T = 2.02226624879595063154e-21
_S1, _S2, _S3 = -1.66666666666666324348e-01, 8.33333333332248946124e-03, -1.98412698298579493134e-04
_S4, _S5, _S6 = 2.75573137070700676789e-06, -2.50507602534068634195e-08, 1.58969099521155010221e-10
_C1, _C2, _C3 = 4.16666666666666019037e-02, -1.38888888888741095749e-03, 2.48015872894767294178e-05
_C4, _C5, _C6 = -2.75573143513906633035e-07, 2.08757232129817482790e-09, -1.13596475577881948265e-11


@jit_inline
def _poly(x: float) -> tuple[float, float]:
    """``(cos x, sin x)`` for ``|x| ≤ REDUCED_MAX`` (branch-free, vectorisable)."""
    k = np.rint(x * _INVPIO2)
    r = ((x - k * _PIO2_1) - k * _PIO2_2) - k * _PIO2_2T
    z = r * r
    sn = r + r * z * (_S1 + z * (_S2 + z * (_S3 + z * (_S4 + z * (_S5 + z * _S6)))))
    cs = 1.0 - 0.5 * z + z * z * (_C1 + z * (_C2 + z * (_C3 + z * (_C4 + z * (_C5 + z * _C6)))))
    n = np.int64(k) & 3
    a = cs if n & 1 else sn
    b = sn if n & 1 else cs
    return (-b if (n + 1) & 2 else b), (-a if n & 2 else a)


@jit_inline
def cos_sin(x: float) -> tuple[float, float]:
    """``(cos x, sin x)``."""
    if abs(x) > REDUCED_MAX:
        return math.cos(x), math.sin(x)
    return _poly(x)


@jit(None)
def cos_sin_into(x: NDArray[np.float64], c: NDArray[np.float64],
                 s: NDArray[np.float64]) -> None:
    """``c[i], s[i] = cos x[i], sin x[i]`` (one vectorised pass, then libm for the
    rare large arguments)."""
    m = x.shape[0]
    for i in range(m):
        c[i], s[i] = _poly(x[i])
    for i in range(m):
        if abs(x[i]) > REDUCED_MAX:
            c[i], s[i] = math.cos(x[i]), math.sin(x[i])
