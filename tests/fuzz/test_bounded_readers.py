"""Issue 29: every reader is bounded while it reads — meshes, XML, special files.

Each flood is refused (or read) within a CPU-time bound and a traced-memory bound that
leave room for a loaded machine: the targets are 1 s and 200 MB, the assertions allow
3 s and 200 MB of Python and numpy allocations (tracemalloc).
"""

from __future__ import annotations

import functools
import os
import shutil
import signal
import struct
import time
import tracemalloc
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import acdm
from acdm.catalog import load_catalog
from acdm.catalog.mesh_text import MAX_TEXT_MESH_BYTES, MAX_TRIANGLES, MAX_VERTICES
from acdm.catalog.meshes import read_mesh
from acdm.documents import load_document
from acdm.documents.xml_safe import MAX_XML_ELEMENTS
from acdm.errors import CatalogError, FileError, RobotFileError, TableError, UrdfError
from acdm.io.dh_import import read_dh_table
from acdm.io.urdf_read import read_urdf
from tests.sets import IMPROV_DIR

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
CPU_SECONDS = 3.0
PEAK_BYTES = 200 * 2**20
FACET = (b"facet normal 0 0 1\n outer loop\n  vertex 0.1 0.2 0.3\n  vertex 1.5 0.25 0.5\n"
         b"  vertex 0.5 1.125 0.75\n endloop\nendfacet\n")
WRL_HEAD = b"#VRML V2.0 utf8\nShape { geometry IndexedFaceSet { coord Coordinate { point [ "


@contextmanager
def bounded() -> Iterator[None]:
    """Assert that the block takes at most CPU_SECONDS of CPU and PEAK_BYTES traced.

    The CPU is measured first, without tracemalloc (whose bookkeeping of every
    allocation would be counted as the reader's: 2-3x on the XML flood), and only this
    thread's (the readers run in the caller's thread); the memory in a second run of
    the block, traced. So a block must be repeatable."""
    start = time.thread_time()
    yield
    cpu = time.thread_time() - start
    assert cpu < CPU_SECONDS, f"{cpu:.2f} CPU s"


@contextmanager
def no_hang(seconds: int = 30) -> Iterator[None]:
    """Fail (instead of hanging the suite) when the block blocks for ``seconds`` of wall
    time: a reader that opens a FIFO nobody writes waits forever, and SIGALRM's
    exception interrupts that open (PEP 475)."""
    def stop(signum: int, frame: object) -> None:
        raise AssertionError(f"blocked for {seconds} s: the reader opened a FIFO")
    previous = signal.signal(signal.SIGALRM, stop)
    signal.alarm(seconds)
    try:
        yield
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, previous)


@contextmanager
def traced() -> Iterator[None]:
    """Assert that the block allocates at most PEAK_BYTES at its peak (tracemalloc)."""
    tracemalloc.start()
    try:
        yield
    finally:
        peak = tracemalloc.get_traced_memory()[1]
        tracemalloc.stop()
    assert peak < PEAK_BYTES, f"{peak / 2**20:.0f} MB"


def refused(read: Callable[[], Any], error: type[Exception], match: str) -> Exception:
    """The error of ``read``, which must refuse within CPU_SECONDS and PEAK_BYTES (each
    measured in a run of its own)."""
    with bounded(), pytest.raises(error, match=match):
        read()
    with traced(), pytest.raises(error, match=match) as info:
        read()
    return info.value


def test_a_wrl_coord_index_flood_is_refused_while_read(tmp_path: Path) -> None:
    path = tmp_path / "flood.wrl"  # refused at the chunk past 2 million numbers
    path.write_bytes(WRL_HEAD + b"0 0 0, 1 0 0, 0 1 0 ] } coordIndex [ "
                     + b"0,1,2,-1," * 600_000 + b"] } }\n")
    error = refused(lambda: read_mesh(str(path)), CatalogError, "refused while reading")
    assert "coordIndex" in str(error) and ":2:" in str(error)


def test_a_wrl_point_flood_is_refused_while_read(tmp_path: Path) -> None:
    path = tmp_path / "points.wrl"
    path.write_bytes(WRL_HEAD + b"0.125 0.5 0.75, " * 2_000_000
                     + b"] } coordIndex [ 0, 1, 2, -1 ] } }\n")
    refused(lambda: read_mesh(str(path)), CatalogError, "point list with more than")


def test_text_meshes_over_the_text_limit_are_refused_unread(tmp_path: Path) -> None:
    for name in ("big.wrl", "big.stl", "big.obj"):
        path = tmp_path / name
        with open(path, "wb") as stream:  # sparse: the size is all that counts
            stream.write(b"solid x\n" if name.endswith(".stl") else b"#VRML V2.0 utf8\n")
            stream.truncate(MAX_TEXT_MESH_BYTES + 1)
        refused(functools.partial(read_mesh, str(path)), CatalogError,
                "bytes acdm reads as text")


def test_an_ascii_stl_under_the_limit_is_read_within_bounds(tmp_path: Path) -> None:
    path = tmp_path / "big.stl"
    count = (MAX_TEXT_MESH_BYTES - 100) // len(FACET)
    path.write_bytes(b"solid big\n" + FACET * count + b"endsolid big\n")
    with bounded():
        mesh = read_mesh(str(path))
    with traced():
        read_mesh(str(path))
    assert mesh.faces.shape == (count, 3)
    assert np.allclose(mesh.vertices[:3], [[0.1, 0.2, 0.3], [1.5, 0.25, 0.5],
                                           [0.5, 1.125, 0.75]], atol=1e-7)


def test_binary_stl_counts_are_checked_before_reading(tmp_path: Path) -> None:
    lie = tmp_path / "lie.stl"
    lie.write_bytes(b"\0" * 80 + struct.pack("<I", 10**9) + b"\0" * 500)
    refused(lambda: read_mesh(str(lie)), CatalogError, "not an STL file")
    many = tmp_path / "many.stl"
    count = MAX_TRIANGLES + 1
    with open(many, "wb") as stream:
        stream.write(b"\0" * 80 + struct.pack("<I", count))
        stream.truncate(84 + 50 * count)
    refused(lambda: read_mesh(str(many)), CatalogError, f"more than {MAX_TRIANGLES} tri")


def test_ply_header_counts_are_checked_before_reading(tmp_path: Path) -> None:
    path = tmp_path / "many.ply"
    path.write_bytes(b"ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty "
                     b"float x\nelement face 99999999999\nproperty list uchar int "
                     b"vertex_indices\nend_header\n" + b"\0" * 1000)
    refused(lambda: read_mesh(str(path)), CatalogError, f"more than {MAX_TRIANGLES} tri")


def test_an_ascii_ply_at_the_limits_is_read_within_bounds(tmp_path: Path) -> None:
    vertices, faces = MAX_VERTICES - 1000, MAX_TRIANGLES - 1000
    path = tmp_path / "big.ply"
    path.write_bytes(b"ply\nformat ascii 1.0\nelement vertex %d\nproperty float x\nproperty "
                     b"float y\nproperty float z\nelement face %d\nproperty list uchar int "
                     b"vertex_indices\nend_header\n" % (vertices, faces)
                     + b"0.125 0.5 0.75\n" * vertices + b"3 0 1 2\n" * faces)
    with bounded():
        mesh = read_mesh(str(path))
    with traced():
        read_mesh(str(path))
    assert mesh.vertices.shape == (vertices, 3) and mesh.faces.shape == (faces, 3)


def test_an_obj_face_flood_is_refused_while_read(tmp_path: Path) -> None:
    path = tmp_path / "faces.obj"
    path.write_bytes(b"v 0 0 0\nv 1 0 0\nv 0 1 0\n"  # 3 triangles a line
                     + b"f 1 2 3 1 2\n" * (MAX_TRIANGLES // 3 + 10))
    error = refused(lambda: read_mesh(str(path)), CatalogError, "triangles")
    assert isinstance(error, CatalogError) and error.line is not None


def test_a_module_set_with_a_flooded_collision_mesh_is_refused(tmp_path: Path) -> None:
    """The issue's repro: IMPROV with a flooded convex decomposition, `acdm check`."""
    shutil.copytree(IMPROV_DIR, tmp_path / "modules" / "improv")
    (tmp_path / "improv-6dof.yaml").write_text(  # the copy, not the shipped set
        (EXAMPLES / "improv-6dof.yaml").read_text(encoding="utf-8").replace(
            "acdm:improv", "modules/improv/modules.json"), encoding="utf-8")
    wrl = tmp_path / "modules/improv/STLfiles/convexDecompose/L11.stl.wrl"
    wrl.write_bytes(WRL_HEAD + b"0 0 0, 1 0 0, 0 1 0 ] } coordIndex [ "
                    + b"0, 1, 2, -1, " * 600_000 + b"] } }\n")
    error = refused(lambda: acdm.load(tmp_path / "improv-6dof.yaml"), CatalogError,
                    "coordIndex with more than")
    assert "L11.stl.wrl" in str(error)


def test_an_xml_element_flood_is_refused_while_parsed(tmp_path: Path) -> None:
    path = tmp_path / "flood.urdf"
    path.write_bytes(b'<robot name="m"><link name="base"/>' + b"<a/>" * 1_000_000
                     + b"</robot>")
    error = refused(lambda: read_urdf(path), UrdfError, f"more than {MAX_XML_ELEMENTS}")
    assert isinstance(error, UrdfError) and error.line == 1 and error.column is not None


@pytest.mark.parametrize("read", [
    lambda p: load_document(p / "f.yaml"),
    lambda p: load_catalog(p / "f.yaml"),
    lambda p: acdm.load(p / "f.yaml"),
    lambda p: read_urdf(p / "f.urdf"),
    lambda p: read_dh_table(p / "f.csv"),
])
def test_fifos_are_refused_before_reading(tmp_path: Path, read: Callable[[Path], Any]
                                          ) -> None:
    for name in ("f.yaml", "f.urdf", "f.csv"):
        os.mkfifo(tmp_path / name)  # nobody writes: a reader that opens it would block
    with no_hang(), bounded(), pytest.raises((FileError, TableError),
                                             match="not a regular file"):
        read(tmp_path)


def test_a_fifo_named_as_a_catalog_or_a_mesh_is_refused(tmp_path: Path) -> None:
    os.mkfifo(tmp_path / "modules.yaml")
    robot = tmp_path / "robot.yaml"
    robot.write_text("name: r\ncatalogs: [modules.yaml]\nexpression: R1\n"
                     "modules: {R1: {type: revolute}}\n")
    with no_hang(), bounded(), pytest.raises(RobotFileError, match="not a regular file"):
        acdm.load(robot)
    shutil.copytree(IMPROV_DIR, tmp_path / "improv")
    mesh = tmp_path / "improv/STLfiles/L11.stl"
    mesh.unlink()
    os.mkfifo(mesh)
    with no_hang(), bounded(), pytest.raises(CatalogError, match="not a regular file"):
        load_catalog(tmp_path / "improv" / "modules.json")


def test_names_too_long_for_the_system_are_located_errors(tmp_path: Path) -> None:
    robot = tmp_path / "robot.yaml"
    robot.write_text(f"name: r\ncatalogs: [{'a' * 300}.yaml]\nexpression: R1\n"
                     "modules: {R1: {type: revolute}}\n")
    with pytest.raises(RobotFileError, match="too long") as info:
        acdm.load(robot)
    assert info.value.line == 2 and len(str(info.value)) < 400
    with pytest.raises(FileError, match="longer than the system allows") as again:
        load_document(tmp_path / ("b" * 300 + ".yaml"))
    assert len(str(again.value)) < 400
