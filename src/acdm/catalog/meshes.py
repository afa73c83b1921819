"""Mesh files of module shapes: where they may be, and reading them.

A mesh is named relative to its catalog's folder and must stay inside it
(:func:`mesh_path`): no absolute paths, no ``..`` out of the folder, no symbolic link
that leads out, no URLs. Nothing outside the folder is ever opened.

Reading (:func:`read_mesh`, cached per file):

- STL, OBJ and PLY through ``trimesh`` (a maintained library), unprocessed (the
  triangles as the file has them).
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
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from acdm.errors import CatalogError

__all__ = ["MAX_MESH_BYTES", "MAX_TRIANGLES", "MESH_SUFFIXES", "MeshData", "display_mesh",
           "mesh_path", "read_mesh"]

#: File endings a mesh may have.
MESH_SUFFIXES = (".stl", ".obj", ".ply", ".wrl")
#: Largest mesh file read (bytes).
MAX_MESH_BYTES = 64 * 2**20
#: Most triangles in one mesh.
MAX_TRIANGLES = 2_000_000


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
        raise fail(f"mesh file {name!r} must be a path relative to the catalog's folder "
                   "(no absolute paths or URLs)")
    root = Path(folder).resolve()
    target = (root / name).resolve()
    if target != root and root not in target.parents:
        raise fail(f"mesh file {name!r} lies outside the catalog's folder {str(root)!r}; "
                   "only files inside it are read")
    if target.suffix.lower() not in MESH_SUFFIXES:
        raise fail(f"mesh file {name!r}: unsupported type {target.suffix or '(none)'!r}; "
                   f"valid: {', '.join(MESH_SUFFIXES)}")
    if not target.is_file():
        raise fail(f"mesh file {name!r} does not exist (looked for {str(target)!r})")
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
        raise CatalogError(f"mesh file larger than {MAX_MESH_BYTES} bytes", path=path)
    if path.lower().endswith(".wrl"):
        vertices, faces = _read_wrl(path)
    else:
        vertices, faces = _read_trimesh(path)
    if faces.shape[0] == 0:
        raise CatalogError("the mesh has no triangles", path=path)
    if faces.shape[0] > MAX_TRIANGLES:
        raise CatalogError(f"the mesh has more than {MAX_TRIANGLES} triangles", path=path)
    if faces.min() < 0 or faces.max() >= vertices.shape[0]:
        raise CatalogError("the mesh's faces name vertices it does not have", path=path)
    if not np.all(np.isfinite(vertices)):
        raise CatalogError("the mesh has non-finite vertex coordinates", path=path)
    v = vertices.astype(np.float32).astype(np.float64)
    v.flags.writeable = False
    f = faces.astype(np.int64)
    f.flags.writeable = False
    return MeshData(v, f, path)


def _read_trimesh(path: str) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
    import trimesh

    try:
        mesh = trimesh.load(path, force="mesh", process=False)
    except Exception as exc:  # trimesh raises many kinds of errors
        raise CatalogError(f"cannot read the mesh: {exc}", path=path) from None
    vertices = np.asarray(getattr(mesh, "vertices", np.zeros((0, 3))), dtype=np.float64)
    faces = np.asarray(getattr(mesh, "faces", np.zeros((0, 3))), dtype=np.int64)
    return vertices.reshape(-1, 3), faces.reshape(-1, 3)


_WRL_HEADER = "#VRML V2.0 utf8"
_WRL_REFUSED = re.compile(r"\b(Transform|USE|DEF|Inline|PROTO|EXTERNPROTO|Group|Box|Sphere|"
                          r"Cylinder|Cone|ElevationGrid|Extrusion)\b")
_WRL_SHAPE = re.compile(
    r"geometry\s+IndexedFaceSet\s*\{(?P<body>[^{}]*?coord\s+Coordinate\s*\{\s*point\s*"
    r"\[(?P<points>[^\]]*)\]\s*\}[^{}]*?coordIndex\s*\[(?P<index>[^\]]*)\][^{}]*)\}")


def _numbers(text: str, what: str, path: str) -> NDArray[np.float64]:
    items = text.replace(",", " ").split()
    try:
        return np.array([float(v) for v in items], dtype=np.float64)
    except ValueError:
        raise CatalogError(f"VRML {what}: not a list of numbers", path=path) from None


def _read_wrl(path: str) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
    with open(path, encoding="utf-8", errors="strict") as stream:
        text = stream.read()
    if not text.startswith(_WRL_HEADER):
        raise CatalogError(f"not a VRML 2 file (it must start with {_WRL_HEADER!r})", path=path)
    body = re.sub(r"#[^\n]*", " ", text)
    refused = _WRL_REFUSED.search(body)
    if refused:
        raise CatalogError(f"VRML node {refused.group(1)!r} is not supported; acdm reads "
                           "lists of Shape {geometry IndexedFaceSet {...}} only", path=path)
    shapes = list(_WRL_SHAPE.finditer(body))
    if not shapes or body.count("IndexedFaceSet") != len(shapes):
        raise CatalogError("VRML file without readable IndexedFaceSet shapes (each needs "
                           "coord Coordinate { point [...] } and coordIndex [...])", path=path)
    vertices: list[NDArray[np.float64]] = []
    faces: list[NDArray[np.int64]] = []
    offset = 0
    for shape in shapes:
        points = _numbers(shape.group("points"), "point", path)
        if points.size % 3:
            raise CatalogError("VRML point list is not a list of x y z triples", path=path)
        pts = points.reshape(-1, 3)
        index = _numbers(shape.group("index"), "coordIndex", path)
        if not np.all(index == np.round(index)):
            raise CatalogError("VRML coordIndex holds non-integers", path=path)
        polygon: list[int] = []
        for i in [*index.astype(np.int64).tolist(), -1]:
            if i >= 0:
                polygon.append(i)
                continue
            if 0 < len(polygon) < 3:
                raise CatalogError("VRML face with fewer than 3 vertices", path=path)
            faces.extend(np.array([[polygon[0], polygon[k], polygon[k + 1]]], dtype=np.int64)
                         + offset for k in range(1, len(polygon) - 1))  # a fan
            if polygon and max(polygon) >= len(pts):
                raise CatalogError("VRML coordIndex names a point that does not exist",
                                   path=path)
            polygon = []
        vertices.append(pts)
        offset += len(pts)
    return np.concatenate(vertices), (np.concatenate(faces) if faces
                                      else np.zeros((0, 3), dtype=np.int64))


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
