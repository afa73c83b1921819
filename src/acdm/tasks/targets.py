"""Poses inside a tolerance: what a solver aims its IK (and a base placement) at.

A tolerated pose (:class:`~acdm.tasks.tolerance.ToleratedPose`) accepts a set of poses;
a solver needs concrete ones. :func:`candidate_poses` proposes them, best first: the
nominal pose when it is accepted, then the centre of the tolerated region, then random
poses of the region. Every pose returned is accepted by the tolerance (each proposal is
checked with :meth:`~acdm.tasks.tolerance.ToleratedPose.accepts`).

Proposals are drawn per projection family, in the frame the projections use:

- translation: ``x``/``y``/``z`` intervals, or a cylinder (``r_cyl``, ``phi_cyl``, ``z``)
  or a sphere (``r_sph``, ``theta``, ``phi_sph``), each interval clipped to
  ``±``:data:`FREE_SPAN` (m; an interval lying wholly beyond: its first
  ``2·FREE_SPAN`` from the end nearer the nominal);
- rotation: ``N_x``/``N_y``/``N_z`` intervals, or a rotation vector of angle up to the
  ``Theta_R`` bound; none of these: the nominal rotation (the tolerance leaves rotation
  free; :func:`orientation_free` tells a solver to solve IK for position only).

>>> import numpy as np
>>> from acdm.tasks.tolerance import ToleratedPose
>>> ring = ToleratedPose.of(np.eye(4), {"r_sph": (0.03, 0.06)})
>>> poses = candidate_poses(ring, np.random.default_rng(0), 4)
>>> len(poses), all(ring.accepts(T) for T in poses)
(4, True)
>>> orientation_free(ring)
True
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from acdm.tasks.tolerance import ToleratedPose

__all__ = ["FREE_SPAN", "candidate_poses", "orientation_free"]

Array = NDArray[np.float64]

#: Half-width (m, rad) a proposal spans along a translation left unbounded.
FREE_SPAN = 0.5
#: Proposals drawn per pose returned before giving up.
TRIES = 200

_ROTATIONAL = ("Theta_R", "N_x", "N_y", "N_z")


def orientation_free(pose: ToleratedPose) -> bool:
    """Whether the tolerance constrains no rotation (no ``Theta_R``, ``N_*``)."""
    return not any(p.name in _ROTATIONAL for p in pose.projections)


def _bounds(pose: ToleratedPose, name: str, default: tuple[float, float]
            ) -> tuple[float, float]:
    lo, hi = default
    for p in pose.projections:
        if p.name == name:
            lo, hi = max(lo, p.lower), min(hi, p.upper)
    return lo, hi


def _clip(lo: float, hi: float, span: float = FREE_SPAN) -> tuple[float, float]:
    """The part of ``[lo, hi]`` within ``±span``; an interval lying wholly beyond it: its
    first ``2·span`` from the end nearer 0."""
    if max(lo, -span) <= min(hi, span):
        return max(lo, -span), min(hi, span)
    return (lo, min(hi, lo + 2 * span)) if lo > span else (max(lo, hi - 2 * span), hi)


def _pick(lo: float, hi: float, u: float) -> float:
    return lo + (hi - lo) * u


def _translation(pose: ToleratedPose, u: Array) -> Array:
    """A deviation translation from 3 numbers in [0, 1] (0.5: the centre)."""
    names = {p.name for p in pose.projections}
    z = _clip(*_bounds(pose, "z", (-math.inf, math.inf)))
    if names & {"r_sph", "theta", "phi_sph"}:
        r = _clip(*_bounds(pose, "r_sph", (0.0, math.inf)))
        th = _bounds(pose, "theta", (0.0, math.pi))
        ph = _bounds(pose, "phi_sph", (-math.pi, math.pi))
        ph = (max(ph[0], _bounds(pose, "phi_cyl", ph)[0]),
              min(ph[1], _bounds(pose, "phi_cyl", ph)[1]))
        rr, t, f = _pick(*r, u[0]), _pick(*th, u[1]), _pick(*ph, u[2])
        return np.array([rr * math.sin(t) * math.cos(f), rr * math.sin(t) * math.sin(f),
                         rr * math.cos(t)])
    if names & {"r_cyl", "phi_cyl"}:
        r = _clip(*_bounds(pose, "r_cyl", (0.0, math.inf)))
        ph = _bounds(pose, "phi_cyl", (-math.pi, math.pi))
        rr, f = _pick(*r, u[0]), _pick(*ph, u[1])
        return np.array([rr * math.cos(f), rr * math.sin(f), _pick(*z, u[2])])
    x = _clip(*_bounds(pose, "x", (-math.inf, math.inf)))
    y = _clip(*_bounds(pose, "y", (-math.inf, math.inf)))
    if not names & {"x", "y", "z"}:
        return np.zeros(3)
    return np.array([_pick(*x, u[0]), _pick(*y, u[1]), _pick(*z, u[2])])


def _rotation(pose: ToleratedPose, u: Array) -> Array:
    """A deviation rotation (3×3) from 3 numbers in [0, 1]."""
    from scipy.spatial.transform import Rotation

    names = {p.name for p in pose.projections}
    if not names & set(_ROTATIONAL):
        return np.eye(3)
    top = _bounds(pose, "Theta_R", (0.0, math.pi))[1]
    vec = np.array([_pick(*_clip(*_bounds(pose, f"N_{a}", (-top, top)), top), w)
                    for a, w in zip("xyz", u, strict=True)])
    return np.asarray(Rotation.from_rotvec(vec).as_matrix(), dtype=np.float64)


def _deviation(pose: ToleratedPose, u: Array) -> Array:
    delta = np.eye(4)
    delta[:3, :3] = _rotation(pose, u[3:])
    delta[:3, 3] = _translation(pose, u[:3])
    if pose.projections and all(p.frame == "world" for p in pose.projections):
        R = pose.matrix()[:3, :3]   # a world-axes deviation back to the nominal's axes
        delta[:3, :3] = R.T @ delta[:3, :3] @ R
        delta[:3, 3] = R.T @ delta[:3, 3]
    return delta


def candidate_poses(pose: ToleratedPose, rng: np.random.Generator, count: int
                    ) -> list[Array]:
    """Up to ``count`` poses (4×4, world, m) that ``pose`` accepts, best first: the
    nominal (if accepted), the centre of the region, then random ones (fewer when the
    region is so thin that proposals keep missing it)."""
    nominal = pose.matrix()
    out: list[Array] = []
    if pose.accepts(nominal):
        out.append(nominal)
    proposals = [np.full(6, 0.5)]
    tries = 0
    while len(out) < count and tries < TRIES * count:
        u = proposals.pop() if proposals else rng.uniform(0.0, 1.0, 6)
        tries += 1
        T = nominal @ _deviation(pose, u)
        if pose.accepts(T) and not any(np.array_equal(T, o) for o in out):
            out.append(T)
    return out
