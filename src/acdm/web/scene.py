"""The 3D scene of a serial robot or tree for the page: geometry once, poses per update.

:func:`geometry_data` gives the robot's visual shapes once (kind, sizes, colour, mesh
id, the label in the user's words); :func:`scene_data` gives, per slider move, the
shapes' world poses (``poses_only``) or the shapes with their poses, plus the joint
axes, frames, labels, tool segments and tool poses: all of one scene,
:func:`acdm.scene.robot.robot_scene` (the one the matplotlib picture draws), and the
collisions (:func:`collision_data`). Meshes are served by id (:func:`mesh_by_id`),
so the browser fetches and caches each once. Lengths in the robot's length unit.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from functools import lru_cache
from typing import Any

import numpy as np
from numpy.typing import NDArray

from acdm.catalog.boxes import type_colours
from acdm.catalog.meshes import display_mesh
from acdm.catalog.parts import Shape, translation
from acdm.catalog.types import Catalog, metres_per
from acdm.collision.model import CollisionModel
from acdm.description.obstacles import Obstacle
from acdm.errors import ModelError
from acdm.io.mesh_export import mesh_name
from acdm.kinematics.shapes import PlacedShape
from acdm.robots.serial import Robot
from acdm.scene.model import MESH_FACES, RobotScene
from acdm.scene.robot import robot_scene
from acdm.web import kernels

__all__ = ["FLOOR", "collision_data", "geometry_data", "mesh_by_id", "meshes_of",
           "scene_data", "scene_lists", "shape_label", "shape_records", "shape_static"]

Array = NDArray[np.float64]

#: The floor's name in collision pairs.
FLOOR = "floor"


def _rgb(colour: Sequence[float]) -> list[float]:
    return [float(c) for c in colour]


def shape_label(shape: PlacedShape) -> str:
    """A shape in the user's words: the instance as written and the body (``N2
    housing``; for a module set the CoBRA body name, ``N2 21_body_2``, ``L3 body 4``,
    the second shape of a body ``L6 l_15 (2)``)."""
    body, _, k = shape.body.partition("#")  # the k-th shape of one body: "l_30 (2)"
    if body.isdigit():  # a CoBRA body ID that is a number: "L3 body 4"
        body = f"body {body}"
    return f"{shape.instance} {body}" + (f" ({k})" if k else "")


def shape_static(shapes: Sequence[PlacedShape]) -> list[dict[str, Any]]:
    """What does not change with ``q``: name, label, instance, type, kind, sizes, colour
    (by type) and the mesh's id (:func:`mesh_by_id`)."""
    colours = type_colours([sh.module_type for sh in shapes])
    return [{"name": sh.name, "label": shape_label(sh), "instance": sh.instance,
             "type": sh.module_type, "kind": sh.shape.kind, "dims": list(sh.shape.dims),
             "moving": sh.moving, "link": sh.link, "colour": _rgb(colours[sh.module_type]),
             "mesh": None if sh.shape.mesh is None else mesh_name(sh.shape.mesh)}
            for sh in shapes]


def shape_records(shapes: Sequence[PlacedShape], poses: Array) -> list[dict[str, Any]]:
    """:func:`shape_static` with each shape's world ``pose`` (4×4)."""
    return [{**record, "pose": T.tolist()}
            for record, T in zip(shape_static(shapes), poses, strict=True)]


def geometry_data(shapes: Sequence[PlacedShape]) -> dict[str, Any]:
    """The geometry of ``shapes`` once: :func:`shape_static` records (the order of a
    scene's ``shape_poses``) and each mesh's URL."""
    static = shape_static(shapes)
    meshes = {r["mesh"]: f"/api/mesh/{r['mesh']}" for r in static if r["mesh"] is not None}
    return {"shapes": static, "meshes": meshes, "floor": True}


def scene_lists(s: RobotScene) -> dict[str, Any]:
    """A :class:`~acdm.scene.model.RobotScene` as JSON lists (each stick, cylinder
    and label with the ``instance`` it belongs to)."""
    return {
        "scale": s.scale,
        "polygons": [{"corners": p.tolist(), "colour": _rgb(c)} for p, c in s.polygons],
        "sticks": [{"points": p.tolist(), "colour": _rgb(c), "instance": n}
                   for (p, c), n in zip(s.sticks, s.owners["sticks"], strict=True)],
        "cylinders": [{"centre": c.tolist(), "axis": a.tolist(), "radius": r,
                       "half_length": h, "colour": _rgb(col), "square": sq, "instance": n}
                      for (c, a, r, h, col, sq), n in zip(s.cylinders, s.owners["cylinders"],
                                                          strict=True)],
        "axes": [a.tolist() for a in s.axes], "frames": [f.tolist() for f in s.frames],
        "labels": [{"position": p.tolist(), "text": t, "instance": n}
                   for (p, t), n in zip(s.labels, s.owners["labels"], strict=True)],
        "tools": [t.tolist() for t in s.tools],
    }


def floor_obstacle(unit: str) -> Obstacle:
    """The floor: a 40 m square slab whose top is the plane z = 0 of the robot's base
    frame, in the robot's length unit ``unit``."""
    side = 40.0 / float(metres_per(unit))
    thick = 1.0 / float(metres_per(unit))
    return Obstacle(FLOOR, Shape("box", (side, side, thick), translation(0, 0, -thick / 2)),
                    unit)


def collision_data(robot: Robot, q: Array, floor: bool = False) -> dict[str, Any]:
    """The colliding pairs at ``q``: ``colliding`` (shape names, ``"floor"``), ``pairs``
    in the user's words (:func:`shape_label`), ``floor`` (whether it was checked: the
    shapes of the base's link stand on it and are not checked against it), and
    ``checked`` False with the ``reason`` while the collision kernels compile."""
    if not kernels.collisions_ready():
        return {"in_collision": False, "checked": False, "floor": False, "colliding": [],
                "pairs": [], "reason": "the collision check starts once the server's "
                "compiled kernels are built (see the progress line)"}
    obstacles = (floor_obstacle(robot.units.length),) if floor else ()
    cm: CollisionModel = robot.collision_model(obstacles)
    hits = cm.pair_collisions(q[None, :])[0] if cm.pairs.shape[0] else np.zeros(0, bool)
    labels = {sh.name: shape_label(sh) for sh in cm.shapes.collision()}
    links = {sh.name: sh.link for sh in cm.shapes.collision()}
    labels[f"obstacle:{FLOOR}"] = "the floor"
    colliding, pairs = [], []
    for k in np.flatnonzero(hits):
        a, b = cm.pair_names[k]
        robot_side = a if b.startswith("obstacle:") else b
        if f"obstacle:{FLOOR}" in (a, b) and links.get(robot_side, -1) == -1:
            continue  # the base stands on the floor
        la, lb = (labels.get(n) or f"the obstacle {n.removeprefix('obstacle:')}"
                  for n in (a, b))
        a, b = (FLOOR if n == f"obstacle:{FLOOR}" else n for n in (a, b))
        colliding.append([a, b])
        pairs.append({"a": a, "b": b, "a_label": la, "b_label": lb, "text": f"{la} touches {lb}"})
    return {"in_collision": bool(colliding), "checked": True, "floor": floor,
            "colliding": colliding, "pairs": pairs}


def scene_data(robot: Robot, q: Array, pose: Callable[[Array], dict[str, Any]],
               poses_only: bool = False, floor: bool = False) -> dict[str, Any]:
    """The scene at ``q`` (see the module docstring); ``pose`` writes each end
    effector's tool pose (the scene's, from the compiled chains) as JSON."""
    s = robot_scene(robot, q)
    shapes, poses = [sh.placed for sh in s.shapes], s.shape_poses()
    out: dict[str, Any] = {**scene_lists(s), "length_unit": robot.units.length,
                           "collisions": collision_data(robot, q, floor),
                           "q": q.tolist(),
                           "tool": {name: pose(T) for name, T in s.ends.items()}}
    if poses_only:
        out["shape_poses"] = poses.tolist()
    else:
        out["shapes"] = shape_records(shapes, poses)
    return out


def meshes_of(shapes: Sequence[PlacedShape]) -> dict[str, Any]:
    """The meshes of ``shapes`` by the id the scenes name them with: vertices (in the
    mesh file's units; a shape's ``dims`` scale them to the robot's length unit) and
    triangles, simplified to at most :data:`~acdm.scene.model.MESH_FACES` (as the
    pictures draw them)."""
    out: dict[str, Any] = {}
    for sh in shapes:
        if sh.shape.mesh is not None and mesh_name(sh.shape.mesh) not in out:
            out[mesh_name(sh.shape.mesh)] = _mesh(sh.shape.mesh)
    return {"meshes": out}


def _mesh(source: str) -> dict[str, Any]:
    mesh = display_mesh(source, MESH_FACES)
    return {"vertices": mesh.vertices.tolist(), "faces": mesh.faces.tolist()}


@lru_cache(maxsize=8)
def _mesh_files(catalog: Catalog) -> dict[str, str]:
    """Mesh id → file of every visual mesh of ``catalog``'s types."""
    return {mesh_name(shape.mesh): shape.mesh for mt in catalog.types for body in mt.bodies
            for shape in body.visual if shape.mesh is not None}


def mesh_by_id(catalog: Catalog, mesh_id: str) -> dict[str, Any]:
    """One mesh of the catalog's types by its id (as :func:`meshes_of` gives it).

    Raises:
        ModelError: No visual mesh of the catalog has that id.
    """
    files = _mesh_files(catalog)
    if mesh_id not in files:
        raise ModelError(f"there is no mesh {mesh_id[:80]!r} in the server's catalogs")
    return _mesh(files[mesh_id])
