"""Mesh files of module shapes: where they may be, and reading them.

A mesh is named relative to its catalog's folder and must stay inside it
(:func:`mesh_path`): no absolute paths, no ``..`` out of the folder, no symbolic link
that leads out, no URLs. Nothing outside the folder is ever opened.

Reading (:func:`read_mesh`, cached per file; the formats in
:mod:`~acdm.catalog.mesh_formats`), bounded: a file larger than :data:`MAX_MESH_BYTES`
(:data:`MAX_TEXT_MESH_BYTES` for the text formats) is refused before it is read,
vertices and triangles are counted while it is read and refused past
:data:`MAX_VERTICES` and :data:`MAX_TRIANGLES`; only regular files are opened
(:func:`acdm.documents.files.open_regular`).

- STL (binary and ASCII), OBJ and PLY by acdm's own readers (numpy, no Python loop
  per number); the triangles as the file has them.
- VRML 2 (``.wrl``): the convex decompositions of the CoBRA databases (IMPROV's
  collision meshes, written by *bounding-mesh*) are ``Shape { geometry
  IndexedFaceSet { coord Coordinate { point [...] } coordIndex [...] } }`` lists. No
  maintained Python library reads VRML (trimesh and assimp as shipped with coal do
  not), so this module reads exactly that subset and refuses anything else
  (``Transform``, ``USE``/``DEF``, ``Inline``, ``PROTO``, other geometry nodes).

Vertices are rounded to single precision, as STL and assimp (what pinocchio and
MuJoCo read an exported mesh with) store them, so that every program sees the same
triangles.

>>> import numpy as np, tempfile, os
>>> folder = tempfile.mkdtemp()
>>> with open(os.path.join(folder, "t.wrl"), "w") as f:
...     _ = f.write("#VRML V2.0 utf8\\nShape { geometry IndexedFaceSet { coord Coordinate {"
...                 " point [ 0 0 0, 1 0 0, 0 1 0, 0 0 1 ] } coordIndex [ 0, 1, 2, 3, -1 ] } }")
>>> mesh = read_mesh(mesh_path(folder, "t.wrl", ("file",)))
>>> mesh.vertices.shape, mesh.faces.tolist()
((4, 3), [[0, 1, 2], [0, 2, 3]])
"""

from __future__ import annotations

import functools
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from acdm.catalog.mesh_formats import read_obj, read_stl, read_wrl
from acdm.catalog.mesh_ply import read_ply
from acdm.catalog.mesh_text import MAX_MESH_BYTES, MAX_TEXT_MESH_BYTES, MAX_TRIANGLES, MAX_VERTICES
from acdm.documents.files import open_regular
from acdm.errors import CatalogError, quote
from acdm.exact import MAX_INPUT

__all__ = ["MAX_MESH_BYTES", "MAX_TEXT_MESH_BYTES", "MAX_TRIANGLES", "MAX_VERTICES",
           "MESH_SUFFIXES", "MeshData", "display_mesh", "mesh_path", "read_mesh"]

#: File endings a mesh may have.
MESH_SUFFIXES = (".stl", ".obj", ".ply", ".wrl")


@dataclass(frozen=True, eq=False)
class MeshData:
    """Triangles of a mesh file, in the file's own units.

    Attributes:
        vertices: ``(n, 3)`` float64 (values representable in float32).
        faces: ``(m, 3)`` int64 vertex indices, one row per triangle.
        path: The file.
    """

    vertices: NDArray[np.float64]
    faces: NDArray[np.int64]
    path: str

    def triangles(self) -> NDArray[np.float64]:
        """``(m, 3, 3)``: the three corners of every triangle."""
        return np.asarray(self.vertices[self.faces], dtype=np.float64)


def mesh_path(folder: str | os.PathLike[str], name: str,
              key_path: tuple[str | int, ...], *, source: str = "<catalog>") -> str:
    """The absolute path of mesh ``name`` given relative to ``folder``, checked.

    Raises:
        CatalogError: (at ``key_path``) an absolute path or URL, a path leading out of
            ``folder`` (also through a symbolic link), a missing file, or a file type
            other than :data:`MESH_SUFFIXES`.
    """
    def fail(message: str) -> CatalogError:
        return CatalogError(message, path=source, key_path=key_path)

    if not isinstance(name, str) or not name.strip():
        raise fail("a mesh needs a file name")
    if "://" in name or name.startswith(("/", "\\")) or os.path.isabs(name) or (
            len(name) > 1 and name[1] == ":"):
        raise fail(f"mesh file {quote(name)} must be a path relative to the catalog's "
                   "folder (no absolute paths or URLs)")
    root = Path(folder).resolve()
    target = (root / name).resolve()
    if target != root and root not in target.parents:
        raise fail(f"mesh file {quote(name)} lies outside the catalog's folder "
                   f"{quote(str(root), 200)}; only files inside it are read")
    if target.suffix.lower() not in MESH_SUFFIXES:
        raise fail(f"mesh file {quote(name)}: unsupported type "
                   f"{quote(target.suffix or '(none)')}; valid: {', '.join(MESH_SUFFIXES)}")
    if target.exists() and not target.is_file():
        raise fail(f"mesh file {quote(name)} is not a regular file (a folder, FIFO, device "
                   "or socket); acdm reads regular files only")
    if not target.is_file():
        raise fail(f"mesh file {quote(name)} does not exist (looked for "
                   f"{quote(str(target), 200)})")
    return str(target)


def read_mesh(path: str) -> MeshData:
    """The triangles of a mesh file (cached by path, size and modification time).

    Raises:
        CatalogError: the file cannot be read as a mesh, is too large, or its faces
            name vertices that do not exist.
    """
    st = os.stat(path)
    return _read(path, st.st_size, st.st_mtime_ns)


@functools.lru_cache(maxsize=256)
def _read(path: str, size: int, mtime: int) -> MeshData:
    del mtime  # part of the cache key only
    if size > MAX_MESH_BYTES:
        raise CatalogError(f"mesh file of {size} bytes, larger than the {MAX_MESH_BYTES} "
                           "bytes acdm reads", path=path)
    suffix = os.path.splitext(path)[1].lower()
    with open_regular(path, error=CatalogError) as stream:
        if suffix == ".wrl":
            vertices, faces = read_wrl(stream.read(MAX_TEXT_MESH_BYTES + 1), path)
        elif suffix == ".obj":
            vertices, faces = read_obj(stream, size, path)
        elif suffix == ".ply":
            vertices, faces = read_ply(stream, size, path)
        else:
            vertices, faces = read_stl(stream, size, path)
    if faces.shape[0] == 0:
        raise CatalogError("the mesh has no triangles", path=path)
    if faces.min() < 0 or faces.max() >= vertices.shape[0]:
        raise CatalogError("the mesh's faces name vertices it does not have", path=path)
    if not np.all(np.isfinite(vertices)):
        raise CatalogError("the mesh has non-finite vertex coordinates", path=path)
    if vertices.size and float(np.abs(vertices).max()) > MAX_INPUT:
        raise CatalogError(f"the mesh has a vertex coordinate of magnitude "
                           f"{float(np.abs(vertices).max()):.3g}; at most {MAX_INPUT:g} is "
                           "read", path=path)
    v = vertices.astype(np.float32).astype(np.float64)
    v.flags.writeable = False
    f = faces.astype(np.int64)
    f.flags.writeable = False
    return MeshData(v, f, path)


def display_mesh(path: str, max_faces: int = 1500) -> MeshData:
    """The mesh of ``path`` with at most ``max_faces`` triangles, for pictures and the web
    page; collision checks and exports always use every triangle.

    Vertex clustering (Rossignac–Borrel): vertices snapped to a grid are merged (at
    their mean), triangles that collapse are dropped; the grid is coarsened until the
    mesh is small enough. Hand-written because quadric decimation
    (``fast_simplification``) drops whole parts of the IMPROV meshes (L3 loses 8 cm of
    its 16), while clustering keeps every part to within a grid cell.
    """
    st = os.stat(path)
    return _display(path, st.st_size, st.st_mtime_ns, int(max_faces))


@functools.lru_cache(maxsize=256)
def _display(path: str, size: int, mtime: int, max_faces: int) -> MeshData:
    del size, mtime  # part of the cache key only
    mesh = read_mesh(path)
    v, f = mesh.vertices, mesh.faces
    if f.shape[0] <= max_faces:
        return mesh
    low = v.min(axis=0)
    extent = max(float(np.ptp(v, axis=0).max()), 1e-300)
    cells = 256
    while True:
        key = np.floor((v - low) / (extent / cells)).astype(np.int64)
        _, cell = np.unique(key, axis=0, return_inverse=True)
        cell = cell.reshape(-1)
        count = np.bincount(cell)
        merged = np.stack([np.bincount(cell, weights=v[:, k]) / count for k in range(3)],
                          axis=1)
        tri = cell[f]
        tri = tri[(tri[:, 0] != tri[:, 1]) & (tri[:, 1] != tri[:, 2])
                  & (tri[:, 0] != tri[:, 2])]
        _, first = np.unique(np.sort(tri, axis=1), axis=0, return_index=True)
        tri = tri[np.sort(first)]
        if tri.shape[0] <= max_faces or cells <= 4:
            break
        cells //= 2
    merged.flags.writeable = False
    tri = np.ascontiguousarray(tri, dtype=np.int64)
    tri.flags.writeable = False
    return MeshData(merged, tri, path)
