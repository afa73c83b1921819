"""The faces of a scene's shapes, as the matplotlib pictures draw them (the web page
draws the shapes themselves).

Boxes have their six faces, cylinders 16 sides and two caps, spheres 6 × 12 quads,
meshes their triangles simplified to at most :data:`~acdm.scene.model.MESH_FACES`
(:func:`acdm.catalog.meshes.display_mesh`, the same simplification the web page draws).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from acdm.catalog.boxes import box_corners, box_faces
from acdm.catalog.meshes import display_mesh
from acdm.catalog.parts import Shape
from acdm.scene.model import MESH_FACES, RAIL_COLOUR, RGB, RobotScene

__all__ = ["scene_faces", "shape_faces"]

Array = NDArray[np.float64]


def shape_faces(shape: Shape, T: Array) -> list[Array]:
    """The faces (each ``(k, 3)``, in the frame ``T`` is given in) of a shape posed at
    ``T``: a box's six, a cylinder's sides and caps, a sphere's quads, a mesh's
    triangles (simplified to at most :data:`MESH_FACES`,
    :func:`acdm.catalog.meshes.display_mesh`)."""
    d = shape.dims
    if shape.kind == "box":
        return box_faces(box_corners((d[0], d[1], d[2]), T, (0.0, 0.0, 0.0)))
    if shape.kind == "cylinder":
        a = np.linspace(0.0, 2 * np.pi, 17)
        ring = np.stack([d[0] * np.cos(a), d[0] * np.sin(a), np.zeros_like(a)], axis=1)
        lift = np.array([0.0, 0.0, d[1] / 2])
        bottom, top = ring - lift, ring + lift
        local = [np.array([bottom[i], bottom[i + 1], top[i + 1], top[i]]) for i in range(16)]
        local += [bottom[:-1], top[:-1]]
    elif shape.kind == "sphere":
        lat, lon = np.linspace(0, np.pi, 7), np.linspace(0, 2 * np.pi, 13)
        p = d[0] * np.stack([np.sin(lat)[:, None] * np.cos(lon), np.sin(lat)[:, None]
                             * np.sin(lon), np.cos(lat)[:, None] * np.ones_like(lon)], axis=-1)
        local = [np.array([p[i, j], p[i, j + 1], p[i + 1, j + 1], p[i + 1, j]])
                 for i in range(6) for j in range(12)]
    else:
        assert shape.mesh is not None
        mesh = display_mesh(shape.mesh, MESH_FACES)
        tris = mesh.vertices[mesh.faces] * np.array(d)
        return list(tris @ T[:3, :3].T + T[:3, 3])
    return [face @ T[:3, :3].T + T[:3, 3] for face in local]


def scene_faces(scene: RobotScene) -> list[tuple[Array, RGB]]:
    """The faces of a scene's shapes at their poses, each with its shape's colour, then
    those of its extra boxes (a linear axis's rail, :attr:`RobotScene.rails`)."""
    out = [(face, s.colour) for s in scene.shapes for face in shape_faces(s.placed.shape, s.pose)]
    for size, pose in scene.rails:
        out += [(face, RAIL_COLOUR) for face in box_faces(box_corners(size, pose, (0.0, 0.0, 0.0)))]
    return out
