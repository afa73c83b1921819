"""Bounded reading for the mesh formats: limits, line-aligned chunks, numbers.

A mesh file is read in chunks of :data:`CHUNK_BYTES` that end at a line break, so that
no reader holds more than one chunk of text besides the numbers it has kept; vertices
and triangles are counted per chunk and refused at the chunk that passes a limit
(:class:`Budget`), and numbers are parsed by numpy (``np.fromstring``, C speed), never
one Python ``float`` at a time.

>>> import io
>>> [(c, line) for c, line in chunks(io.BytesIO(b"a\\nb\\n"), 2)]
[(b'a\\n', 1), (b'b\\n', 2)]
>>> numbers(b" 1 2.5\\n-3e2 ", "t.stl", 1).tolist()
[1.0, 2.5, -300.0]
"""

from __future__ import annotations

import warnings
from collections.abc import Iterator
from typing import BinaryIO

import numpy as np
from numpy.typing import NDArray

from acdm.errors import CatalogError, quote

__all__ = ["CHUNK_BYTES", "MAX_MESH_BYTES", "MAX_TEXT_MESH_BYTES", "MAX_TRIANGLES",
           "MAX_VERTICES", "Budget", "check_text_size", "chunks", "numbers"]

#: Largest mesh file read (bytes).
MAX_MESH_BYTES = 64 * 2**20
#: Largest text mesh (ASCII STL, OBJ, VRML, ASCII PLY): parsing text costs about 20 ms
#: a megabyte, so this keeps any accepted text mesh under a second.
MAX_TEXT_MESH_BYTES = 32 * 2**20
#: Most triangles in one mesh (IMPROV's finest module mesh has 28,622).
MAX_TRIANGLES = 500_000
#: Most vertices in one mesh (an STL file repeats every corner: 3 per triangle).
MAX_VERTICES = 3 * MAX_TRIANGLES
#: Text read at a time.
CHUNK_BYTES = 4 * 2**20


def check_text_size(size: int, what: str, path: str) -> None:
    """Refuse a text mesh larger than :data:`MAX_TEXT_MESH_BYTES` (before it is read).

    Raises:
        CatalogError: the file is larger.
    """
    if size > MAX_TEXT_MESH_BYTES:
        raise CatalogError(f"{what} of {size} bytes, larger than the {MAX_TEXT_MESH_BYTES} "
                           "bytes acdm reads as text (a binary STL may have up to "
                           f"{MAX_MESH_BYTES})", path=path)


def chunks(stream: BinaryIO, size: int = CHUNK_BYTES) -> Iterator[tuple[bytes, int]]:
    """``(text, first line number)`` pieces of ``stream``, each ending at a line break
    (or the end), at most ``size`` bytes plus the rest of the line they end in."""
    line = 1
    while True:
        piece = stream.read(size)
        if not piece:
            return
        if not piece.endswith(b"\n"):
            piece += stream.readline()
        yield piece, line
        line += piece.count(b"\n")


def numbers(text: bytes, path: str, line: int) -> NDArray[np.float64]:
    """The whitespace-separated numbers of ``text`` (which starts at ``line``).

    Raises:
        CatalogError: a word that is not a number, at its line and column.
    """
    if not text.strip():
        return np.zeros(0)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        try:
            return np.fromstring(text, dtype=np.float64, sep=" ")
        except (ValueError, DeprecationWarning):
            pass
    for k, row in enumerate(text.split(b"\n")):
        column = 1
        for word in row.split():
            column = row.index(word, column - 1) + 1
            try:
                float(word)
            except ValueError:
                raise CatalogError(f"{quote(word.decode('utf-8', 'replace'))} is not a number",
                                   path=path, line=line + k, column=column) from None
    raise CatalogError("not a list of numbers", path=path, line=line)


class Budget:
    """Counts of a mesh being read, refused as soon as one passes its limit."""

    def __init__(self, path: str) -> None:
        self.path = path
        self.vertices = 0
        self.triangles = 0

    def add(self, vertices: int, triangles: int, line: int | None = None) -> None:
        """Count ``vertices`` and ``triangles`` more (read from about ``line``).

        Raises:
            CatalogError: more than :data:`MAX_VERTICES` or :data:`MAX_TRIANGLES`.
        """
        self.vertices += vertices
        self.triangles += triangles
        if self.triangles > MAX_TRIANGLES:
            raise CatalogError(f"the mesh has more than {MAX_TRIANGLES} triangles (refused "
                               "while reading)", path=self.path, line=line)
        if self.vertices > MAX_VERTICES:
            raise CatalogError(f"the mesh has more than {MAX_VERTICES} vertices (refused "
                               "while reading)", path=self.path, line=line)
