"""Tolerated poses of CoBRA tasks: a nominal pose and intervals on projections of the
deviation from it.

A goal, a base placement or an end-effector constraint gives a pose ``N`` (4×4, world
frame, metres) and a list of projections with ``[lower, upper]`` each. A pose ``T`` is
accepted when every projection of the deviation ``Δ = N⁻¹ · T`` lies in its interval
(all of them: they combine with AND). ``Δ`` is expressed in the nominal frame; with
``toleranceFrame: world`` it is first turned into world axes (``R_N · Δ · R_Nᵀ`` with
``R_N`` the rotation of ``N``), as in Timor 1.1.1.

The projections (Timor 1.1.1's ``Tolerance.from_projection``; ``p`` = translation of
``Δ``, metres; ``r`` its rotation vector, rad):

- ``x``, ``y``, ``z``: the components of ``p``;
- ``r_cyl``: ``√(p_x² + p_y²)``; ``phi_cyl``: its azimuth in ``[−π, π]``;
- ``r_sph``: ``|p|``; ``theta``: ``arccos(p_z / |p|)`` in ``[0, π]``; ``phi_sph``: the
  azimuth of ``p`` in ``[−π, π]`` (``theta`` and ``phi_sph`` are 0 at ``p = 0``);
- ``Theta_R``: the rotation angle of ``Δ`` in ``[0, π]``;
- ``N_x``, ``N_y``, ``N_z``: the components of the rotation vector of ``Δ``.

A pose with no projection accepts every pose (Timor's empty tolerance). Interval ends
are inclusive with a slack of 1e-12 (Timor's rounding allowance).

>>> import numpy as np
>>> pose = ToleratedPose.of(np.eye(4), {"r_sph": (0.0, 0.01), "Theta_R": (0.0, 0.1)})
>>> near, far = np.eye(4), np.eye(4)
>>> near[0, 3], far[0, 3] = 0.005, 0.02
>>> pose.accepts(near), pose.accepts(far), pose.violated(far)
(True, False, ('r_sph',))
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from acdm.kinematics.transforms import inv_transform

__all__ = ["PROJECTIONS", "UNSUPPORTED_PROJECTIONS", "Projection", "ToleratedPose"]

Array = NDArray[np.float64]

#: The projections acdm (and Timor 1.1.1) honour, with the interval each may span.
PROJECTIONS: Mapping[str, tuple[float, float]] = {
    "x": (-math.inf, math.inf), "y": (-math.inf, math.inf), "z": (-math.inf, math.inf),
    "r_cyl": (0.0, math.inf), "phi_cyl": (-math.pi, math.pi),
    "r_sph": (0.0, math.inf), "theta": (0.0, math.pi), "phi_sph": (-math.pi, math.pi),
    "N_x": (-math.pi, math.pi), "N_y": (-math.pi, math.pi), "N_z": (-math.pi, math.pi),
    "Theta_R": (0.0, math.pi),
}

#: Names of the 2022 schema that neither acdm nor Timor 1.1.1 evaluates (``phi`` is
#: ambiguous: Timor names the two azimuths ``phi_cyl`` and ``phi_sph``).
UNSUPPORTED_PROJECTIONS = ("phi", "R", "P", "Y", "Alpha", "Beta", "Gamma", "A", "B", "C",
                           "D")

#: Slack on interval ends (Timor's rounding allowance).
SLACK = 1e-12

Frame = Literal["nominal", "world"]


def _azimuth(x: float, y: float) -> float:
    # Timor's conventions at the origin and on the axes (arctan branches), which
    # atan2 reproduces except that both give 0 at x = y = 0.
    return 0.0 if x == 0.0 and y == 0.0 else math.atan2(y, x)


def rotation_vector(R: ArrayLike) -> Array:
    """The rotation vector (axis · angle, angle in ``[0, π]``, rad) of a rotation matrix
    (scipy's, as Timor uses)."""
    from scipy.spatial.transform import Rotation

    return np.asarray(Rotation.from_matrix(np.asarray(R, dtype=np.float64)).as_rotvec(),
                      dtype=np.float64)


@dataclass(frozen=True)
class Projection:
    """One tolerated projection of the deviation from a nominal pose.

    Attributes:
        name: One of :data:`PROJECTIONS`.
        lower: Lower end (m for ``x y z r_cyl r_sph``, rad otherwise).
        upper: Upper end, same unit.
        frame: ``"nominal"`` (the deviation in the nominal pose's axes, the default) or
            ``"world"`` (in world axes).
    """

    name: str
    lower: float
    upper: float
    frame: Frame = "nominal"

    def value(self, delta: Array) -> float:
        """The projection of the deviation ``delta`` (4×4, nominal⁻¹ · actual, already
        in this projection's frame)."""
        px, py, pz = (float(v) for v in delta[:3, 3])
        name = self.name
        if name in ("x", "y", "z"):
            return (px, py, pz)["xyz".index(name)]
        if name == "r_cyl":
            return math.hypot(px, py)
        if name == "phi_cyl" or name == "phi_sph":
            return _azimuth(px, py)
        if name == "r_sph":
            return math.sqrt(px * px + py * py + pz * pz)
        if name == "theta":
            r = math.sqrt(px * px + py * py + pz * pz)
            return 0.0 if r == 0.0 else math.acos(max(-1.0, min(1.0, pz / r)))
        vector = rotation_vector(delta[:3, :3])
        if name == "Theta_R":
            return float(np.linalg.norm(vector))
        return float(vector["xyz".index(name[-1])])

    def holds(self, value: float) -> bool:
        """Whether ``value`` lies in ``[lower, upper]`` (with :data:`SLACK`)."""
        return self.lower - SLACK <= value <= self.upper + SLACK


@dataclass(frozen=True)
class ToleratedPose:
    """A nominal pose with tolerated projections (CoBRA's ``poseWithTolerance``).

    Attributes:
        nominal: 4×4 rows, world frame, metres.
        projections: What must hold; none: every pose is accepted.
    """

    nominal: tuple[tuple[float, ...], ...]
    projections: tuple[Projection, ...] = ()

    @classmethod
    def of(cls, nominal: ArrayLike, projections: Mapping[str, tuple[float, float]]
           ) -> ToleratedPose:
        """A tolerated pose from a 4×4 array and ``{name: (lower, upper)}`` (nominal
        frame)."""
        rows = tuple(tuple(float(v) for v in row) for row in np.asarray(nominal, float))
        return cls(rows, tuple(Projection(k, float(lo), float(hi))
                               for k, (lo, hi) in projections.items()))

    def matrix(self) -> Array:
        """The nominal pose as a 4×4 float array."""
        return np.array(self.nominal, dtype=np.float64)

    def deviation(self, T: ArrayLike) -> Array:
        """``nominal⁻¹ · T`` (4×4), the deviation in the nominal pose's axes."""
        return inv_transform(self.matrix()) @ np.asarray(T, dtype=np.float64)

    def values(self, T: ArrayLike) -> tuple[float, ...]:
        """Every projection of ``T``'s deviation, in the order of :attr:`projections`."""
        delta = self.deviation(T)
        out = []
        for p in self.projections:
            if p.frame == "world":
                R = np.eye(4)
                R[:3, :3] = self.matrix()[:3, :3]
                out.append(p.value(R @ delta @ R.T))
            else:
                out.append(p.value(delta))
        return tuple(out)

    def accepts(self, T: ArrayLike) -> bool:
        """Whether the pose ``T`` (4×4, world frame, m) is within the tolerance: the
        acceptance test of a goal pose (usable, e.g., to accept an IK solution)."""
        return all(p.holds(v) for p, v in zip(self.projections, self.values(T), strict=True))

    def violated(self, T: ArrayLike) -> tuple[str, ...]:
        """The names of the projections ``T`` violates."""
        return tuple(p.name for p, v in zip(self.projections, self.values(T), strict=True)
                     if not p.holds(v))
