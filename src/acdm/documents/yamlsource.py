"""Read user files (YAML or JSON) as plain data, remembering where every key was.

Files are read as *data*: the values are built straight from the YAML parser's events
(:mod:`acdm.documents.compose`), so no tag can construct an object, every limit is
checked while the file is read (a hostile file is refused at the first value over a
limit, not after it was read whole), and every key and list item gets its line and
column for error messages. Plain scalars are resolved with the YAML 1.2 core schema
(``yes``/``on`` stay strings, ``1e-3`` is a number, dates stay strings). The size of a
file is checked before it is parsed.

Refused, each with the file name, key path and line: malformed YAML or JSON,
duplicate keys, non-finite numbers (``.inf``, ``.nan``, ``1e999``), tags other than
the standard str/int/float/bool/null/seq/map ones, YAML merge keys (``<<``), more than
:data:`MAX_ALIASES` alias uses (the "billion laughs"), recursive aliases, nesting
deeper than :data:`MAX_DEPTH`, more than :data:`MAX_NODES` values, files over
:data:`MAX_BYTES`, and a top level that is not a mapping.

>>> doc = load_document("modules:\\n  Type4:\\n    kind: R\\n")
>>> doc.data
{'modules': {'Type4': {'kind': 'R'}}}
>>> doc.locate(("modules", "Type4", "kind")), doc.locate(("modules", "Type4", "mass"))
((3, 5), (2, 3))
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from acdm.documents.compose import MAX_ALIASES, MAX_DEPTH, MAX_NODES, compose_text
from acdm.documents.files import read_limited
from acdm.errors import FileError, quote

__all__ = ["MAX_ALIASES", "MAX_BYTES", "MAX_DEPTH", "MAX_NODES", "Document", "load_document"]

#: Largest file read (bytes); checked before anything is parsed.
MAX_BYTES = 10 * 2**20

KeyPath = tuple[str | int, ...]

_SUFFIXES = (".yaml", ".yml", ".json")


@dataclass(frozen=True)
class Document:
    """Data read from a file, with where each key or list item was.

    Attributes:
        data: The content: dicts, lists, str, int, float, bool, None.
        path: File name, ``"<string>"`` for YAML text, ``"<mapping>"`` for a mapping.
        locations: 1-based (line, column) of every key (for mapping entries) and of
            every list item, by key path from the root. Empty for a mapping.
    """

    data: object
    path: str
    locations: Mapping[KeyPath, tuple[int, int]] = field(default_factory=dict)

    def locate(self, key_path: Sequence[str | int]) -> tuple[int | None, int | None]:
        """Line and column (1-based) of the deepest known prefix of ``key_path``.

        Keys compare by their text, so ``2`` and ``"2"`` find the same entry.
        ``(None, None)`` when nothing is known (in-memory data, or the root).
        """
        by_text = {tuple(str(k) for k in path): loc for path, loc in self.locations.items()}
        for n in range(len(key_path), 0, -1):
            found = self.locations.get(tuple(key_path[:n]))
            if found is None:
                found = by_text.get(tuple(str(k) for k in key_path[:n]))
            if found is not None:
                return found
        return None, None


def _compose(text: str, path: str, error: type[FileError], json_mode: bool,
             infinite_keys: frozenset[str] = frozenset()) -> Document:
    data, locations = compose_text(text, path, error, json_mode, infinite_keys)
    return Document(data, path, locations)


def _kind(value: object) -> str:
    return "list" if isinstance(value, list) else type(value).__name__


def _position(text: str, offset: int) -> tuple[int, int]:
    before = text[:offset]
    return before.count("\n") + 1, offset - (before.rfind("\n") + 1) + 1


def _load_json(text: str, path: str, error: type[FileError],
               infinite_keys: frozenset[str] = frozenset()) -> Document:
    # Limits and locations (and located duplicate / non-finite errors) first, from the
    # streaming YAML composer: valid JSON with tabs as blanks is YAML, and a tab is one
    # column either way. Then the JSON reader decides what the data is.
    try:
        located = _compose(text.replace("\t", " "), path, error, json_mode=True,
                           infinite_keys=infinite_keys)
        locations = located.locations
        misplaced = False
    except FileError as exc:
        if not exc.message.startswith("invalid JSON"):
            raise  # a limit, or a duplicate / non-finite value, with its line
        locations = {}  # the YAML reader disagrees with the JSON one: no locations
        misplaced = bool(infinite_keys)
    problems: list[str] = []

    def pairs(items: list[tuple[str, Any]]) -> dict[str, Any]:
        result: dict[str, Any] = {}
        for key, value in items:
            if key in result:
                problems.append(f"duplicate key {quote(key)}")
            result[key] = value
        return result

    def constant(name: str) -> float:
        if name != "NaN" and infinite_keys:  # where it may be: checked by _compose above
            return -math.inf if name.startswith("-") else math.inf
        problems.append(f"non-finite number {name} is not allowed")
        return 0.0

    def number(literal: str) -> float:
        value = float(literal)
        if not math.isfinite(value):
            problems.append(f"non-finite number {quote(literal)} is not allowed")
        return value

    try:
        data = json.loads(text, object_pairs_hook=pairs, parse_constant=constant,
                          parse_float=number)
    except json.JSONDecodeError as exc:
        raise error(f"invalid JSON: {exc.msg}", path=path, line=exc.lineno,
                    column=exc.colno) from None
    except RecursionError:
        raise error("invalid JSON: nested too deeply", path=path) from None
    except ValueError as exc:  # e.g. an integer with too many digits
        raise error(f"invalid JSON: {str(exc)[:80]}", path=path) from None
    if misplaced and _misplaced_infinity(data, infinite_keys):
        problems.append("non-finite number Infinity is not allowed here")
    if problems:
        raise error(problems[0], path=path)
    if not isinstance(data, dict):
        raise error(f"the top level must be a mapping of keys to values, got a "
                    f"{_kind(data)}", path=path, line=1, column=1)
    if not locations:
        _check_size(data, path, error)
    return Document(data, path, locations)


def _misplaced_infinity(data: object, keys: frozenset[str], key: object = None) -> bool:
    """Whether an infinite number sits under a key not in ``keys`` (iterative walk)."""
    stack = [(data, key)]
    while stack:
        value, where = stack.pop()
        if isinstance(value, dict):
            stack.extend((v, k) for k, v in value.items())
        elif isinstance(value, list):
            stack.extend((v, where) for v in value)
        elif isinstance(value, float) and math.isinf(value) and where not in keys:
            return True
    return False


def _check_size(data: object, path: str, error: type[FileError]) -> None:
    """Apply the value and depth limits to data that the YAML composer could not read."""
    stack: list[tuple[object, int]] = [(data, 1)]
    nodes = 0
    while stack:
        value, depth = stack.pop()
        nodes += 1
        if nodes > MAX_NODES:
            raise error(f"more than {MAX_NODES} values", path=path)
        if depth > MAX_DEPTH:
            raise error(f"nested more than {MAX_DEPTH} levels deep", path=path)
        if isinstance(value, dict):
            nodes += len(value)  # the keys
            stack.extend((item, depth + 1) for item in value.values())
        elif isinstance(value, list):
            stack.extend((item, depth + 1) for item in value)


def _read(path: str, error: type[FileError]) -> str:
    raw = read_limited(path, MAX_BYTES, error=error)
    try:
        return raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        line = raw[:exc.start].count(b"\n") + 1
        raise error(f"not UTF-8 text (byte 0x{raw[exc.start]:02x} at offset {exc.start})",
                    path=path, line=line) from None


def load_document(
    source: str | os.PathLike[str] | Mapping[str, Any],
    *,
    error: type[FileError] = FileError,
    name: str | None = None,
    infinite_keys: frozenset[str] = frozenset(),
) -> Document:
    """Read ``source`` as data.

    Args:
        source: A path (an ``os.PathLike``, or a ``str`` without a newline that names
            an existing file or ends in ``.yaml``, ``.yml`` or ``.json``), read as
            UTF-8; a ``.json`` file is read as JSON, anything else as YAML. Otherwise a
            ``str`` with a newline or a ``':'`` (or a blank one) is YAML text. A
            ``Mapping`` is used as the data as it is (no locations).
        error: The :class:`~acdm.errors.FileError` subclass to raise.
        name: What to call the source in messages (default: the path, ``"<string>"``
            or ``"<mapping>"``).
        infinite_keys: For JSON files: keys whose value may be ``Infinity`` or
            ``-Infinity`` (read as ``±math.inf``; a CoBRA database's unlimited joint
            limits). ``NaN`` is refused everywhere.

    Returns:
        The document; its data is a ``dict`` (or the given mapping).

    Raises:
        FileError: (of class ``error``) with path, key path and line/column where
            known, for every problem listed in the module docstring, a missing file,
            or a string that is neither a path nor YAML text.

    >>> load_document("a: 1\\na: 2\\n").data
    Traceback (most recent call last):
    ...
    acdm.errors.FileError: <string>:2:1: a: duplicate key 'a' (first at line 1, again at line 2)
    """
    if isinstance(source, Mapping):
        return Document(source, name or "<mapping>", {})
    is_path = isinstance(source, os.PathLike)
    if is_path:
        source = os.fspath(source)
    if not isinstance(source, str):
        raise TypeError(f"expected a path, YAML text or a mapping, got {type(source).__name__}")
    is_path = is_path or ("\n" not in source and (
        source.lower().endswith(_SUFFIXES) or os.path.exists(source)))
    if is_path:
        path = name or source
        text = _read(source, error)
        if source.lower().endswith(".json"):
            return _load_json(text, path, error, infinite_keys)
        return _compose(text, path, error, json_mode=False)
    if "\n" in source or ":" in source or not source.strip():
        return _compose(source, name or "<string>", error, json_mode=False)
    raise error(f"file not found: {quote(source)} (give a .yaml, .yml or .json path, YAML "
                "text, or a mapping)", path=source[:200])
