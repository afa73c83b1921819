"""PLY meshes (ASCII and binary), counted from the header before the body is read.

The header's element counts are checked against the limits first; the body is then
read with numpy: binary records as one structured view of the bytes, ASCII lines as
one block of numbers per element. The ``vertex`` element (its ``x y z`` properties)
must come before the ``face`` element (a vertex index list, nothing else); elements
after them are ignored. Anything else is refused with the reason (``trimesh``, used
before, took 5 s and 930 MB for a 26 MB ASCII PLY).

>>> import io
>>> text = (b"ply\\nformat ascii 1.0\\nelement vertex 4\\nproperty float x\\nproperty float y\\n"
...         b"property float z\\nelement face 1\\nproperty list uchar int vertex_indices\\n"
...         b"end_header\\n0 0 0\\n1 0 0\\n1 1 0\\n0 1 0\\n4 0 1 2 3\\n")
>>> v, f = read_ply(io.BytesIO(text), len(text), "t.ply")
>>> v.shape, f.tolist()
((4, 3), [[0, 1, 2], [0, 2, 3]])
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import BinaryIO

import numpy as np
from numpy.typing import NDArray

from acdm.catalog.mesh_formats import fan
from acdm.catalog.mesh_text import Budget, check_text_size, numbers
from acdm.errors import CatalogError, quote

__all__ = ["read_ply"]

Arrays = tuple[NDArray[np.float64], NDArray[np.int64]]
_TYPES = {"char": "i1", "int8": "i1", "uchar": "u1", "uint8": "u1", "short": "i2",
          "int16": "i2", "ushort": "u2", "uint16": "u2", "int": "i4", "int32": "i4",
          "uint": "u4", "uint32": "u4", "float": "f4", "float32": "f4", "double": "f8",
          "float64": "f8"}
_FORMATS = {b"ascii": "", b"binary_little_endian": "<", b"binary_big_endian": ">"}


@dataclass
class _Element:
    name: str
    count: int
    props: list[tuple[str, str, str | None]]  # name, type, list index type (or None)


def _header(stream: BinaryIO, path: str) -> tuple[str, list[_Element], int]:
    head = stream.read(65536)
    end = head.find(b"end_header")
    if not head.startswith(b"ply") or end < 0:
        raise CatalogError("not a PLY file (no 'ply' ... 'end_header' header in the first "
                           "64 KiB)", path=path, line=1)
    body = head.find(b"\n", end) + 1
    fmt: str | None = None
    elements: list[_Element] = []
    for k, raw in enumerate(head[:end].split(b"\n")[1:], start=2):
        words = raw.split()
        if not words or words[0] in (b"comment", b"obj_info"):
            continue
        try:
            if words[0] == b"format":
                fmt = _FORMATS[words[1]]
            elif words[0] == b"element":
                elements.append(_Element(words[1].decode(), int(words[2]), []))
            elif words[0] == b"property" and words[1] == b"list":
                elements[-1].props.append((words[4].decode(), _TYPES[words[2].decode()],
                                           _TYPES[words[3].decode()]))
            elif words[0] == b"property":
                elements[-1].props.append((words[2].decode(), _TYPES[words[1].decode()],
                                           None))
            else:
                raise KeyError(words[0])
        except (KeyError, IndexError, ValueError, UnicodeDecodeError):
            raise CatalogError(f"PLY header line {quote(raw.decode('utf-8', 'replace'))} is "
                               "not understood", path=path, line=k) from None
    if fmt is None:
        raise CatalogError("PLY header without a format line", path=path)
    return fmt, elements, body


def _layout(elements: list[_Element], path: str) -> tuple[_Element, _Element | None]:
    names = [e.name for e in elements]
    if not names or names[0] != "vertex" or (len(names) > 1 and names[1] != "face"
                                             and "face" in names):
        raise CatalogError(f"PLY elements {names}: acdm reads a 'vertex' element first, "
                           "then 'face'", path=path)
    vertex = elements[0]
    face = elements[1] if len(elements) > 1 and elements[1].name == "face" else None
    if [p[0] for p in vertex.props if p[0] in "xyz"] != ["x", "y", "z"] or any(
            p[2] is not None for p in vertex.props):
        raise CatalogError("PLY vertices need x, y and z properties (and no lists)", path=path)
    if face is not None and (len(face.props) != 1 or face.props[0][2] is None):
        raise CatalogError("PLY faces must hold one vertex index list and nothing else",
                           path=path)
    return vertex, face


def read_ply(stream: BinaryIO, size: int, path: str) -> Arrays:
    """A PLY file's vertices and its faces (each polygon as a fan of triangles).

    Raises:
        CatalogError: a header acdm does not read, counts over the limits, a body
            shorter than the header says, or bad numbers.
    """
    fmt, elements, body = _header(stream, path)
    counts = {e.name: e.count for e in elements}
    Budget(path).add(counts.get("vertex", 0), counts.get("face", 0))  # before anything
    vertex, face = _layout(elements, path)
    nf = 0 if face is None else face.count
    stream.seek(body)
    if fmt == "":
        check_text_size(size, "ASCII PLY file", path)
        return _ascii(stream.read(), vertex, nf, path)
    return _binary(stream, fmt, vertex, face, path)


def _columns(vertex: _Element) -> list[int]:
    names = [p[0] for p in vertex.props]
    return [names.index(axis) for axis in "xyz"]


def _ascii(text: bytes, vertex: _Element, nf: int, path: str) -> Arrays:
    breaks = np.flatnonzero(np.frombuffer(text, dtype=np.uint8) == 10)
    if not text.endswith(b"\n"):
        breaks = np.append(breaks, len(text))  # the last line, without its line break
    nv = vertex.count
    if len(breaks) < nv + nf:
        raise CatalogError(f"PLY body has fewer lines than its {nv} vertices and {nf} faces",
                           path=path)
    cut = int(breaks[nv - 1]) + 1 if nv else 0
    stop = int(breaks[nv + nf - 1]) + 1 if nv + nf else 0
    values = numbers(text[:cut], path, 1)
    if values.size != nv * len(vertex.props):
        raise CatalogError(f"PLY vertices: {values.size} numbers for {nv} vertices of "
                           f"{len(vertex.props)} properties", path=path)
    vertices = values.reshape(nv, -1)[:, _columns(vertex)]
    return vertices, _polygons(numbers(text[cut:stop], path, nv + 1), nf, path)


def _polygons(flat: NDArray[np.float64], nf: int, path: str) -> NDArray[np.int64]:
    """Triangles of ``nf`` polygons written as ``count i0 i1 ...`` in ``flat``."""
    if nf == 0:
        return np.zeros((0, 3), dtype=np.int64)
    if not np.all((flat == np.round(flat)) & (np.abs(flat) < 2**31)):
        raise CatalogError("PLY faces hold numbers other than vertex indices", path=path)
    ints = flat.astype(np.int64)
    if ints.size == 4 * nf and np.all(ints[::4] == 3):
        return ints.reshape(nf, 4)[:, 1:]  # all triangles: the common case
    index: list[int] = []
    at = 0
    for _ in range(nf):
        count = int(ints[at]) if at < ints.size else -1
        if count < 3 or at + 1 + count > ints.size:
            raise CatalogError("PLY face list is cut short or has a face of fewer than 3 "
                               "vertices", path=path)
        index += [*ints[at + 1:at + 1 + count].tolist(), -1]
        at += 1 + count
    return fan(np.array(index, dtype=np.int64), path)


def _binary(stream: BinaryIO, order: str, vertex: _Element, face: _Element | None,
            path: str) -> Arrays:
    record = np.dtype([(f"p{k}", order + t) for k, (_, t, _) in enumerate(vertex.props)])
    data = stream.read(record.itemsize * vertex.count)
    if len(data) < record.itemsize * vertex.count:
        raise CatalogError("PLY body shorter than its vertices", path=path)
    rows = np.frombuffer(data, dtype=record, count=vertex.count)
    with np.errstate(invalid="ignore"):  # a signalling NaN: refused by the caller
        vertices = np.stack([rows[f"p{k}"].astype(np.float64) for k in _columns(vertex)],
                            axis=1)
    if face is None or face.count == 0:
        return vertices, np.zeros((0, 3), dtype=np.int64)
    _, count_type, index_type = face.props[0]
    assert index_type is not None
    rest = stream.read()
    triangle = np.dtype([("n", order + count_type), ("i", order + index_type, 3)])
    if len(rest) >= triangle.itemsize * face.count:
        tri = np.frombuffer(rest, dtype=triangle, count=face.count)
        if np.all(tri["n"] == 3):
            return vertices, tri["i"].astype(np.int64)
    return vertices, _binary_polygons(rest, order, count_type, index_type, face.count, path)


def _binary_polygons(data: bytes, order: str, count_type: str, index_type: str, nf: int,
                     path: str) -> NDArray[np.int64]:
    counts = np.dtype(order + count_type)
    indices = np.dtype(order + index_type)
    flat: list[float] = []
    at = 0
    for _ in range(nf):
        if at + counts.itemsize > len(data):
            raise CatalogError("PLY face list is cut short", path=path)
        count = int(np.frombuffer(data, counts, 1, at)[0])
        at += counts.itemsize
        if at + count * indices.itemsize > len(data) or count < 0:
            raise CatalogError("PLY face list is cut short", path=path)
        flat += [count, *np.frombuffer(data, indices, count, at).tolist()]
        at += count * indices.itemsize
    return _polygons(np.array(flat, dtype=np.float64), nf, path)

