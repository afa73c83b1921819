"""Read user files (YAML or JSON) as plain data, remembering where every key was.

Files are read as *data*: the YAML is composed into nodes with PyYAML's safe
composer and the nodes are converted here, so no tag can construct an object, and
every key and list item gets its line and column for error messages. Plain scalars
are resolved with the YAML 1.2 core schema (``yes``/``on`` stay strings, ``1e-3`` is
a number, dates stay strings).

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
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, NoReturn

import yaml
from yaml.nodes import MappingNode, Node, ScalarNode, SequenceNode

from acdm.errors import FileError

__all__ = ["MAX_ALIASES", "MAX_BYTES", "MAX_DEPTH", "MAX_NODES", "Document", "load_document"]

#: Deepest nesting of mappings and lists in a file.
MAX_DEPTH = 64
#: Most alias uses (``*name``) a YAML file may contain.
MAX_ALIASES = 100
#: Most values (scalars, lists, mappings, counting alias expansions) in one file.
MAX_NODES = 100_000
#: Largest file read (bytes).
MAX_BYTES = 10 * 2**20

KeyPath = tuple[str | int, ...]

_TAG = "tag:yaml.org,2002:"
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


class _Limit(Exception):
    def __init__(self, message: str, mark: Any) -> None:
        super().__init__(message)
        self.message = message
        self.mark = mark


class _Loader(yaml.SafeLoader):
    """The safe composer with YAML 1.2 core-schema scalars and limits."""

    yaml_implicit_resolvers: dict[Any, Any] = {}  # noqa: RUF012 - PyYAML's class registry

    def __init__(self, stream: str) -> None:
        super().__init__(stream)
        self._depth = 0
        self._aliases = 0

    def _next_mark(self) -> Any:
        return self.peek_event().start_mark  # type: ignore[no-untyped-call]

    def compose_node(self, parent: Node | None, index: Any) -> Node | None:
        if self.check_event(yaml.AliasEvent):
            self._aliases += 1
            if self._aliases > MAX_ALIASES:
                raise _Limit(f"more than {MAX_ALIASES} YAML aliases", self._next_mark())
        self._depth += 1
        try:
            if self._depth > MAX_DEPTH:
                raise _Limit(f"nested more than {MAX_DEPTH} levels deep", self._next_mark())
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1


for _tag, _regexp, _first in (
    ("null", r"^(?:~|null|Null|NULL|)$", ["~", "n", "N", ""]),
    ("bool", r"^(?:true|True|TRUE|false|False|FALSE)$", list("tTfF")),
    ("int", r"^(?:[-+]?[0-9]+|0o[0-7]+|0x[0-9a-fA-F]+)$", list("-+0123456789")),
    ("float", r"^(?:[-+]?(?:\.[0-9]+|[0-9]+(?:\.[0-9]*)?)(?:[eE][-+]?[0-9]+)?"
              r"|[-+]?\.(?:inf|Inf|INF)|\.(?:nan|NaN|NAN))$", list("-+0123456789.")),
):
    _Loader.add_implicit_resolver(_TAG + _tag, re.compile(_regexp), _first)


def _mark(node_or_mark: Any) -> tuple[int, int]:
    mark = getattr(node_or_mark, "start_mark", node_or_mark)
    return mark.line + 1, mark.column + 1


class _Converter:
    """Nodes to data; records locations; enforces the limits (depth bounded)."""

    def __init__(self, path: str, error: type[FileError], json_mode: bool,
                 infinite_keys: frozenset[str] = frozenset()) -> None:
        self.path = path
        self.error = error
        self.infinite_keys = infinite_keys
        self.json_mode = json_mode
        self.locations: dict[KeyPath, tuple[int, int]] = {}
        self.nodes = 0
        self.active: set[int] = set()

    def fail(self, message: str, key_path: KeyPath, node: Any) -> NoReturn:
        line, column = _mark(node)
        raise self.error(message, path=self.path, key_path=key_path, line=line, column=column)

    def convert(self, node: Node, key_path: KeyPath, depth: int) -> object:
        self.nodes += 1
        if self.nodes > MAX_NODES:
            self.fail(f"more than {MAX_NODES} values (aliases count as copies)", key_path, node)
        if depth > MAX_DEPTH:
            self.fail(f"nested more than {MAX_DEPTH} levels deep", key_path, node)
        if isinstance(node, ScalarNode):
            return self.scalar(node, key_path)
        if id(node) in self.active:
            self.fail("recursive YAML alias (a value that contains itself)", key_path, node)
        self.active.add(id(node))
        try:
            if isinstance(node, SequenceNode) and node.tag == _TAG + "seq":
                items = []
                for i, item in enumerate(node.value):
                    self.locations.setdefault((*key_path, i), _mark(item))
                    items.append(self.convert(item, (*key_path, i), depth + 1))
                return items
            if isinstance(node, MappingNode) and node.tag == _TAG + "map":
                return self.mapping(node, key_path, depth)
            self.fail(f"YAML tag {_short(node.tag)!r} is not allowed; use plain lists and mappings",
                      key_path, node)
        finally:
            self.active.discard(id(node))

    def mapping(self, node: MappingNode, key_path: KeyPath, depth: int) -> dict[object, object]:
        result: dict[object, object] = {}
        seen: dict[str, tuple[int, int]] = {}
        for key_node, value_node in node.value:
            if not isinstance(key_node, ScalarNode):
                self.fail("a key must be a plain string or integer, not a list or mapping",
                          key_path, key_node)
            if key_node.tag == _TAG + "merge" or (key_node.value == "<<" and not key_node.style):
                self.fail("YAML merge keys ('<<') are not supported; write the keys out",
                          key_path, key_node)
            key = self.scalar(key_node, key_path)
            if isinstance(key, bool) or not isinstance(key, str | int):
                self.fail(f"a key must be a string or an integer, got {key_node.value!r}",
                          key_path, key_node)
            here = _mark(key_node)
            if str(key) in seen:
                first = seen[str(key)]
                where = (f"line {first[0]}, again at line {here[0]}" if first[0] != here[0] else
                         f"line {first[0]} column {first[1]}, again at column {here[1]}")
                self.fail(f"duplicate key {key!r} (first at {where})", (*key_path, key),
                          key_node)
            seen[str(key)] = here
            self.locations.setdefault((*key_path, key), _mark(key_node))
            result[key] = self.convert(value_node, (*key_path, key), depth + 1)
        return result

    def scalar(self, node: ScalarNode, key_path: KeyPath) -> object:
        tag, text = node.tag, node.value
        if tag == _TAG + "str":
            if self.json_mode and not node.style and text in ("NaN", "Infinity", "-Infinity"):
                if text != "NaN" and key_path and key_path[-1] in self.infinite_keys:
                    return -math.inf if text.startswith("-") else math.inf
                self.fail(f"non-finite number {text} is not allowed", key_path, node)
            return text
        if tag == _TAG + "null":
            return None
        if tag == _TAG + "bool" and text.lower() in ("true", "false"):
            return text.lower() == "true"
        if tag not in (_TAG + "int", _TAG + "float"):
            self.fail(f"YAML tag {_short(tag)!r} is not allowed here; valid scalars are "
                      "strings, numbers, true/false and null", key_path, node)
        body = text.lstrip("+-")
        try:
            if tag == _TAG + "int":
                base = {"0x": 16, "0o": 8}.get(body[:2].lower(), 10)
                value = int(body[2:] if base != 10 else body, base)
                return -value if text.startswith("-") else value
            number = math.nan if body.lower() in (".inf", ".nan") else float(text)
        except ValueError as exc:
            problem = f"cannot read {text[:40]!r} as {_short(tag)}: {exc}"
        else:
            if math.isfinite(number):
                return number
            problem = f"non-finite number {text!r} is not allowed; write a finite number"
        self.fail(problem, key_path, node)


def _compose(text: str, path: str, error: type[FileError], json_mode: bool,
             infinite_keys: frozenset[str] = frozenset()) -> Document:
    loader: _Loader | None = None
    try:
        loader = _Loader(text)
        root = loader.get_single_node()
    except _Limit as exc:
        line, column = _mark(exc.mark)
        raise error(exc.message, path=path, line=line, column=column) from None
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line, column = _mark(mark) if mark is not None else (1, 1)
        problem = " ".join(p for p in (exc.context, exc.problem) if p)
        raise error(f"invalid {'JSON' if json_mode else 'YAML'}: {problem}", path=path,
                    line=line, column=column) from None
    except yaml.reader.ReaderError as exc:
        line, column = _position(text, exc.position)
        raise error(f"character {chr(exc.character)!r} is not allowed in YAML", path=path,
                    line=line, column=column) from None
    except yaml.YAMLError as exc:  # pragma: no cover - every PyYAML error is one of the above
        raise error(f"invalid YAML: {exc}", path=path) from None
    finally:
        if loader is not None:
            loader.dispose()
    if root is None:
        raise error("the file is empty; expected a mapping of keys to values", path=path)
    converter = _Converter(path, error, json_mode, infinite_keys)
    data = converter.convert(root, (), 0)
    if not isinstance(data, dict):
        raise error(f"the top level must be a mapping of keys to values, got a "
                    f"{_kind(data)}", path=path, line=_mark(root)[0], column=1)
    return Document(data, path, converter.locations)


def _short(tag: str) -> str:
    return "!!" + tag.removeprefix(_TAG) if tag.startswith(_TAG) else tag


def _kind(value: object) -> str:
    return "list" if isinstance(value, list) else type(value).__name__


def _position(text: str, offset: int) -> tuple[int, int]:
    before = text[:offset]
    return before.count("\n") + 1, offset - (before.rfind("\n") + 1) + 1


def _load_json(text: str, path: str, error: type[FileError],
               infinite_keys: frozenset[str] = frozenset()) -> Document:
    problems: list[str] = []

    def pairs(items: list[tuple[str, Any]]) -> dict[str, Any]:
        result: dict[str, Any] = {}
        for key, value in items:
            if key in result:
                problems.append(f"duplicate key {key!r}")
            result[key] = value
        return result

    def constant(name: str) -> float:
        if name != "NaN" and infinite_keys:  # where it may be: checked by _compose below
            return -math.inf if name.startswith("-") else math.inf
        problems.append(f"non-finite number {name} is not allowed")
        return 0.0

    def number(literal: str) -> float:
        value = float(literal)
        if not math.isfinite(value):
            problems.append(f"non-finite number {literal!r} is not allowed")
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
        raise error(f"invalid JSON: {exc}", path=path) from None
    # Locations (and located duplicate / non-finite errors) from the YAML composer:
    # valid JSON with tabs as blanks is YAML, and a tab is one column either way.
    try:
        located = _compose(text.replace("\t", " "), path, error, json_mode=True,
                           infinite_keys=infinite_keys)
        locations = located.locations
    except FileError as exc:
        if not exc.message.startswith("invalid JSON"):
            raise  # a limit, or a duplicate / non-finite value, now with its line
        locations = {}  # the YAML reader disagrees with the JSON one: no locations
        if infinite_keys and _misplaced_infinity(data, infinite_keys):
            problems.append("non-finite number Infinity is not allowed here")
    if problems:
        raise error(problems[0], path=path)
    if not isinstance(data, dict):
        raise error(f"the top level must be a mapping of keys to values, got a "
                    f"{_kind(data)}", path=path, line=1, column=1)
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


def _read(path: str, error: type[FileError]) -> str:
    try:
        with open(path, "rb") as stream:
            raw = stream.read(MAX_BYTES + 1)
    except FileNotFoundError:
        raise error(f"file not found: {path!r}", path=path) from None
    except IsADirectoryError:
        raise error(f"is a directory, not a file: {path!r}", path=path) from None
    except OSError as exc:
        raise error(f"cannot read the file: {exc.strerror or exc}", path=path) from None
    if len(raw) > MAX_BYTES:
        raise error(f"file larger than {MAX_BYTES} bytes", path=path)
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
    raise error(f"file not found: {source!r} (give a .yaml, .yml or .json path, YAML "
                "text, or a mapping)", path=source[:200])
