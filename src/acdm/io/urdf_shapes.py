"""A URDF link's visual and collision geometry as the body of its module type.

Every ``<visual>`` and ``<collision>`` box, cylinder, sphere and mesh becomes a
:class:`~acdm.catalog.parts.Shape` of one :class:`~acdm.catalog.parts.ModuleBody`:
the link's whole body, moved by its joint (``head``, after joint 1) or fixed to the
mount (``link``, a fixed joint's or the root's). Poses are the URDF origins in the link
frame (the module frame, m); a mesh's ``scale`` is the shape's (file numbers → m).

Meshes are found by :class:`~acdm.io.ros_packages.MeshFinder` and read once (bounded,
:func:`acdm.catalog.meshes.read_mesh`) to know they load. One that cannot be used is
dropped and reported (:class:`Dropped`, one note per reason listing the files):
not found, outside the folders acdm reads, a format acdm does not read (COLLADA
``.dae``: convert it, e.g. to STL), a file that does not read as a mesh, or a negative
(mirroring) scale (acdm's shapes take positive scales only).
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from dataclasses import dataclass

from acdm.catalog.meshes import MESH_SUFFIXES, read_mesh
from acdm.catalog.parts import ModuleBody, Shape, ShapeKind, as_matrix4
from acdm.catalog.types import Pose
from acdm.errors import CatalogError
from acdm.exact import Real
from acdm.io.ros_packages import MeshFinder
from acdm.io.urdf_read import UrdfGeometry, UrdfLink

__all__ = ["Dropped", "dropped_notes", "link_bodies"]

_FORMATS = "acdm reads STL, OBJ, PLY and VRML (.wrl)"


@dataclass(frozen=True)
class Dropped:
    """A shape of the URDF that the import could not keep.

    Attributes:
        link: The URDF link.
        role: ``"visual"`` or ``"collision"``.
        what: The mesh's file name as written, or the shape (``box``).
        reason: Why.
    """

    link: str
    role: str
    what: str
    reason: str


def _reason_for_mesh(g: UrdfGeometry, finder: MeshFinder) -> tuple[str | None, str]:
    suffix = os.path.splitext(g.filename.split("?")[0])[1].lower()
    if suffix == ".dae":
        return None, (f"COLLADA (.dae) meshes are not supported; {_FORMATS} (convert it, "
                      "e.g. to STL)")
    if suffix not in MESH_SUFFIXES:
        return None, f"mesh type {suffix or '(none)'!r} is not supported; {_FORMATS}"
    path, why = finder.find(g.filename)
    if path is None:
        return None, why
    try:
        read_mesh(path)
    except (CatalogError, OSError) as exc:
        return None, f"it does not read as a mesh ({exc})"
    return path, ""


def link_bodies(link: UrdfLink, moving: bool, finder: MeshFinder,
                dropped: list[Dropped]) -> tuple[ModuleBody, ...]:
    """The body of ``link`` (``moving``: carried by a moving joint); shapes that cannot
    be kept are appended to ``dropped``."""
    visual: list[Shape] = []
    collision: list[Shape] = []
    for g in link.shapes:
        pose = as_matrix4(Pose(tuple(Real.of(v) for v in g.xyz),  # type: ignore[arg-type]
                               tuple(Real.of(v) for v in g.rpy)).as_matrix())  # type: ignore[arg-type]
        if g.kind == "mesh":
            path, why = _reason_for_mesh(g, finder)
            if path is not None and min(g.dims) <= 0:
                path, why = None, (f"its scale {list(g.dims)} mirrors or flattens it; acdm "
                                   "takes positive scales only (mirror the file itself)")
            if path is None:
                dropped.append(Dropped(link.name, g.role, g.filename, why))
                continue
            shape = Shape("mesh", g.dims, pose, mesh=path)
        elif min(g.dims) <= 0:
            dropped.append(Dropped(link.name, g.role, g.kind,
                                   f"its sizes {list(g.dims)} are not all positive"))
            continue
        else:
            kind: ShapeKind = "box" if g.kind == "box" else (
                "cylinder" if g.kind == "cylinder" else "sphere")
            shape = Shape(kind, g.dims, pose)
        (visual if g.role == "visual" else collision).append(shape)
    if not visual and not collision:
        return ()
    return (ModuleBody("head" if moving else "link", int(moving), tuple(visual),
                       tuple(collision)),)


def dropped_notes(dropped: Sequence[Dropped], limit: int = 6) -> list[str]:
    """One note per reason: which shapes were dropped (link and file) and why."""
    by_reason: dict[str, list[Dropped]] = {}
    for d in dropped:
        by_reason.setdefault(d.reason, []).append(d)
    notes = []
    for reason, items in by_reason.items():
        shown = [f"{d.link}: {d.role} {os.path.basename(d.what) or d.what}" for d in items[:limit]]
        more = f" and {len(items) - limit} more" if len(items) > limit else ""
        word = "shape" if len(items) == 1 else "shapes"
        notes.append(f"{len(items)} {word} dropped ({'; '.join(shown)}{more}): {reason}")
    return notes
