"""The mesh formats acdm reads, each counted and refused while it is read.

- STL, binary: the header's triangle count is checked against the limit and the file
  size before anything else is read; the triangles are one numpy view of the bytes.
- STL, ASCII; OBJ: read in line-aligned chunks (:mod:`~acdm.catalog.mesh_text`),
  counted per chunk, numbers parsed by numpy.
- VRML 2 (``.wrl``): the subset the CoBRA databases use (see
  :mod:`~acdm.catalog.meshes`), number lists parsed in chunks and counted.
- PLY: :mod:`~acdm.catalog.mesh_ply`.

Every reader returns ``(vertices (n, 3) float64, faces (m, 3) int64)``; the caller
(:func:`acdm.catalog.meshes.read_mesh`) checks the indices and finite values.

>>> import io
>>> text = (b"solid t\\nfacet normal 0 0 1\\nouter loop\\nvertex 0 0 0\\nvertex 1 0 0\\n"
...         b"vertex 0 1 0\\nendloop\\nendfacet\\nendsolid t\\n")
>>> v, f = read_stl(io.BytesIO(text), len(text), "t.stl")
>>> v.shape, f.tolist()
((3, 3), [[0, 1, 2]])
"""

from __future__ import annotations

import re
from typing import BinaryIO

import numpy as np
from numpy.typing import NDArray

from acdm.catalog.mesh_text import (
    CHUNK_BYTES,
    MAX_TRIANGLES,
    MAX_VERTICES,
    Budget,
    check_text_size,
    chunks,
    numbers,
)
from acdm.errors import CatalogError, quote

__all__ = ["fan", "read_obj", "read_stl", "read_wrl"]

Arrays = tuple[NDArray[np.float64], NDArray[np.int64]]
_STL_WORDS = (b"endfacet", b"endloop", b"facet", b"normal", b"outer", b"loop", b"vertex")
_MAX_SOLID_LINES = 10_000


def fan(index: NDArray[np.int64], path: str) -> NDArray[np.int64]:
    """Triangles of polygons given as vertex indices, each polygon ended by ``-1``: the
    fan ``(p0, pk, pk+1)`` of every polygon (vectorized).

    >>> fan(np.array([0, 1, 2, 3, -1, 4, 5, 6, -1]), "f").tolist()
    [[0, 1, 2], [0, 2, 3], [4, 5, 6]]

    Raises:
        CatalogError: a polygon of one or two vertices.
    """
    idx = np.concatenate([index, [-1, -1, -1]])
    sep = idx < 0
    pos = np.arange(idx.size)
    start = ~sep & np.concatenate([[True], sep[:-1]])
    short = start & (sep[np.minimum(pos + 1, idx.size - 1)] | sep[np.minimum(pos + 2,
                                                                          idx.size - 1)])
    if short.any():
        raise CatalogError("a face with fewer than 3 vertices", path=path)
    start_of = np.maximum.accumulate(np.where(start, pos, 0))
    inner = ~sep[:-1] & ~sep[1:] & ~start[:-1]
    j = pos[:-1][inner]
    return np.stack([idx[start_of[j]], idx[j], idx[j + 1]], axis=1).astype(np.int64)


def read_stl(stream: BinaryIO, size: int, path: str) -> Arrays:
    """An STL file, binary or ASCII; every triangle has its own three vertices."""
    head = stream.read(84)
    if len(head) == 84 and 84 + 50 * int.from_bytes(head[80:84], "little") == size:
        return _stl_binary(stream, int.from_bytes(head[80:84], "little"), path)
    if not head.lstrip().startswith(b"solid"):
        count = int.from_bytes(head[80:84], "little") if len(head) == 84 else 0
        raise CatalogError(f"not an STL file: not ASCII (no 'solid' at the start), and as "
                           f"binary STL its header's {count} triangles need "
                           f"{84 + 50 * count} bytes, not {size}", path=path)
    check_text_size(size, "ASCII STL file", path)
    stream.seek(0)
    return _stl_ascii(stream, path)


def _stl_binary(stream: BinaryIO, count: int, path: str) -> Arrays:
    Budget(path).add(3 * count, count)
    record = np.dtype([("normal", "<f4", 3), ("corners", "<f4", (3, 3)), ("extra", "<u2")])
    data = np.frombuffer(stream.read(50 * count), dtype=record, count=count)
    with np.errstate(invalid="ignore"):  # a signalling NaN: refused by the caller
        vertices = data["corners"].reshape(-1, 3).astype(np.float64)
    return vertices, np.arange(3 * count, dtype=np.int64).reshape(-1, 3)


def _drop_solid_lines(text: bytes, path: str) -> bytes:
    if b"solid" not in text:
        return text
    parts, pos = [], 0
    for k, found in enumerate(re.finditer(rb"solid", text)):
        if k > _MAX_SOLID_LINES:
            raise CatalogError(f"more than {_MAX_SOLID_LINES} 'solid' lines", path=path)
        start = max(text.rfind(b"\n", 0, found.start()) + 1, pos)
        end = text.find(b"\n", found.start())
        parts += [text[pos:start], b"\n"]
        pos = len(text) if end < 0 else end
    return b"".join([*parts, text[pos:]])


def _stl_ascii(stream: BinaryIO, path: str) -> Arrays:
    budget = Budget(path)
    values: list[NDArray[np.float64]] = []
    corners = 0
    for text, line in chunks(stream):
        text = _drop_solid_lines(text, path)
        count = text.count(b"vertex")
        corners += count
        budget.add(count, text.count(b"endfacet"), line)
        for word in _STL_WORDS:
            text = text.replace(word, b" ")
        values.append(numbers(text, path, line))
    flat = np.concatenate(values) if values else np.zeros(0)
    if corners == 0 or corners % 3 or flat.size != 4 * corners:
        raise CatalogError(f"ASCII STL: every facet needs a normal and 3 vertices of 3 "
                           f"numbers; found {corners} vertices and {flat.size} numbers",
                           path=path)
    vertices = flat.reshape(-1, 12)[:, 3:].reshape(-1, 3)
    return vertices, np.arange(corners, dtype=np.int64).reshape(-1, 3)


def read_obj(stream: BinaryIO, size: int, path: str) -> Arrays:
    """A Wavefront OBJ file: its ``v`` and ``f`` lines (``f 1/2/3 ...``, 1-based or
    negative indices); other lines are ignored, no material file is opened."""
    check_text_size(size, "OBJ file", path)
    budget = Budget(path)
    vertices: list[NDArray[np.float64]] = []
    faces: list[NDArray[np.int64]] = []
    known = 0
    for text, line in chunks(stream, CHUNK_BYTES // 4):  # a line object per row: 1 MiB
        vrows: list[bytes] = []
        frows: list[bytes] = []
        base: list[int] = []
        for row in text.split(b"\n"):
            if row.startswith((b"v ", b"v\t")):
                vrows.append(row[2:])
            elif row.startswith((b"f ", b"f\t")):
                frows.append(row[2:].split(b"#")[0])
                base.append(known + len(vrows))
        counts = np.array([len(r.split()) for r in frows], dtype=np.int64)
        budget.add(len(vrows), int(np.maximum(counts - 2, 0).sum()), line)
        xyz = numbers(b"\n".join(vrows), path, line)
        if xyz.size != 3 * len(vrows):
            raise CatalogError("OBJ: every 'v' line needs 3 coordinates (x y z)", path=path,
                               line=line)
        vertices.append(xyz.reshape(-1, 3))
        known += len(vrows)
        if frows:
            faces.append(_obj_faces(frows, counts, np.array(base), path, line))
    if not vertices:
        return np.zeros((0, 3)), np.zeros((0, 3), dtype=np.int64)
    return np.concatenate(vertices), (np.concatenate(faces) if faces
                                      else np.zeros((0, 3), dtype=np.int64))


def _obj_faces(rows: list[bytes], counts: NDArray[np.int64], base: NDArray[np.int64],
               path: str, line: int) -> NDArray[np.int64]:
    raw = numbers(re.sub(rb"/\S*", b"", b"\n".join(rows)), path, line)
    if (raw.size != counts.sum() or np.any(raw != np.round(raw)) or np.any(raw == 0)
            or not np.all(np.abs(raw) <= MAX_VERTICES)):
        raise CatalogError(f"OBJ: a face index that is not a nonzero integer of at most "
                           f"{MAX_VERTICES}", path=path, line=line)
    at = np.repeat(np.arange(len(rows)), counts)
    absolute = np.where(raw > 0, raw - 1, np.repeat(base, counts) + raw).astype(np.int64)
    if np.any(absolute < 0):
        raise CatalogError("OBJ: a negative face index before its vertex", path=path,
                           line=line)
    index = np.full(raw.size + len(rows), -1, dtype=np.int64)
    index[np.arange(raw.size) + at] = absolute
    return fan(index, path)


def _list(body: bytes, start: int, end: int, limit: int, what: str, path: str
          ) -> NDArray[np.float64]:
    """The numbers of ``body[start:end]`` (a VRML list), parsed a chunk at a time."""
    parts: list[NDArray[np.float64]] = []
    total = 0
    line = body.count(b"\n", 0, start) + 1
    while start < end:
        stop = min(start + CHUNK_BYTES, end)
        while stop < end and body[stop:stop + 1] not in b" \t\r\n,":
            stop += 1
        text = body[start:stop]
        parts.append(numbers(text.replace(b",", b" "), path, line))
        total += parts[-1].size
        if total > limit:
            raise CatalogError(f"VRML {what} with more than {limit} numbers (refused while "
                               "reading)", path=path, line=line)
        line += text.count(b"\n")
        start = stop
    return np.concatenate(parts) if parts else np.zeros(0)


_WRL_HEADER = b"#VRML V2.0 utf8"
_WRL_REFUSED = (b"Transform", b"USE", b"DEF", b"Inline", b"PROTO", b"EXTERNPROTO", b"Group",
                b"Box", b"Sphere", b"Cylinder", b"Cone", b"ElevationGrid", b"Extrusion")
_WRL_SHAPE = re.compile(
    rb"geometry\s+IndexedFaceSet\s*\{(?P<body>[^{}]*?coord\s+Coordinate\s*\{\s*point\s*"
    rb"\[(?P<points>[^\]]*)\]\s*\}[^{}]*?coordIndex\s*\[(?P<index>[^\]]*)\][^{}]*)\}")


def read_wrl(data: bytes, path: str) -> Arrays:
    """The ``Shape { geometry IndexedFaceSet {...} }`` list of a VRML 2 file."""
    check_text_size(len(data), "VRML file", path)
    if not data.startswith(_WRL_HEADER):
        raise CatalogError(f"not a VRML 2 file (it must start with "
                           f"{quote(_WRL_HEADER.decode())})", path=path, line=1)
    body = re.sub(rb"#[^\n]*", b" ", data)
    del data
    for word in _WRL_REFUSED:
        found = re.search(rb"\b" + word + rb"\b", body) if word in body else None
        if found:
            raise CatalogError(f"VRML node {quote(word.decode())} is not supported; acdm reads "
                               "lists of Shape {geometry IndexedFaceSet {...}} only", path=path,
                               line=body.count(b"\n", 0, found.start()) + 1)
    shapes = list(_WRL_SHAPE.finditer(body))
    if not shapes or body.count(b"IndexedFaceSet") != len(shapes):
        raise CatalogError("VRML file without readable IndexedFaceSet shapes (each needs "
                           "coord Coordinate { point [...] } and coordIndex [...])", path=path)
    budget = Budget(path)
    vertices: list[NDArray[np.float64]] = []
    faces: list[NDArray[np.int64]] = []
    for shape in shapes:
        line = body.count(b"\n", 0, shape.start()) + 1
        points = _list(body, *shape.span("points"), 3 * (MAX_VERTICES - budget.vertices),
                       "point list", path)
        if points.size % 3:
            raise CatalogError("VRML point list is not a list of x y z triples", path=path,
                               line=line)
        index = _list(body, *shape.span("index"), 4 * (MAX_TRIANGLES - budget.triangles) + 4,
                      "coordIndex", path)
        if (not np.all(index == np.round(index)) or np.any(index < -1)
                or not np.all(index <= MAX_VERTICES)):
            raise CatalogError("VRML coordIndex holds numbers other than point indices and "
                               "-1", path=path, line=line)
        tri = fan(index.astype(np.int64), path)
        if tri.size and tri.max() >= points.size // 3:
            raise CatalogError("VRML coordIndex names a point that does not exist", path=path,
                               line=line)
        budget.add(points.size // 3, len(tri), line)
        faces.append(tri + sum(len(v) for v in vertices))
        vertices.append(points.reshape(-1, 3))
    return np.concatenate(vertices), np.concatenate(faces)
