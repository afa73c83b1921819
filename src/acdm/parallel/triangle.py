"""Every assembly mode of a planar loop with three passive revolute joints, by a
circle–circle intersection (e.g. the five-bar).

The mechanism: one platform on two legs from the base, all joint axes parallel (a
planar loop), exactly three passive joints, all R: two on one leg (``A`` then ``C``,
the leg's last two joints) and one on the other (``B``, its last joint). With the
actuated joints given, ``A`` and ``B`` sit where the joints before them put them, and
``C`` is at a fixed distance from each: from ``A`` along the rigid link between them,
from ``B`` across the rigid platform. So ``C`` is on two circles in the plane, which
meet in at most two points (Cramer's rule on the difference of the two circle
equations): every assembly mode. For each point the passive angles follow by turning
``A`` until ``C`` is there, ``B`` until the platform carries ``C`` there, and ``C``
until the first leg's end meets the platform; the loop-closure Newton then polishes
the configuration (it only confirms it).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from acdm.parallel.fk import Assembly
from acdm.parallel.geometry import log_so3
from acdm.parallel.mobility import space_of
from acdm.parallel.model import BASE, ClosedChainModel

__all__ = ["Triangle", "circle_points", "starts", "triangle"]

Array = NDArray[np.float64]


@dataclass(frozen=True)
class Triangle:
    """The data of a planar loop with three passive R joints (module docstring).

    Attributes:
        two: The arc with two passive joints (``A``, ``C``).
        one: The arc with one (``B``).
        a, c, b: Their indices into ``q``.
        d_ac: Distance of the axes of ``A`` and ``C`` (length unit).
        d_bc: Distance of the axes of ``B`` and ``C``.
        c_platform: ``C``'s axis point in the platform frame (homogeneous ``(4,)``).
        normal: The plane's normal (base frame).
    """

    two: int
    one: int
    a: int
    c: int
    b: int
    d_ac: float
    d_bc: float
    c_platform: Array
    normal: Array


def _point(model: ClosedChainModel, q: Array, arc: int, joint: int) -> tuple[Array, Array]:
    """Axis direction and point (base frame) of ``joint`` on ``arc`` at ``q``."""
    a = model.arcs[arc]
    z, o = a.compiled.axis_lines(q[list(a.joints)])
    k = a.joints.index(joint)
    return z[k], o[k]


def triangle(model: ClosedChainModel, reference: Assembly) -> Triangle | None:
    """The triangle data of the mechanism, or ``None`` when it is not such a loop."""
    if model.n_platforms != 1 or len(model.arcs) != 2:
        return None
    if any(a.root != BASE for a in model.arcs):
        return None
    passive = [j for j in model.passive_joints if model.loop[j]]
    if len(passive) != 3 or any(model.joint_kinds[j] != "R" for j in passive):
        return None
    if set(passive) != set(model.passive_joints):
        return None
    if space_of(model, reference.q, reference.X)[0] != "planar":
        return None
    mine = [[j for j in arc.joints if j in passive] for arc in model.arcs]
    if sorted(len(m) for m in mine) != [1, 2]:
        return None
    two = 0 if len(mine[0]) == 2 else 1
    one = 1 - two
    a, c = mine[two]
    b = mine[one][0]
    if model.arcs[two].joints[-2:] != (a, c) or model.arcs[one].joints[-1] != b:
        return None  # the passive joints must end their legs (rigid links after them)
    q = reference.q
    _, pa = _point(model, q, two, a)
    zc, pc = _point(model, q, two, c)
    _, pb = _point(model, q, one, b)
    n = zc / np.linalg.norm(zc)
    inv = np.linalg.inv(reference.X[0])
    c_platform = inv @ np.append(pc, 1.0)
    flat = np.eye(3) - np.outer(n, n)  # distances in the plane
    return Triangle(two, one, a, c, b, float(np.linalg.norm(flat @ (pc - pa))),
                    float(np.linalg.norm(flat @ (pc - pb))), c_platform, n)


def circle_points(A: Array, B: Array, ra: float, rb: float, n: Array) -> list[Array]:
    """The points of the plane (normal ``n``, through ``A``) at distance ``ra`` from
    ``A`` and ``rb`` from ``B`` (``B`` projected into the plane): none, one or two.

    >>> [p.round(9).tolist() for p in circle_points(np.zeros(3), np.array([2.0, 0, 0]),
    ...     math.sqrt(2), math.sqrt(2), np.array([0, 0, 1.0]))]
    [[1.0, 1.0, 0.0], [1.0, -1.0, 0.0]]
    """
    Bp = B - n * float(n @ (B - A))
    u = Bp - A
    d = float(np.linalg.norm(u))
    if d == 0.0:
        return []
    u = u / d
    x = (d * d + ra * ra - rb * rb) / (2 * d)  # along A → B
    h2 = ra * ra - x * x
    tol = 1e-12 * max(ra, rb, d) ** 2
    if h2 < -tol:
        return []
    v = np.cross(n, u)
    if h2 <= tol:
        return [A + x * u]
    h = math.sqrt(h2)
    return [A + x * u + h * v, A + x * u - h * v]


def _turn(z: Array, u: Array, v: Array) -> float:
    """The angle about ``z`` that turns direction ``u`` onto ``v`` (their parts ⊥ ``z``)."""
    u = u - z * float(z @ u)
    v = v - z * float(z @ v)
    return math.atan2(float(z @ np.cross(u, v)), float(u @ v))


def starts(model: ClosedChainModel, t: Triangle, reference: Assembly, q_given: Array
           ) -> list[tuple[Array, Array]]:
    """A configuration ``(q, X)`` for each circle–circle point (module docstring)."""
    q0 = reference.q.copy()
    act = list(model.actuated_joints)
    q0[act] = q_given[act]
    _, A = _point(model, q0, t.two, t.a)
    _, B = _point(model, q0, t.one, t.b)
    out = []
    inv_one = np.linalg.inv(model.arcs[t.one].anchor_matrix)
    for P in circle_points(A, B, t.d_ac, t.d_bc, t.normal):
        q = q0.copy()
        za, _ = _point(model, q, t.two, t.a)
        _, C = _point(model, q, t.two, t.c)
        q[t.a] += _turn(za, C - A, P - A)
        zb, _ = _point(model, q, t.one, t.b)
        X = model.arc_end(q, model.platform_poses(q), t.one) @ inv_one
        q[t.b] += _turn(zb, (X @ t.c_platform)[:3] - B, P - B)
        X = model.arc_end(q, model.platform_poses(q), t.one) @ inv_one
        zc, _ = _point(model, q, t.two, t.c)
        E = model.arc_end(q, X[None], t.two)
        G = X @ model.arcs[t.two].anchor_matrix
        q[t.c] -= float(zc @ log_so3(E[:3, :3] @ G[:3, :3].T))
        out.append((q, X[None]))
    return out
