"""The packed parameter vector every compiled kernel reads: the contract between
:mod:`acdm.kinematics.compiled` (which writes it) and the kernels (which read it).

``[n, dof, kinds…, qindex…, C_0 (16, row-major), …, C_n]``: the number of joints on the
chain, the length of the joint vector ``q`` the kernels are given, each joint's kind
(:data:`KIND_R` or :data:`KIND_D`), its column in ``q``, and the constant transforms
between the joints.

>>> p = pack(np.stack([np.eye(4)] * 2), np.array([KIND_R]), np.array([0]), 1)
>>> p[:4].tolist()
[1.0, 1.0, 0.0, 0.0]
>>> consts, kinds, qindex, dof = unpack(p)
>>> consts.shape, kinds.tolist(), qindex.tolist(), dof
((2, 4, 4), [0], [0], 1)
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

__all__ = ["KIND_D", "KIND_R", "pack", "unpack"]

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]

#: Joint kind codes: a rotation about (R) or a translation along (D) the local z axis.
KIND_R = 0
KIND_D = 1


def pack(consts: Array, kinds: IntArray, qindex: IntArray, dof: int) -> Array:
    """The packed parameter vector (see the module docstring)."""
    n = int(kinds.shape[0])
    return np.concatenate([[float(n), float(dof)], kinds.astype(np.float64),
                           qindex.astype(np.float64), consts.reshape(-1)]).astype(np.float64)


def unpack(params: Array) -> tuple[Array, IntArray, IntArray, int]:
    """``(consts, kinds, qindex, dof)`` from a packed vector (inverse of :func:`pack`)."""
    n, dof = int(params[0]), int(params[1])
    kinds = params[2:2 + n].astype(np.int64)
    qindex = params[2 + n:2 + 2 * n].astype(np.int64)
    return params[2 + 2 * n:].reshape(n + 1, 4, 4), kinds, qindex, dof
