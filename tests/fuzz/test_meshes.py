"""Fuzzing the mesh readers (STL ASCII and binary, OBJ, VRML, PLY): a damaged file is read
as a valid mesh (finite vertices, faces that name them) or refused with a
CatalogError, in bounded time; floods of vertices, faces and indices are refused."""

from __future__ import annotations

import atexit
import itertools
import shutil
import struct
import tempfile
from pathlib import Path

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from acdm.catalog.meshes import read_mesh
from acdm.errors import CatalogError
from tests.fuzzing import fuzz, time_limit
from tests.sets import IMPROV_DIR

from .mutations import edited_text

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
WRL = (IMPROV_DIR / "STLfiles" / "convexDecompose" / "L3.stl.wrl").read_text()
STL_ASCII = ("solid t\nfacet normal 0 0 1\n outer loop\n  vertex 0 0 0\n  vertex 1 0 0\n"
             "  vertex 0 1 0\n endloop\nendfacet\nfacet normal 0 0 1\n outer loop\n"
             "  vertex 0 0 1\n  vertex 1 0 1\n  vertex 0 1 1\n endloop\nendfacet\nendsolid t\n")
OBJ = ("# t\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nvn 0 0 1\nf 1 2 3\nf 1/1/1 3/1/1 4/1/1\n"
       "f -4 -3 -1\n")
PLY = ("ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
       "property float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n"
       "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n3 0 2 3\n")
STL_BINARY = (b"\0" * 80 + struct.pack("<I", 2)
              + (struct.pack("<12fH", 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0)) * 2)
FOLDER = Path(tempfile.mkdtemp(prefix="acdm-fuzz-meshes-"))
atexit.register(shutil.rmtree, FOLDER, ignore_errors=True)  # one per xdist worker
_names = itertools.count()


def read_or_refuse(data: bytes, suffix: str) -> None:
    path = FOLDER / f"m{next(_names)}{suffix}"
    path.write_bytes(data)
    with time_limit(10.0):
        try:
            mesh = read_mesh(str(path))
        except CatalogError as error:
            assert str(error).startswith(str(path)) and len(str(error)) < 1200
            return
    assert mesh.faces.shape[1] == 3 and mesh.faces.shape[0] > 0
    assert np.isfinite(mesh.vertices).all()
    assert mesh.faces.min() >= 0 and mesh.faces.max() < len(mesh.vertices)


@fuzz(40)
@given(st.sampled_from([(STL_ASCII, ".stl"), (OBJ, ".obj"), (WRL, ".wrl"),
                        (PLY, ".ply")]).flatmap(
    lambda seed: st.tuples(edited_text(seed[0]), st.just(seed[1]))))
def test_edited_text_meshes(case: tuple[str, str]) -> None:
    text, suffix = case
    read_or_refuse(text.encode("utf-8", "surrogatepass"), suffix)


@fuzz(30)
@given(st.lists(st.tuples(st.integers(0, len(STL_BINARY) + 8), st.binary(max_size=8)),
                min_size=1, max_size=4))
def test_damaged_binary_stl(edits: list[tuple[int, bytes]]) -> None:
    data = STL_BINARY
    for where, piece in edits:
        data = data[:where] + piece + data[where + len(piece):]
    read_or_refuse(data, ".stl")


@fuzz(8)
@given(st.sampled_from(["stl-facets", "obj-vertices", "obj-faces", "wrl-points",
                        "wrl-index"]), st.integers(100_000, 600_000))
def test_mesh_floods(kind: str, count: int) -> None:
    """Long repetitions of one valid piece: refused when past a limit, read otherwise."""
    piece, head, tail, suffix = {
        "stl-facets": (STL_ASCII[8:88], "solid t\n", "endsolid t\n", ".stl"),
        "obj-vertices": ("v 0 0 0\n", "v 1 0 0\nv 0 1 0\n", "f 1 2 3\n", ".obj"),
        "obj-faces": ("f 1 2 3 1 2\n", "v 0 0 0\nv 1 0 0\nv 0 1 0\n", "", ".obj"),
        "wrl-points": ("0 0 0, ", WRL[:16] + "Shape { geometry IndexedFaceSet { coord "
                       "Coordinate { point [ 1 0 0, 0 1 0, ", "] } coordIndex [ 0 1 2 ] } }",
                       ".wrl"),
        "wrl-index": ("0 1 2 -1 ", WRL[:16] + "Shape { geometry IndexedFaceSet { coord "
                      "Coordinate { point [ 0 0 0, 1 0 0, 0 1 0 ] } coordIndex [ ", "] } }",
                      ".wrl"),
    }[kind]
    read_or_refuse((head + piece * count + tail).encode(), suffix)
