"""The 1D and 2D searches run as compiled code (:mod:`acdm.ik.kernels.search_1d_kernel`,
:mod:`acdm.ik.kernels.search_2d_kernel`; :func:`compiled_2d` as :func:`compiled_1d`).

:func:`compiled_1d` gives what :func:`acdm.ik.closed.search.search_1d` gives (the same
roots, least-error sample and touches, values equal to rounding), or ``None`` when the
compiled kernels are not the active backend (:mod:`acdm.kinematics.kernels.backend`;
the one-shot commands of the CLI use numpy) or its rows do not fit. The kernel belongs
to the warm-up group :data:`acdm.ik.kernels.CLOSED_GROUP`: compiled by ``acdm
warm-up`` or, the first time it is used, once (saying so).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from acdm.ik.closed.search import Root
from acdm.kinematics.kernels import backend

__all__ = ["BLOCKS", "TWO_INTERSECTING", "TWO_PARALLEL", "active", "compiled_1d", "compiled_2d",
           "pack_1d", "pack_2d"]

Array = NDArray[np.float64]

#: :data:`acdm.ik.kernels.search_errors.TWO_PARALLEL` and ``TWO_INTERSECTING`` (the
#: kernels are imported only when used; tested equal).
TWO_PARALLEL, TWO_INTERSECTING = 1, 2
#: Where each argument of a family's error function goes in the packed ``(6, 6, 3)``
#: array (block, first row; :mod:`acdm.ik.kernels.search_errors`), in the order of
#: the arguments.
BLOCKS: dict[int, tuple[tuple[int, int], ...]] = {
    # h, R, p16, V, K, P, c
    TWO_PARALLEL: ((0, 0), (4, 0), (4, 3), (1, 0), (2, 0), (3, 0), (4, 4)),
    # h, o, w, p0, p1, p2, R h6
    TWO_INTERSECTING: ((0, 0), (1, 0), (2, 0), (2, 1), (2, 2), (2, 3), (2, 4)),
}

_KERNELS: list[Any] = []
_KERNELS_2D: list[Any] = []


def active() -> bool:
    """Whether the compiled kernels are the active backend."""
    K = backend.ACTIVE[0] if backend.ACTIVE else backend.active()
    return bool(K.name == "numba")


def _kernel() -> Any:
    if not _KERNELS:
        from acdm.ik.kernels import CLOSED_GROUP
        from acdm.kinematics.kernels import warm

        warm.load(CLOSED_GROUP)  # compiles once (saying so), else loads from numba's cache
        from acdm.ik.kernels import search_1d_kernel

        _KERNELS.append(search_1d_kernel)
    return _KERNELS[0]


def _kernel_2d() -> Any:
    if not _KERNELS_2D:
        _kernel()  # the group loaded (or compiled) once
        from acdm.ik.kernels import search_2d_kernel

        _KERNELS_2D.append(search_2d_kernel)
    return _KERNELS_2D[0]


def pack_2d(args: tuple[Array, ...]) -> Array:
    """The 2D error function's arguments ``(h, p16, V, R h6, a, b)`` packed into the
    kernel's ``(6, 6, 3)`` array (:mod:`acdm.ik.kernels.search_2d_kernel`)."""
    h, p16, V, Rh6, a, b = args
    D = np.zeros((6, 6, 3))
    D[0] = h
    D[1, :5] = V
    D[2, 0], D[2, 1], D[2, 2], D[2, 3], D[2, 4] = p16, Rh6, a, b, -V[2]
    return D


def compiled_2d(args: tuple[Array, ...], samples: int, tol: float
                ) -> tuple[list[Root], Root] | None:
    """:func:`acdm.ik.closed.search.search_2d` of the general 6R chain (``args``: the
    numpy error function's) by the compiled kernel; ``None`` when it does not apply."""
    if not active():
        return None
    K = _kernel_2d()
    out = np.empty((K.ROWS, 4 + K.WIDTH))
    m = int(K.search_2d(pack_2d(args), samples, float(tol), out))
    if m < 0:
        return None
    roots: list[Root] = []
    best: Root = (np.zeros(2), np.zeros(K.WIDTH), np.inf)
    for row in out[:m]:
        found: Root = (row[1:3].copy(), row[4:].copy(), float(row[3]))
        if row[0] == K.ROOT:
            roots.append(found)
        else:
            best = found
    return roots, best


def pack_1d(kind: int, args: tuple[Array, ...]) -> Array:
    """The error function's arguments ``args`` (as the numpy search takes them) packed
    into the kernel's ``(6, 6, 3)`` array."""
    D = np.zeros((6, 6, 3))
    for (block, first), value in zip(BLOCKS[kind], args, strict=True):
        flat = np.asarray(value, dtype=np.float64).reshape(-1)
        if flat.shape[0] % 3:  # (|p2|, length scale): a row padded with 0
            flat = np.append(flat, np.zeros(3 - flat.shape[0] % 3))
        rows = flat.reshape(-1, 3)
        D[block, first:first + rows.shape[0]] = rows
    return D


def compiled_1d(kind: int, args: tuple[Array, ...], samples: int
                ) -> tuple[list[Root], Root, list[Root]] | None:
    """:func:`acdm.ik.closed.search.search_1d` of the search ``kind`` (``args``: the
    numpy error function's) by the compiled kernel; ``None`` when it does not apply."""
    if not active():
        return None
    K = _kernel()
    out = np.empty((K.ROWS, 3 + K.WIDTH))
    m = int(K.search_1d(kind, pack_1d(kind, args), samples, out))
    if m < 0:
        return None
    roots: list[Root] = []
    touches: list[Root] = []
    best: Root = (np.zeros(1), np.zeros(K.WIDTH), np.inf)
    for row in out[:m]:
        found: Root = (row[1:2].copy(), row[3:].copy(), float(row[2]))
        if row[0] == K.ROOT:
            roots.append(found)
        elif row[0] == K.BEST:
            best = found
        else:
            touches.append(found)
    return roots, best, touches
