"""The linear algebra of one damped least-squares step, compiled: the normal equations
of the scaled Jacobian and their solution (:func:`acdm.ik.damped.damped_solve` and
:func:`acdm.ik.lm.dls_step` for one target; see :mod:`acdm.ik.kernels.lm_kernel`).

Small dense solves by LU with partial pivoting, written out: LAPACK's call overhead is
larger than the whole 6×6 solve.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from acdm.ik.kernels.linked import jit_helper
from acdm.kinematics.kernels.jit import jit_callee

__all__ = ["damped", "lu_solve", "lu_solve6", "normal"]

Array = NDArray[np.float64]


@jit_callee
def lu_solve(A: Array, b: Array) -> None:
    """Solve ``A x = b`` in place (``b`` becomes ``x``) by LU with partial pivoting."""
    m = A.shape[0]
    for c in range(m):
        p = c
        for r in range(c + 1, m):
            if abs(A[r, c]) > abs(A[p, c]):
                p = r
        if p != c:
            for k in range(m):
                A[c, k], A[p, k] = A[p, k], A[c, k]
            b[c], b[p] = b[p], b[c]
        inv = 1.0 / A[c, c]  # as LAPACK's dgetf2: scale by the reciprocal pivot
        for r in range(c + 1, m):
            f = A[r, c] * inv
            for k in range(c + 1, m):
                A[r, k] -= f * A[c, k]
            b[r] -= f * b[c]
    for c in range(m - 1, -1, -1):
        s = b[c]
        for k in range(c + 1, m):
            s -= A[c, k] * b[k]
        b[c] = s / A[c, c]


@jit_helper
def lu_solve6(A: Array, b: Array) -> None:
    """:func:`lu_solve` for 6×6 (fixed bounds: the compiler unrolls the loops). A smaller
    system padded with zero rows and columns, λ on the diagonal and 0 on the right gives
    the same pivots and the same solution, with zeros in the padding."""
    for c in range(6):
        p = c
        for r in range(c + 1, 6):
            if abs(A[r, c]) > abs(A[p, c]):
                p = r
        if p != c:
            for k in range(6):
                A[c, k], A[p, k] = A[p, k], A[c, k]
            b[c], b[p] = b[p], b[c]
        inv = 1.0 / A[c, c]
        for r in range(c + 1, 6):
            f = A[r, c] * inv
            for k in range(c + 1, 6):
                A[r, k] -= f * A[c, k]
            b[r] -= f * b[c]
    for c in range(5, -1, -1):
        s = b[c]
        for k in range(c + 1, 6):
            s -= A[c, k] * b[k]
        b[c] = s / A[c, c]


@jit_callee
def damped(J: Array, e: Array, scale: Array, js: Array, lam: float, free: Array,
            dq: Array, W: Array, w: Array, H: Array) -> None:
    """``dq = S(J̃ᵀJ̃ + λI)⁻¹J̃ᵀẽ`` (task space ``SJ̃ᵀ(J̃J̃ᵀ + λI)⁻¹ẽ`` for n > 6) on the
    scaled Jacobian with the columns of ``free == 0`` removed (``W``, ``w``, ``H``:
    scratch of shapes ``(6, n)``, ``(6,)``, ``(min(n, 6),) * 2``)."""
    n = J.shape[1]
    for k in range(6):
        w[k] = e[k] * scale[k]
        for a in range(n):
            W[k, a] = J[k, a] * scale[k] * js[a] * free[a]
    if n <= 6:
        for a in range(n):
            g = 0.0
            for k in range(6):
                g += W[k, a] * w[k]
            dq[a] = g
            for b in range(a, n):
                h = 0.0
                for k in range(6):
                    h += W[k, a] * W[k, b]
                H[a, b] = h
                H[b, a] = h
            H[a, a] += lam
        lu_solve(H, dq)
        for a in range(n):
            dq[a] *= js[a]
        return
    for r in range(6):
        for c in range(r, 6):
            h = 0.0
            for k in range(n):
                h += W[r, k] * W[c, k]
            H[r, c] = h
            H[c, r] = h
        H[r, r] += lam
    lu_solve(H, w)
    for a in range(n):
        g = 0.0
        for k in range(6):
            g += W[k, a] * w[k]
        dq[a] = g * js[a]


@jit_callee
def normal(J: Array, e: Array, scale: Array, js: Array, W: Array, w: Array, N: Array,
            g: Array) -> None:
    """The current point's normal equations, 6×6 whatever n: ``W = J̃`` (zero columns
    past n for n < 6), ``w = ẽ``, ``g = J̃ᵀẽ`` and ``N = J̃ᵀJ̃`` (``J̃J̃ᵀ`` for n > 6);
    computed again whenever the point moves (a step that is not finite leaves it)."""
    n = J.shape[1]
    for k in range(6):
        w[k] = e[k] * scale[k]
        for a in range(n):
            W[k, a] = J[k, a] * scale[k] * js[a]
    if n <= 6:
        for a in range(6):
            t = 0.0
            for k in range(6):
                t += W[k, a] * w[k]
            g[a] = t
            for b in range(a, 6):
                h = 0.0
                for k in range(6):
                    h += W[k, a] * W[k, b]
                N[a, b] = h
                N[b, a] = h
        return
    for a in range(n):
        t = 0.0
        for k in range(6):
            t += W[k, a] * w[k]
        g[a] = t
    for r in range(6):
        for c in range(r, 6):
            h = 0.0
            for k in range(n):
                h += W[r, k] * W[c, k]
            N[r, c] = h
            N[c, r] = h
