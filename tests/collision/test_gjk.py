"""The compiled GJK (acdm.collision.gjk) against coal: its distance bounds are lower
bounds, close to coal's distance; it says "overlap" only where coal finds a
penetration; shapes it calls apart coal finds apart."""

from __future__ import annotations

import coal
import numpy as np
import pytest

from acdm.catalog.parts import Shape, translation
from acdm.collision.geometry import coal_geometry
from acdm.collision.gjk import distance_bound, shapes_apart, shapes_overlap
from acdm.collision.parts import convex_parts
from tests.sets import IMPROV_DIR

from .test_meshes import rotation

L2 = str(IMPROV_DIR / "STLfiles" / "convexDecompose" / "L2.stl.wrl")


def random_shape(rng: np.random.Generator, kind: str) -> Shape:
    dims = {"box": tuple(rng.uniform(10, 120, 3)), "sphere": (rng.uniform(5, 60),),
            "cylinder": (rng.uniform(5, 60), rng.uniform(10, 150)),
            "mesh": (1000.0, 1000.0, 1000.0)}[kind]
    return Shape(kind, dims, translation(0, 0, 0), mesh=L2 if kind == "mesh" else None)  # type: ignore[arg-type]


def world(rng: np.random.Generator, spread: float) -> np.ndarray:
    T = np.zeros((3, 4))
    T[:, :3], T[:, 3] = rotation(rng), rng.uniform(-spread, spread, 3)
    return T


@pytest.mark.parametrize("kinds", [("box", "cylinder"), ("cylinder", "cylinder"),
                                   ("sphere", "cylinder"), ("box", "box"),
                                   ("mesh", "cylinder"), ("mesh", "sphere"), ("mesh", "box"),
                                   ("mesh", "mesh")])
def test_bounds_and_decisions_agree_with_coal(kinds: tuple[str, str]) -> None:
    rng = np.random.default_rng(sum(map(ord, "".join(kinds))))
    work, keep = np.empty((8, 3)), np.empty(4, dtype=np.int64)
    margin = 0.01  # mm
    seen = {"apart": 0, "overlap": 0, "near": 0}
    for _ in range(150):
        shapes = [random_shape(rng, k) for k in kinds]
        parts = convex_parts(shapes)
        vint = parts.vint()
        W = np.ascontiguousarray(np.stack([world(rng, 0), world(rng, 90)]).reshape(2, 12))
        geoms = [coal_geometry(s, 1e-3) for s in shapes]
        tf = [coal.Transform3s(W[k].reshape(3, 4)[:, :3].copy(),
                               W[k].reshape(3, 4)[:, 3] * 1e-3) for k in (0, 1)]
        d = coal.distance(geoms[0], tf[0], geoms[1], tf[1], coal.DistanceRequest(),
                          coal.DistanceResult()) * 1e3  # mm
        request = coal.CollisionRequest(coal.CollisionRequestFlag.CONTACT, 1)
        hit = coal.collide(geoms[0], tf[0], geoms[1], tf[1], request, coal.CollisionResult())
        lower = distance_bound(W, 0, 1, parts.start, parts.kind, parts.dims, parts.box, vint,
                               parts.verts, 1e-6, work, keep)
        apart = shapes_apart(W, 0, 1, parts.start, parts.kind, parts.dims, parts.box, vint,
                             parts.verts, margin, work, keep)
        overlap = shapes_overlap(W, 0, 1, parts.start, parts.kind, parts.dims, vint,
                                 parts.verts, margin, work, keep)
        mesh = "mesh" in kinds
        if d > 0:  # a lower bound (a mesh's hulls hold its triangles: lower still)
            assert lower <= d * (1 + 1e-6) + 1e-6  # (coal's own GJK tolerance)
            if not mesh:
                assert lower >= d - 1e-3
        if apart:
            seen["apart"] += 1
            assert not hit and d > margin and lower > margin
        if overlap:
            seen["overlap"] += 1
            assert not mesh and hit and d < -margin
        if not apart and not overlap:
            seen["near"] += 1
    assert seen["apart"] > 20 and (seen["overlap"] > 5 or "mesh" in kinds)
