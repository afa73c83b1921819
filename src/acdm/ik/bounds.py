"""Proofs that a target is out of reach: bounds every configuration obeys.

The solvers' failure proves nothing: an attempt may miss a solution that exists. A
target is reported *out of reach* only when one of these bounds, which hold for every
joint vector within the ranges, excludes it (:func:`out_of_reach`); every other failure
says how hard the solver looked (:func:`acdm.ik.batch.verify`).

- **Reach.** Rotations about a joint axis keep distances from the points on it, so the
  tool origin stays within :attr:`ChainBounds.reach` (the lengths of the constant
  translations after the first joint, plus each prismatic joint's largest travel) of a
  point on the first joint's axis.
- **Parallel axes** (planar arms, SCARA). When every rotary axis of the chain is
  parallel to one direction ``a`` in one configuration, it is in all of them (a
  rotation about ``a`` keeps ``a`` where it is), so the tool's rotation is
  ``Rot(a, φ) · R₀`` for some ``φ``: a target turned by ``θ`` away from every such
  rotation is missed by at least ``θ`` (the angle between ``R*R₀ᵀa`` and ``a``), and
  the tool's coordinate along ``a`` is affine in the prismatic joints alone (rotations
  about ``a`` keep it), so it lies within the interval their travel spans.

A bound is applied only where the mask weighs every axis it speaks about (all three
position axes, all three rotation axes): a masked error could be smaller.

>>> from acdm.kinematics.model import Branch, KinematicModel, Segment
>>> from acdm.kinematics.steps import Fixed, Revolute
>>> from acdm.kinematics.compiled import compiled_model
>>> m = KinematicModel((Segment("R1", (Revolute(), Fixed(xyz=(100, 0, 0))), 0, None),),
...                    (Branch("R1", (0,)),), (), (), "mm")
>>> b = chain_bounds(compiled_model(m).branch(None), np.array([-1.0]), np.array([1.0]))
>>> b.reach, b.axis.tolist(), b.along
(100.0, [0.0, 0.0, 1.0], (0.0, 0.0))
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from acdm.kinematics.compiled import CompiledChain

__all__ = ["ChainBounds", "chain_bounds", "out_of_reach"]

Array = NDArray[np.float64]

#: Axes closer to parallel than this (the sine of their angle) count as parallel.
PARALLEL_TOL = 1e-12
#: Relative slack of a bound (rounding of the chain's constants).
SLACK = 1e-9


@dataclass(frozen=True, eq=False)
class ChainBounds:
    """What bounds the tool of one chain (length unit, base frame).

    Attributes:
        origin: ``(3,)`` a point on the first joint's axis (the base origin without
            joints).
        reach: The tool origin is never farther than this from :attr:`origin`.
        axis: ``(3,)`` the common direction of every rotary axis when they are all
            parallel (and there is at least one), else ``None``.
        rotation: ``(3, 3)`` the tool rotation at ``q = 0`` (used with :attr:`axis`).
        along: ``(low, high)`` the interval of the tool coordinate along :attr:`axis`
            (``None`` without one).
    """

    origin: Array
    reach: float
    axis: Array | None
    rotation: Array
    along: tuple[float, float] | None


def chain_bounds(kernel: CompiledChain, lower: Array, upper: Array) -> ChainBounds:
    """The bounds of a chain on its own joints, with ranges ``lower``, ``upper``."""
    revolute = np.asarray(kernel.revolute, dtype=bool)
    travel = float(sum(max(abs(lo), abs(hi)) for lo, hi, rev
                       in zip(lower, upper, revolute, strict=True) if not rev))
    origin = kernel.consts[0, :3, 3].copy()
    reach = kernel.reach + travel
    axes, _ = kernel.axis_lines(np.zeros(kernel.dof))
    end = kernel.end(np.zeros(kernel.dof))
    axis = None
    along = None
    if revolute.any():
        a = axes[np.flatnonzero(revolute)[0]]
        if all(np.linalg.norm(np.cross(a, axes[j])) <= PARALLEL_TOL
               for j in np.flatnonzero(revolute)):
            axis = a / np.linalg.norm(a)
            base = float(end[:3, 3] @ axis)
            s = axes[~revolute] @ axis
            lo_d, hi_d = lower[~revolute] * s, upper[~revolute] * s
            along = (base + float(np.minimum(lo_d, hi_d).sum()),
                     base + float(np.maximum(lo_d, hi_d).sum()))
    return ChainBounds(origin, float(reach), axis, end[:3, :3].copy(), along)


def out_of_reach(bounds: ChainBounds, targets: Array, weights: tuple[float, ...],
                 tol_pos: float, tol_rot: float, unit: str) -> list[str]:
    """Per target ``(N, 4, 4)`` (valid poses), why it is provably out of reach, or
    ``""`` where no bound excludes it."""
    N = targets.shape[0]
    reasons = [""] * N
    if N == 0:
        return reasons
    position = all(w > 0 for w in weights[:3])
    rotation = all(w > 0 for w in weights[3:])
    p = targets[:, :3, 3]
    size = max(bounds.reach, 1.0)
    if position:
        dist = np.linalg.norm(p - bounds.origin, axis=1)
        for i in np.flatnonzero(dist > bounds.reach * (1 + SLACK) + tol_pos):
            reasons[i] = (f"target position is out of reach: {dist[i]:.6g} {unit} from the "
                          f"first joint axis, farther than the reach bound "
                          f"{bounds.reach:.6g} {unit}")
    if bounds.axis is None:
        return reasons
    a = bounds.axis
    shown = ", ".join(f"{v:.6g}" for v in a)
    if position and bounds.along is not None:
        lo, hi = bounds.along
        h = p @ a
        slack = SLACK * size + tol_pos
        for i in np.flatnonzero((h < lo - slack) | (h > hi + slack)):
            if not reasons[i]:
                span = (f"is fixed at {lo:.6g} {unit}" if hi - lo <= SLACK * size
                        else f"stays within {lo:.6g} to {hi:.6g} {unit}, the travel of the "
                        "prismatic joints")
                reasons[i] = (f"target position is out of reach: every rotary axis is "
                              f"parallel to ({shown}), so the tool's coordinate along it "
                              f"{span}, and the target's is {h[i]:.6g} {unit}")
    if rotation:
        moved = targets[:, :3, :3] @ bounds.rotation.T @ a
        tilt = np.arctan2(np.linalg.norm(np.cross(moved, a), axis=1), moved @ a)
        for i in np.flatnonzero(tilt > tol_rot * (1 + SLACK) + 1e-12):
            if not reasons[i]:
                reasons[i] = (f"target orientation is out of reach: every rotary axis is "
                              f"parallel to ({shown}), so the tool only turns about it, "
                              f"and the target is tilted {tilt[i]:.3g} rad from every "
                              f"such orientation")
    return reasons
