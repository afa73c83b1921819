"""Mesh files of an export: their names beside the exported file, and writing them.

Every mesh of a robot is written as a binary STL (through ``trimesh``) in a folder
beside the URDF or MJCF file (``meshes/`` by default) and referenced relative to it,
so the exported file and its folder can be moved together. The STL holds exactly the
triangles acdm checks collisions with (single-precision vertices, as read), in the
mesh file's own units; the exported ``scale`` turns them into metres.

>>> mesh_name("/data/IMPROV/STLfiles/convexDecompose/L3.stl.wrl")[:9]
'L3.stl-wr'
"""

from __future__ import annotations

import hashlib
import os
import re
from collections.abc import Iterable
from pathlib import Path

from acdm.catalog.meshes import read_mesh

__all__ = ["MESH_DIR", "mesh_name", "write_meshes"]

#: The folder (relative to the exported file) meshes are written to.
MESH_DIR = "meshes"


def mesh_name(source: str) -> str:
    """The exported file name of the mesh read from ``source``: its name, its type and a
    short hash of its path (two files of one name never collide), ``.stl``."""
    base = os.path.basename(source)
    stem, suffix = os.path.splitext(base)
    safe = re.sub(r"[^A-Za-z0-9_.\-]", "_", stem)
    digest = hashlib.sha1(source.encode("utf-8")).hexdigest()[:8]
    return f"{safe}-{suffix.lstrip('.').lower() or 'mesh'}{digest}.stl"


def write_meshes(sources: Iterable[str], folder: str | os.PathLike[str]) -> list[str]:
    """Write every mesh of ``sources`` as an STL into ``folder`` (created if needed);
    return the files written."""
    import trimesh

    target = Path(folder)
    written = []
    for source in dict.fromkeys(sources):
        mesh = read_mesh(source)
        target.mkdir(parents=True, exist_ok=True)
        path = target / mesh_name(source)
        trimesh.Trimesh(mesh.vertices, mesh.faces, process=False).export(path, file_type="stl")
        written.append(str(path))
    return written
