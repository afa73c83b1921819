"""Gosselin's sextic: every assembly mode of a planar 3-RPR, exact.

A planar 3-RPR is one closed sum of three simple ``R · D · R`` legs in one plane, the
D joints actuated. In the plane of the legs, with the origin at the first base joint
``a_1`` and the platform's pose written as the position ``t`` of its first joint
``b_1`` and its rotation ``φ``, leg ``i`` closes when
``|t + R(φ) β_i − α_i|² = ρ_i² − h_i²`` (``α_i``, ``β_i`` the joints in plane
coordinates, ``h_i`` their constant offset along the normal, ``ρ_i`` the centre distance
the actuated length gives). Subtracting the first equation from the others leaves two
equations linear in ``t``; Cramer's rule gives ``t = N(φ) / D(φ)``, and the first
equation becomes ``|N|² + (h_1² − ρ_1²) D² = 0``, of degree 4 in ``cos φ, sin φ``. With
``τ = tan(φ/2)`` (times ``(1 + τ²)⁴``) that is a polynomial of degree 8 in ``τ`` with
the factor ``1 + τ²`` (the spurious roots ``τ = ±i`` of the substitution); dividing it
out leaves Gosselin's sextic. Its real roots (and ``φ = π`` when the degree drops) are
every assembly mode: at most six.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.polynomial import polynomial as P
from numpy.typing import NDArray

from acdm.parallel.fk import Assembly
from acdm.parallel.ik import PrismaticLeg
from acdm.parallel.mobility import space_of
from acdm.parallel.model import ClosedChainModel

__all__ = ["PlanarRPR", "planar_rpr", "sextic"]

Array = NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class PlanarRPR:
    """A planar 3-RPR in plane coordinates (see the module docstring).

    Attributes:
        arcs: Its three arcs.
        legs: Their closed-form data.
        carrier: The carrier frame (base frame) for the given serial joints.
        origin: ``a_1`` in the carrier frame.
        basis: ``(3, 3)`` rows ``e1, e2, n`` (plane axes and normal, carrier frame).
        alpha: ``(3, 2)`` base joints in plane coordinates.
        beta: ``(3, 2)`` platform joints relative to ``b_1``, plane coordinates, at the
            reference pose.
        h2: ``(3,)`` squared offsets of ``b_i − a_i`` along the normal.
        reference: The reference platform pose in the carrier frame.
        b1: ``b_1`` at the reference pose, carrier frame.
    """

    arcs: tuple[int, int, int]
    legs: tuple[PrismaticLeg, PrismaticLeg, PrismaticLeg]
    carrier: Array
    origin: Array
    basis: Array
    alpha: Array
    beta: Array
    h2: Array
    reference: Array
    b1: Array

    def poses(self, rho2: Array) -> tuple[Array, list[Array]]:
        """The sextic's coefficients (low degree first) and the platform poses (base
        frame) of its real roots, for squared centre distances ``rho2``."""
        six, rel = _poses(self, rho2)
        return six, [np.asarray(self.carrier @ Y, dtype=np.float64) for Y in rel]

    def relative(self, rho2: Array) -> list[Array]:
        """The platform poses of the real roots in the carrier frame (its legs' frame
        before the sum), for squared centre distances ``rho2``."""
        return _poses(self, rho2)[1]

    def distances2(self, q: Array) -> Array:
        """The squared centre distances ``(3,)`` the actuated lengths of ``q`` give."""
        return np.array([leg.distance2(float(q[leg.joint])) for leg in self.legs])


def _lin(a: float, b: float, d: float) -> Array:
    """``a + b cos φ + d sin φ`` times ``1 + τ²``, as a polynomial in ``τ``."""
    return np.array([a + b, 2 * d, a - b])


def sextic(alpha: Array, beta: Array, k: Array) -> tuple[Array, Array, Array, Array]:
    """Gosselin's polynomial of a planar 3-RPR.

    Args:
        alpha: ``(3, 2)`` base joints, ``alpha[0] = 0``.
        beta: ``(3, 2)`` platform joints at ``φ = 0`` relative to the first, ``beta[0] = 0``.
        k: ``(3,)`` ``ρ_i² − h_i²``.

    Returns:
        The sextic's coefficients (low degree first), and ``N_x``, ``N_y``, ``D`` (each
        times ``(1 + τ²)²``) with ``t = N / D``.
    """
    rows, rhs = [], []
    for i in (1, 2):
        (bx, by), (ax, ay) = beta[i], alpha[i]
        rows.append((2 * _lin(-ax, bx, -by), 2 * _lin(-ay, by, bx)))
        uu = _lin(bx * bx + by * by + ax * ax + ay * ay, -2 * (ax * bx + ay * by),
                  -2 * (ay * bx - ax * by))
        rhs.append(_lin(float(k[i] - k[0]), 0.0, 0.0) - uu)
    (m00, m01), (m10, m11) = rows
    D = P.polysub(P.polymul(m00, m11), P.polymul(m01, m10))
    Nx = P.polysub(P.polymul(m11, rhs[0]), P.polymul(m01, rhs[1]))
    Ny = P.polysub(P.polymul(m00, rhs[1]), P.polymul(m10, rhs[0]))
    octic = P.polysub(P.polyadd(P.polymul(Nx, Nx), P.polymul(Ny, Ny)),
                      float(k[0]) * P.polymul(D, D))
    six, _ = P.polydiv(octic, np.array([1.0, 0.0, 1.0]))
    return (np.asarray(six, dtype=np.float64), np.asarray(Nx, dtype=np.float64),
            np.asarray(Ny, dtype=np.float64), np.asarray(D, dtype=np.float64))


def _poses(s: PlanarRPR, rho2: Array) -> tuple[Array, list[Array]]:
    k = rho2 - s.h2
    six, Nx, Ny, D = sextic(s.alpha, s.beta, k)
    top = float(np.max(np.abs(six)))
    roots = np.roots(six[::-1]) if top > 0 else np.array([])
    phis = [2 * math.atan(float(r.real)) for r in roots
            if abs(r.imag) <= 1e-7 * (1 + abs(r))]
    if abs(six[-1]) <= 1e-12 * top:
        phis.append(math.pi)  # τ = ∞: the degree dropped
    out = []
    for phi in phis:
        tau = math.tan(phi / 2) if abs(phi) < math.pi - 1e-12 else None
        if tau is None:  # the limits of N/D as τ → ∞: their leading coefficients
            d, nx, ny = D[-1], Nx[-1], Ny[-1]
        else:
            d, nx, ny = (float(P.polyval(tau, c)) for c in (D, Nx, Ny))
        if abs(d) < 1e-12 * max(1.0, float(np.max(np.abs(D)))):
            continue  # the legs' equations are dependent there: left to the polish
        t = np.array([nx / d, ny / d])
        out.append(_pose(s, phi, t))
    return six, out


def _pose(s: PlanarRPR, phi: float, t: Array) -> Array:
    """The platform pose (carrier frame) turned by ``phi`` about the normal with ``b_1``
    at ``t`` (plane coordinates), from the reference pose."""
    e1, e2, n = s.basis
    c, sn = math.cos(phi), math.sin(phi)
    R2 = np.outer(e1, e1) * c + np.outer(e2, e1) * sn - np.outer(e1, e2) * sn \
        + np.outer(e2, e2) * c + np.outer(n, n)
    target = s.origin + t[0] * e1 + t[1] * e2 + n * float(n @ (s.b1 - s.origin))
    M = np.eye(4)
    M[:3, :3] = R2
    M[:3, 3] = target - R2 @ s.b1
    return np.asarray(M @ s.reference, dtype=np.float64)


def planar_rpr(model: ClosedChainModel, closed: tuple[PrismaticLeg | None, ...],
               reference: Assembly, q: Array, platform: int | None = None
               ) -> PlanarRPR | None:
    """The plane data of a planar 3-RPR (the carrier placed by the serial joints of
    ``q`` and the reference's platforms), or ``None`` when the mechanism is not one;
    ``platform``: the closed sum of that platform only (a stage of stacked sums; by
    default the mechanism must have one platform)."""
    if platform is None:
        if model.n_platforms != 1:
            return None
        platform = 0
    index = model.arcs_of(platform)
    arcs = [model.arcs[a] for a in index]
    mine = [closed[a] for a in index]
    if len(arcs) != 3 or any(c is None for c in mine):
        return None
    if any(not a.simple or a.local.joint_kinds != ("R", "D", "R") for a in arcs):
        return None
    if len({a.root for a in arcs}) != 1:
        return None
    legs = tuple(c for c in mine if c is not None)
    d_joints = {leg.joint for leg in legs}
    joints = {j for a in arcs for j in a.local_joints}
    actuated = {j for j in model.actuated_joints if j in joints}
    if actuated != d_joints or \
            space_of(model, reference.q, reference.X, joints)[0] != "planar":
        return None
    a0 = index[0]
    C_ref = model.carrier(reference.q, reference.X, a0)
    Y = np.linalg.inv(C_ref) @ reference.X[platform]
    z, _ = arcs[0].local.axis_lines(reference.q[list(arcs[0].local_joints)])
    n = z[0] / np.linalg.norm(z[0])
    e1 = np.cross(n, [1.0, 0.0, 0.0] if abs(n[0]) < 0.9 else [0.0, 1.0, 0.0])
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(n, e1)
    basis = np.array([e1, e2, n])
    a = np.array([leg.a for leg in legs])
    b = np.array([(Y @ arc.anchor_matrix @ np.append(leg.b, 1.0))[:3]
                  for arc, leg in zip(arcs, legs, strict=True)])
    origin = a[0]
    alpha = (a - origin) @ basis[:2].T
    beta = (b - b[0]) @ basis[:2].T
    h2 = ((b - a) @ n) ** 2
    return PlanarRPR((index[0], index[1], index[2]), (legs[0], legs[1], legs[2]),
                     model.carrier(q, model.follow(q, reference.q, reference.X), a0), origin,
                     basis, alpha, beta, h2, Y, b[0])
