"""Targets a serial candidate provably cannot reach, screened before any IK.

The bounds are those the IK itself checks (:func:`acdm.ik.bounds.out_of_reach`: the
reach bound, and the bounds of a chain whose rotary axes are all parallel), so a target
excluded here is one the IK would refuse without iterating.
:func:`may_be_beyond` marks, for a whole batch of chains in array operations, the
chains for which a bound may exclude a target (with a margin, so an unmarked chain has
none out of reach); :func:`beyond_reach` runs the IK's test on a marked one and gives
each excluded target's reason. :func:`acdm.design.fast.evaluate_chains` uses both.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from acdm.design.numeric import NumericChain
from acdm.ik.bounds import chain_bounds, out_of_reach
from acdm.kinematics.compiled import CompiledChain
from acdm.kinematics.kernels.layout import KIND_R, unpack

__all__ = ["beyond_reach", "may_be_beyond", "point_text"]

Array = NDArray[np.float64]


def point_text(v: Array) -> str:
    """``(x, y, z)`` with four significant digits, as the reasons print a point."""
    return "(" + ", ".join(f"{x:.4g}" for x in v) + ")"


def beyond_reach(chain: NumericChain, problem: Any) -> dict[int, tuple[str, str]]:
    """Targets provably out of reach, with the IK's reason (the bounds the IK checks,
    :func:`acdm.ik.bounds.out_of_reach`, on the chain with its ranges)."""
    out = {}
    unit = problem.inventory.length_unit
    consts, kinds, qindex, dof = unpack(chain.params)
    kernel = CompiledChain("", consts, kinds, qindex, dof, chain.params)
    bounds = chain_bounds(kernel, chain.lower, chain.upper)
    for i, t in enumerate(problem.task.targets):
        why = out_of_reach(bounds, t.pose[None], tuple(float(m) for m in t.mask),
                           t.tol_position, t.tol_rotation, unit)[0]
        if why:
            stage = "reach" if "farther than the reach bound" in why else "ik"
            out[i] = (stage, f"{t.name} at {point_text(t.pose[:3, 3])} {unit} was not reached: "
                      f"{why}")
    return out


def may_be_beyond(chains: Sequence[NumericChain], problem: Any) -> NDArray[np.bool_]:
    """``(C,)``: whether a bound of :func:`beyond_reach` may exclude a target of each chain,
    for all chains at once, with a margin (a chain not marked has no target out of
    reach; the marked ones go through :func:`beyond_reach`, the IK's own test).

    The reach bound is tested on the distances with a relative margin of ``1e-7``; the
    parallel-axes bounds apply only when every rotary axis at ``q = 0`` is parallel to
    the first (``|cos| ≥ 1 − 1e-6`` here, where the IK asks ``|sin| ≤ 1e-12``)."""
    targets = problem.task.targets
    C = len(chains)
    if not C or not targets:
        return np.zeros(C, dtype=bool)
    P = np.stack([t.pose[:3, 3] for t in targets])
    weighed = np.array([all(m > 0 for m in t.mask[:3]) for t in targets])
    tol = np.array([t.tol_position for t in targets])
    origin = np.stack([ch.consts[0, :3, 3] for ch in chains])
    reach = np.array([ch.reach for ch in chains])
    dist = np.linalg.norm(P[None] - origin[:, None], axis=-1)
    limit = reach[:, None] * (1 + 1e-9) + tol[None] - 1e-7 * np.maximum(reach, 1.0)[:, None]
    out: NDArray[np.bool_] = np.any(weighed[None] & (dist > limit), axis=1)
    groups: dict[bytes, list[int]] = {}
    for k, ch in enumerate(chains):
        groups.setdefault(ch.kinds.tobytes(), []).append(k)
    for rows in groups.values():
        kinds = chains[rows[0]].kinds
        rot = np.flatnonzero(kinds == KIND_R)
        if rot.size == 0:
            continue
        consts = np.stack([chains[k].consts for k in rows])
        R = consts[:, 0, :3, :3]
        z = np.empty((len(rows), kinds.shape[0], 3))
        for j in range(kinds.shape[0]):  # the axes at q = 0 (no joint moves a frame)
            z[:, j] = R[:, :, 2]
            R = R @ consts[:, j + 1, :3, :3]
        cos = np.einsum("ck,cjk->cj", z[:, rot[0]], z[:, rot])
        out[rows] |= np.all(np.abs(cos) >= 1 - 1e-6, axis=1)
    return out
