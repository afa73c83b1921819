"""The convex parts of collision shapes, as the arrays :mod:`acdm.collision.gjk` takes.

A box, sphere or cylinder is one part; a mesh is split into its connected pieces
(triangles sharing vertices), and each piece becomes the convex hull of its vertices
(scipy's Qhull; a flat piece keeps all its vertices). A hull contains its piece's
triangles, so a distance bound of the hulls bounds the triangles' distance too (what
coal checks), and the hulls are a mesh's solid for the path check.

>>> from acdm.catalog.parts import Shape, translation
>>> p = convex_parts([Shape("cylinder", (10.0, 40.0), translation(0, 0, 0))])
>>> p.kind.tolist(), p.dims.tolist(), p.box.tolist()
([2], [[10.0, 20.0, 0.0]], [[0.0, 0.0, 0.0, 10.0, 10.0, 20.0]])
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from acdm.catalog.meshes import read_mesh
from acdm.catalog.parts import Shape
from acdm.collision.part_kinds import PART_BOX, PART_CYLINDER, PART_HULL, PART_SPHERE

__all__ = ["ConvexParts", "convex_parts"]

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]


@dataclass(frozen=True)
class ConvexParts:
    """The parts of ``S`` shapes (each in its shape's frame, the shapes' length unit).

    Attributes:
        start: ``(S + 1,)``: shape ``k``'s parts are ``start[k]:start[k + 1]``.
        kind: ``(P,)``: ``PART_BOX``, ``PART_SPHERE``, ``PART_CYLINDER`` or ``PART_HULL``.
        dims: ``(P, 3)``: half sizes of a box; ``(r, 0, 0)`` of a sphere; ``(r, half
            length, 0)`` of a cylinder (along z); zeros for a hull.
        box: ``(P, 6)``: a bounding box of each part, its axes the shape's (centre,
            half sizes).
        vstart: ``(P + 1,)``: a hull's vertices are ``verts[vstart[p]:vstart[p + 1]]``.
        verts: ``(V, 3)``: the hulls' vertices.
        nstart: ``(V + 1,)``: vertex ``u``'s neighbours on its hull's edges are
            ``nbrs[nstart[u]:nstart[u + 1]]`` (indices into ``verts``; every other
            vertex of a flat piece).
        nbrs: The neighbours.
        seeds: ``(P, 6)``: each hull's vertices farthest along +x, −x, +y, −y, +z, −z of
            its shape's frame (where support searches start; 0 for primitives).
    """

    start: IntArray
    kind: IntArray
    dims: Array
    box: Array
    vstart: IntArray
    verts: Array
    nstart: IntArray
    nbrs: IntArray
    seeds: IntArray

    def vint(self) -> IntArray:
        """``vstart``, ``seeds``, then ``nstart`` and ``nbrs`` with ``nstart`` as offsets
        into this one vector (what :func:`acdm.collision.gjk.gjk` takes)."""
        head = self.vstart.shape[0] + self.seeds.size + self.nstart.shape[0]
        return np.ascontiguousarray(np.concatenate(
            [self.vstart, self.seeds.reshape(-1), self.nstart + head, self.nbrs]
        ).astype(np.int64))


def _pieces(vertices: Array, faces: NDArray[np.int64]) -> list[Array]:
    """The vertices of each connected piece of a triangle mesh (with scipy)."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    n = vertices.shape[0]
    a = np.concatenate([faces[:, 0], faces[:, 1], faces[:, 2]])
    b = np.concatenate([faces[:, 1], faces[:, 2], faces[:, 0]])
    graph = coo_matrix((np.ones(a.size), (a, b)), shape=(n, n))
    count, label = connected_components(graph, directed=False)
    used = np.zeros(n, dtype=bool)
    used[faces.ravel()] = True
    return [vertices[(label == k) & used] for k in range(count) if ((label == k) & used).any()]


def _hull(points: Array) -> tuple[Array, list[set[int]]]:
    """The vertices of the convex hull of ``points`` and each one's neighbours on the
    hull's (triangulated) edges; a flat piece keeps all its points, each the neighbour
    of every other."""
    from scipy.spatial import ConvexHull, QhullError

    try:
        hull = ConvexHull(points)
    except (QhullError, ValueError):
        n = points.shape[0]
        return np.ascontiguousarray(points), [set(range(n)) - {i} for i in range(n)]
    index = {int(v): i for i, v in enumerate(hull.vertices)}
    near: list[set[int]] = [set() for _ in hull.vertices]
    for tri in hull.simplices:
        for u in tri:
            for w in tri:
                if u != w:
                    near[index[int(u)]].add(index[int(w)])
    return np.ascontiguousarray(points[hull.vertices]), near


def convex_parts(shapes: Sequence[Shape]) -> ConvexParts:
    """The convex parts of ``shapes`` (sizes in their length unit)."""
    start, kind, vstart = [0], [], [0]
    dims: list[tuple[float, ...]] = []
    box: list[tuple[float, ...]] = []
    verts: list[Array] = []
    nstart: list[int] = [0]
    nbrs: list[int] = []
    seeds: list[list[int]] = []
    for shape in shapes:
        d = shape.dims
        if shape.kind == "box":
            half = (d[0] / 2, d[1] / 2, d[2] / 2)
            kind.append(PART_BOX)
            dims.append(half)
            box.append((0.0, 0.0, 0.0, *half))
            vstart.append(vstart[-1])
            seeds.append([0] * 6)
        elif shape.kind == "sphere":
            kind.append(PART_SPHERE)
            dims.append((d[0], 0.0, 0.0))
            box.append((0.0, 0.0, 0.0, d[0], d[0], d[0]))
            vstart.append(vstart[-1])
            seeds.append([0] * 6)
        elif shape.kind == "cylinder":
            kind.append(PART_CYLINDER)
            dims.append((d[0], d[1] / 2, 0.0))
            box.append((0.0, 0.0, 0.0, d[0], d[0], d[1] / 2))
            vstart.append(vstart[-1])
            seeds.append([0] * 6)
        else:
            assert shape.mesh is not None
            mesh = read_mesh(shape.mesh)
            for piece in _pieces(mesh.vertices * np.array(d), mesh.faces):
                hull, near = _hull(piece)
                for around in near:
                    nbrs.extend(vstart[-1] + w for w in sorted(around))
                    nstart.append(len(nbrs))
                lo, hi = hull.min(axis=0), hull.max(axis=0)
                kind.append(PART_HULL)
                dims.append((0.0, 0.0, 0.0))
                box.append((*map(float, (lo + hi) / 2), *map(float, (hi - lo) / 2)))
                verts.append(hull)
                seeds.append([vstart[-1] + int(f(hull[:, axis])) for axis in range(3)
                              for f in (np.argmax, np.argmin)])
                vstart.append(vstart[-1] + hull.shape[0])
        start.append(len(kind))
    return ConvexParts(
        np.array(start, dtype=np.int64), np.array(kind, dtype=np.int64),
        np.array(dims, dtype=np.float64).reshape(-1, 3),
        np.array(box, dtype=np.float64).reshape(-1, 6),
        np.array(vstart, dtype=np.int64),
        np.ascontiguousarray(np.concatenate(verts) if verts else np.zeros((0, 3))),
        np.array(nstart, dtype=np.int64), np.array(nbrs, dtype=np.int64),
        np.array(seeds, dtype=np.int64).reshape(-1, 6))
