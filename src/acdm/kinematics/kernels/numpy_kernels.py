"""The kernels of :mod:`~acdm.kinematics.kernels.fk_kernel` and
:mod:`~acdm.kinematics.kernels.jacobian_kernel` in plain numpy (vectorised over the
batch): used when numba cannot be imported, or when chosen with
:func:`acdm.kinematics.kernels.backend.select`. Same arguments, same results to rounding.

>>> from acdm.kinematics.compiled import compile_chain
>>> from acdm.kinematics import Chain, Fixed, Revolute
>>> a = compile_chain(Chain((Revolute(), Fixed(xyz=(100, 0, 0)))))
>>> J = np.empty((6, 1))
>>> jac_one(a.params, a.free, np.array([np.pi / 2]), J)
True
>>> np.round(J[:, 0], 9).tolist()
[-100.0, 0.0, 0.0, 0.0, 0.0, 1.0]
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from acdm.kinematics.kernels.layout import unpack

__all__ = ["chain_walk", "fk_batch", "fk_jacobian_batch", "fk_one", "jac_batch", "jac_one"]

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]


def chain_walk(consts: Array, kinds: IntArray, qindex: IntArray, q: Array, *,
               frames: bool = False) -> tuple[Array, Array, Array, Array, Array | None]:
    """Walk a compiled chain for a batch: the one numpy evaluation of a chain.

    Args:
        consts: ``(n + 1, 4, 4)`` constant transforms.
        kinds: ``(n,)`` joint kinds (``0``: R, ``1``: D).
        qindex: ``(n,)`` column of each joint in ``q``.
        q: ``(N, dof)`` joint values.
        frames: Whether to keep the frame before each joint.

    Returns:
        ``(R, p, z, o, before)``: the end rotations ``(N, 3, 3)`` and positions
        ``(N, 3)``, each joint's axis ``z`` and origin ``o`` ``(N, n, 3)`` (base frame),
        and the frames before each joint ``(N, n, 4, 4)`` (``None`` unless asked for).
    """
    N = q.shape[0]
    n = kinds.shape[0]
    R = np.broadcast_to(consts[0, :3, :3], (N, 3, 3)).copy()
    p = np.broadcast_to(consts[0, :3, 3], (N, 3)).copy()
    z = np.empty((N, n, 3))
    o = np.empty((N, n, 3))
    before = np.zeros((N, n, 4, 4)) if frames else None
    for j in range(n + 1):
        if j:
            p = p + R @ consts[j, :3, 3]
            R = R @ consts[j, :3, :3]
        if j == n:
            break
        z[:, j], o[:, j] = R[:, :, 2], p
        if before is not None:
            before[:, j, :3, :3], before[:, j, :3, 3], before[:, j, 3, 3] = R, p, 1.0
        v = q[:, qindex[j]]
        if kinds[j] == 0:
            c, s = np.cos(v)[:, None], np.sin(v)[:, None]
            x = R[:, :, 0].copy()
            R[:, :, 0] = c * x + s * R[:, :, 1]
            R[:, :, 1] = c * R[:, :, 1] - s * x
        else:
            p = p + v[:, None] * R[:, :, 2]
    return R, p, z, o, before


def fk_jacobian_batch(consts: Array, kinds: IntArray, qindex: IntArray, q: Array,
                      jacobian: bool) -> tuple[Array, Array | None]:
    """Poses ``(N, 4, 4)`` and, if asked, Jacobians ``(N, 6, dof)`` for ``q`` ``(N, dof)``."""
    N = q.shape[0]
    R, p, z, o, _ = chain_walk(consts, kinds, qindex, q)
    T = np.zeros((N, 4, 4))
    T[:, :3, :3], T[:, :3, 3], T[:, 3, 3] = R, p, 1.0
    if not jacobian:
        return T, None
    rev = (kinds == 0)[None, :, None]
    J = np.zeros((N, 6, q.shape[1]))
    J[:, :3, qindex] = np.where(rev, np.cross(z, p[:, None, :] - o), z).transpose(0, 2, 1)
    J[:, 3:, qindex] = np.where(rev, z, 0.0).transpose(0, 2, 1)
    return T, J


def _accept(params: Array, bounds: Array, q: Array, ndim: int) -> bool:
    """numba's contract: ``TypeError`` for another dtype, rank or layout; False for a
    wrong length, a non-finite entry or one outside ``bounds``."""
    if not (isinstance(q, np.ndarray) and q.dtype == np.float64 and q.ndim == ndim
            and q.flags.c_contiguous):
        raise TypeError("expected a C-contiguous float64 array of "
                        f"{ndim} dimension(s), got {type(q).__name__}")
    n = q.shape[-1]
    if n != int(params[1]) or bounds.shape != (2 * n,) or not np.all(np.isfinite(q)):
        return False
    return bool(np.all((q >= bounds[:n]) & (q <= bounds[n:])))


def fk_one(params: Array, bounds: Array, q: Array, out: Array) -> bool:
    """One pose (see :func:`acdm.kinematics.kernels.fk_kernel.fk_one`)."""
    if not _accept(params, bounds, q, 1):
        return False
    C, kinds, qindex, _ = unpack(params)
    out[...] = fk_jacobian_batch(C, kinds, qindex, q[None], False)[0][0]
    return True


def fk_batch(params: Array, bounds: Array, q: Array, out: Array) -> bool:
    """A batch of poses (see :func:`acdm.kinematics.kernels.fk_kernel.fk_batch`)."""
    if not _accept(params, bounds, q, 2):
        return False
    C, kinds, qindex, _ = unpack(params)
    for start in range(0, q.shape[0], _CHUNK):  # chunks bound the temporaries
        part = slice(start, start + _CHUNK)
        out[part] = fk_jacobian_batch(C, kinds, qindex, q[part], False)[0]
    return True


def jac_one(params: Array, bounds: Array, q: Array, J: Array) -> bool:
    """One Jacobian (see :func:`acdm.kinematics.kernels.jacobian_kernel.jac_one`)."""
    if not _accept(params, bounds, q, 1):
        return False
    C, kinds, qindex, _ = unpack(params)
    Jb = fk_jacobian_batch(C, kinds, qindex, q[None], True)[1]
    assert Jb is not None
    J[...] = Jb[0]
    return True


def jac_batch(params: Array, bounds: Array, q: Array, J: Array) -> bool:
    """A batch of Jacobians (see :func:`acdm.kinematics.kernels.jacobian_kernel.jac_batch`)."""
    if not _accept(params, bounds, q, 2):
        return False
    C, kinds, qindex, _ = unpack(params)
    for start in range(0, q.shape[0], _CHUNK):
        part = slice(start, start + _CHUNK)
        Jb = fk_jacobian_batch(C, kinds, qindex, q[part], True)[1]
        assert Jb is not None
        J[part] = Jb
    return True


_CHUNK = 65536
