"""coal geometries of acdm's shapes, and the shapes' bounding boxes.

coal (the maintained successor of FCL that pinocchio uses) is the collision engine of
record: a box is ``coal.Box`` (full sizes), a cylinder ``coal.Cylinder`` (radius,
length; along z, centred), a sphere ``coal.Sphere``, a mesh a ``coal.BVHModelOBBRSS``
of its triangles (what pinocchio builds from an exported URDF's mesh). Sizes are in
metres (as in the exported URDF), so coal's absolute tolerances mean the same here as
there.

>>> from acdm.catalog.parts import Shape, translation
>>> box = Shape("box", (100.0, 200.0, 300.0), translation(0, 0, 0))
>>> coal_geometry(box, 0.001).halfSide.tolist()
[0.05, 0.1, 0.15]
>>> bounding_box(box)
((0.0, 0.0, 0.0), (50.0, 100.0, 150.0))
"""

from __future__ import annotations

from typing import Any

import numpy as np

from acdm.catalog.meshes import read_mesh
from acdm.catalog.parts import Shape

__all__ = ["CONTACT_TOLERANCE_M", "bounding_box", "coal_geometry", "coal_request"]

#: Primitives that touch, or overlap by at most this (m), are not in collision: modules
#: stacked face to face (a box layout does that) touch everywhere. A pair with a mesh
#: collides when it touches (coal takes no negative margin on a mesh; see
#: :func:`coal_request`).
CONTACT_TOLERANCE_M = 1e-6


def coal_request(mesh: bool) -> Any:
    """coal's collision request for a pair (``mesh``: one of the two is a mesh).

    - Two primitives: no contacts, security margin ``-CONTACT_TOLERANCE_M`` (touching or
      overlapping by at most 1 µm is no collision).
    - A pair with a mesh: **with** contact computation and margin 0 (coal refuses a
      negative margin on a mesh). coal 3.0.3 without contacts misses shape–triangle
      penetrations (a cylinder 1 µm into a face of the IMPROV L2 mesh: 165 of 1,000
      random poses missed, 23 of 150 in the test); with contacts it finds them all
      (``tests/collision/test_meshes.py``). Such a pair collides when the shapes touch or
      overlap; coal's GJK tolerance can also count a gap of about 1 µm as touching.
    """
    import coal

    if mesh:
        return coal.CollisionRequest(coal.CollisionRequestFlag.CONTACT, 1)
    request = coal.CollisionRequest(coal.CollisionRequestFlag.NO_REQUEST, 1)
    request.security_margin = -CONTACT_TOLERANCE_M
    return request


def coal_geometry(shape: Shape, metres: float) -> Any:
    """The coal geometry of ``shape`` (sizes in a unit of ``metres`` m), in metres."""
    import coal

    d = shape.dims
    if shape.kind == "box":
        return coal.Box(d[0] * metres, d[1] * metres, d[2] * metres)
    if shape.kind == "cylinder":
        return coal.Cylinder(d[0] * metres, d[1] * metres)
    if shape.kind == "sphere":
        return coal.Sphere(d[0] * metres)
    assert shape.mesh is not None
    mesh = read_mesh(shape.mesh)
    vertices = mesh.vertices * (np.array(d) * metres)
    model = coal.BVHModelOBBRSS()
    model.beginModel(mesh.faces.shape[0], vertices.shape[0])
    model.addVertices(np.ascontiguousarray(vertices))
    model.addTriangles(np.ascontiguousarray(mesh.faces))
    model.endModel()
    return model


def bounding_box(shape: Shape) -> tuple[tuple[float, float, float], tuple[float, float, float]]:
    """Centre and half sizes of the box around ``shape`` in its own frame (its length
    unit): exact for a box, the enclosing box of a cylinder or sphere, a mesh's
    axis-aligned bounds."""
    d = shape.dims
    if shape.kind == "box":
        return (0.0, 0.0, 0.0), (d[0] / 2, d[1] / 2, d[2] / 2)
    if shape.kind == "cylinder":
        return (0.0, 0.0, 0.0), (d[0], d[0], d[1] / 2)
    if shape.kind == "sphere":
        return (0.0, 0.0, 0.0), (d[0], d[0], d[0])
    assert shape.mesh is not None
    v = read_mesh(shape.mesh).vertices * np.array(d)
    lo, hi = v.min(axis=0), v.max(axis=0)
    c, e = (lo + hi) / 2, (hi - lo) / 2
    return ((float(c[0]), float(c[1]), float(c[2])), (float(e[0]), float(e[1]), float(e[2])))
