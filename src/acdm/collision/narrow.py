"""coal's answer for the pairs the compiled broad phase leaves open (step 2 of
:mod:`acdm.collision.model`).

One :class:`CoalPairs` per collision model holds the coal geometries of its shapes (in
metres), one request per checked pair (:func:`acdm.collision.geometry.coal_request`: with
contacts when a mesh is in the pair), one ``ComputeCollision`` functor per pair (no warm
start) and one reusable ``Transform3s`` per shape. The poses come in as the broad phase
computes them: the top three rows of each shape's pose, robot length unit, base frame;
they are turned into metres here. Built on the first pair coal has to decide, so that
robots whose broad phase settles everything never import coal.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from acdm.catalog.parts import Shape
from acdm.collision.geometry import coal_geometry, coal_request

__all__ = ["CoalPairs", "Contact"]

Array = NDArray[np.float64]


@dataclass(frozen=True)
class Contact:
    """One checked pair at one configuration.

    Attributes:
        a: First shape (``R2:head``, a CoBRA body ``N4:22_body_2``).
        b: Second shape, or an obstacle (``obstacle:table``).
        colliding: Whether coal finds them in collision (two primitives overlapping by
            more than :data:`~acdm.collision.geometry.CONTACT_TOLERANCE_M`; a pair with a
            mesh touching).
        distance: Their distance (robot length unit; coal's signed distance, negative
            when they penetrate).
    """

    a: str
    b: str
    colliding: bool
    distance: float


class CoalPairs:
    """The coal side of a collision model: geometries, requests and functors.

    Args:
        shapes: Every shape, robot shapes first, then obstacles (robot length unit).
        pairs: ``(P, 2)`` the checked pairs (indices into ``shapes``).
        metres: Metres per robot length unit.
    """

    def __init__(self, shapes: Sequence[Shape], pairs: NDArray[np.int64], metres: float
                 ) -> None:
        import coal

        self.metres = metres
        self.geometries: list[Any] = [coal_geometry(s, metres) for s in shapes]
        meshes = [s.kind == "mesh" for s in shapes]
        primitives, with_mesh = coal_request(False), coal_request(True)
        self.pa: list[int] = pairs[:, 0].tolist()
        self.pb: list[int] = pairs[:, 1].tolist()
        self.requests = [with_mesh if meshes[i] or meshes[j] else primitives
                         for i, j in zip(self.pa, self.pb, strict=True)]
        self.result = coal.CollisionResult()
        self.collide = [coal.ComputeCollision(self.geometries[i], self.geometries[j])
                        for i, j in zip(self.pa, self.pb, strict=True)]
        self.tf = [coal.Transform3s() for _ in self.geometries]

    def first_hit(self, W: Array, todo: Sequence[int]) -> bool:
        """Whether any of the pairs ``todo`` collides at one configuration (stops at the
        first that does).

        Args:
            W: ``(S, 12)`` the shapes' poses (top three rows, robot length unit).
            todo: Indices of the pairs to ask coal about.
        """
        requests, result, tf, collide = self.requests, self.result, self.tf, self.collide
        pa, pb, metres = self.pa, self.pb, self.metres
        for k in todo:
            i, j = pa[k], pb[k]
            ti, tj = tf[i], tf[j]
            Wi, Wj = W[i].reshape(3, 4), W[j].reshape(3, 4)
            ti.setRotation(np.asfortranarray(Wi[:, :3]))
            ti.setTranslation(Wi[:, 3] * metres)
            tj.setRotation(np.asfortranarray(Wj[:, :3]))
            tj.setTranslation(Wj[:, 3] * metres)
            result.clear()
            if collide[k](ti, tj, requests[k], result):
                return True
        return False

    def decide(self, W: Array, rows: Sequence[int], position: Sequence[int],
               pairs: Sequence[int], hit: NDArray[np.bool_], first: bool) -> None:
        """Mark in ``hit`` the listed (row, pair) entries that collide.

        Args:
            W: ``(R, S, 3, 4)`` the shapes' poses at the ``R`` distinct rows asked about
                (robot length unit).
            rows: Each entry's row of ``hit`` (row-major order: a row's pairs together).
            position: Each entry's row of ``W``.
            pairs: Each entry's pair.
            hit: ``(N, P)``, written in place.
            first: Skip a row's remaining pairs after its first collision.
        """
        # Rotations stored transposed, so that each [r, s].T is a Fortran-ordered 3×3:
        # the layout coal's bindings take without a copy (a few tenths of a µs a call).
        Rt = np.ascontiguousarray(W[..., :3].transpose(0, 1, 3, 2))
        t = np.ascontiguousarray(W[..., 3] * self.metres)
        requests, result, tf = self.requests, self.result, self.tf
        collide, pa, pb = self.collide, self.pa, self.pb
        done = -1
        for row, r, k in zip(rows, position, pairs, strict=True):
            if row == done:
                continue
            i, j = pa[k], pb[k]
            ti, tj = tf[i], tf[j]
            ti.setRotation(Rt[r, i].T)
            ti.setTranslation(t[r, i])
            tj.setRotation(Rt[r, j].T)
            tj.setTranslation(t[r, j])
            result.clear()
            if collide[k](ti, tj, requests[k], result):
                hit[row, k] = True
                if first:
                    done = row

    def _set(self, k: int, W: Array) -> Any:
        T = self.tf[k]
        T.setRotation(np.asfortranarray(W[:, :3]))
        T.setTranslation(W[:, 3] * self.metres)
        return T

    def contacts(self, W: Array, names: Sequence[str]) -> tuple[Contact, ...]:
        """Every pair at one configuration, closest first, with coal's collision answer
        and distance.

        Args:
            W: ``(S, 3, 4)`` the shapes' poses (robot length unit).
            names: The shapes' names.
        """
        import coal

        request = coal.DistanceRequest()
        out = []
        for k, (i, j) in enumerate(zip(self.pa, self.pb, strict=True)):
            ta, tb = self._set(i, W[i]), self._set(j, W[j])
            colliding = bool(self.collide[k](ta, tb, self.requests[k], coal.CollisionResult()))
            dist = coal.DistanceResult()
            coal.distance(self.geometries[i], ta, self.geometries[j], tb, request, dist)
            out.append(Contact(names[i], names[j], colliding,
                               float(dist.min_distance) / self.metres))
        return tuple(sorted(out, key=lambda c: (not c.colliding, c.distance)))
