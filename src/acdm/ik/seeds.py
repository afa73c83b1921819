"""The first start when no ``q0`` is given: the joint values of the nearest of a table of
poses.

A table of :data:`SIZE` joint vectors spread over the ranges (points of the ``R_n``
sequence, :func:`acdm.ik.ranges.lattice`, with offset ½; a rotary joint's values over
one turn of its range at most, as whole turns give the same poses) and their tool poses
is made once per end effector (:class:`~acdm.ik.context.BranchContext`). A target's
first attempt starts from the table entry whose pose is nearest to it: the weighted
squared distance of the positions (divided by the squared length scale) and of the
rotation matrices' entries, with the mask's weights. From there the solver needs about
two iterations fewer than from a random point (8 instead of 10 for half of the paper
robot's targets), which is more than the search costs (a vectorised pass over the
table, well under a microsecond compiled). The restarts are not taken from the table:
they stay spread over the ranges at random (:mod:`acdm.ik.ranges`).

The compiled kernels search the same table with the same arithmetic in the same order
(:func:`acdm.ik.kernels.ranges_kernel.nearest`), so both solvers start alike.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from acdm.ik.ranges import TURN, lattice
from acdm.kinematics.compiled import CompiledChain
from acdm.kinematics.kernels import backend

__all__ = ["SIZE", "StartTable", "distance_weights", "nearest", "start_table"]

Array = NDArray[np.float64]

#: Entries of a table.
SIZE = 256


@dataclass(frozen=True, eq=False)
class StartTable:
    """Joint vectors and their tool poses.

    Attributes:
        q: ``(SIZE, n)`` joint values, within the ranges.
        features: ``(12, SIZE)`` tool position (length unit, 3 rows) and rotation
            matrix entries (row-major, 9 rows) of each entry, C order (the kernels read
            one feature of every entry at a time).
    """

    q: Array
    features: Array


def start_table(kernel: CompiledChain, lower: Array, upper: Array) -> StartTable:
    """The table of a chain on its own joints with ranges ``lower``, ``upper``."""
    n = kernel.n
    span = np.where(np.asarray(kernel.revolute, dtype=bool), np.minimum(upper - lower, TURN),
                    upper - lower)
    alpha = lattice(n)
    phi = np.full(n, 0.5)
    # draw(phi, i, alpha, lower, lower + span) for every i at once (the same operations,
    # element by element, so the same numbers)
    u = phi + np.arange(SIZE)[:, None] * alpha
    u -= np.floor(u)
    q = lower + ((lower + span) - lower) * u
    q = np.minimum(q, upper).reshape(SIZE, n)
    T = np.empty((SIZE, 4, 4))
    if not backend.active().fk_batch(kernel.params, kernel.free, np.ascontiguousarray(q), T):
        T, _ = kernel.fk_jacobian(q)  # pragma: no cover - the kernels take finite q
    features = np.concatenate([T[:, :3, 3], T[:, :3, :3].reshape(SIZE, 9)], axis=1).T
    return StartTable(q, np.ascontiguousarray(features, dtype=np.float64))


def distance_weights(weights: tuple[float, ...], length_scale: float) -> Array:
    """``(12,)`` the factors of the squared feature differences: each position axis's
    weight over the squared length scale, the mean rotation weight for the nine
    rotation entries."""
    w = np.asarray(weights, dtype=np.float64)
    rot = float(w[3:].mean())
    out: Array = np.concatenate([w[:3] / (length_scale * length_scale), np.full(9, rot)])
    return out


def nearest(table: StartTable, targets: Array, factors: Array) -> NDArray[np.intp]:
    """``(N,)`` index of the entry nearest each target ``(N, 4, 4)``: the smallest
    ``Σ_k factors[k] · (t_k − f_k)²`` (the first of equal ones), summed over ``k`` in
    order."""
    t = np.concatenate([targets[:, :3, 3], targets[:, :3, :3].reshape(-1, 9)], axis=1)
    d = np.zeros((targets.shape[0], table.features.shape[1]))
    for k in range(12):
        diff = t[:, k, None] - table.features[k][None, :]
        d += factors[k] * (diff * diff)
    out: NDArray[np.intp] = np.argmin(d, axis=1)
    return out
