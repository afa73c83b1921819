"""Intermediate parse results: the statements of a text, before names are resolved.

The LALR parser builds these small frozen records while it parses (no recursion). They
carry character offsets into the source; :class:`LineMap` turns offsets into the
1-based line and column that errors and :class:`~acdm.algebra.ast.Span` use.
"""

from __future__ import annotations

from bisect import bisect_right
from collections.abc import Iterator
from dataclasses import dataclass
from typing import TypeAlias

from acdm.algebra.ast import Span

__all__ = ["LineMap", "Located", "Raw", "RawDef", "RawOp", "RawRef", "RawTerm", "iter_raw"]


@dataclass(frozen=True, slots=True)
class RawTerm:
    """A module term as written: ``kind`` is the letter, offsets are end-exclusive."""

    kind: str
    position: int | None
    surface: int | None
    start: int
    end: int


@dataclass(frozen=True, slots=True)
class RawRef:
    """A use of a named sub-expression."""

    name: str
    start: int
    end: int


@dataclass(frozen=True, slots=True)
class RawOp:
    """An operator applied to operands: ``op`` is ``serial``, ``cross`` or ``parallel``.

    ``start``/``end`` cover the operands and, for a parenthesised group, the parentheses.
    """

    op: str
    items: tuple[Raw, ...]
    start: int
    end: int


Raw: TypeAlias = RawTerm | RawRef | RawOp


@dataclass(frozen=True, slots=True)
class RawDef:
    """A definition statement ``name = body``; offsets are those of the name."""

    name: str
    start: int
    end: int
    body: Raw


def iter_raw(root: Raw) -> Iterator[Raw]:
    """Yield every node under ``root`` in pre-order, left to right (iterative)."""
    stack: list[Raw] = [root]
    while stack:
        node = stack.pop()
        yield node
        if isinstance(node, RawOp):
            stack.extend(reversed(node.items))


class Located(Exception):
    """Raised inside the parser callbacks; :func:`acdm.algebra.parser.parse` converts it."""

    def __init__(self, message: str, offset: int, text: str = "") -> None:
        super().__init__(message)
        self.message = message
        self.offset = offset
        self.text = text


class LineMap:
    """Offsets → 1-based (line, column), with lines as :meth:`str.splitlines` sees them.

    >>> LineMap("ab\\ncd").locate(4)
    (2, 2)
    """

    def __init__(self, text: str) -> None:
        starts: list[int] = []
        ends: list[int] = []
        offset = 0
        for line in text.splitlines(keepends=True):
            starts.append(offset)
            ends.append(offset + len(line.splitlines()[0]))
            offset += len(line)
        self._length = len(text)
        self._starts = starts or [0]
        self._ends = ends or [0]

    def locate(self, offset: int) -> tuple[int, int]:
        """Line and column (both 1-based) of the character at ``offset``.

        An offset on a line break (or past the end) maps to just after the line's text.
        """
        offset = max(0, min(offset, self._length))
        index = bisect_right(self._starts, offset) - 1
        return index + 1, min(offset, self._ends[index]) - self._starts[index] + 1

    def span(self, start: int, end: int) -> Span:
        """The :class:`Span` of the characters ``start`` to ``end`` (exclusive)."""
        line, column = self.locate(start)
        end_line, end_column = self.locate(end)
        return Span(line, column, end_line, end_column)
