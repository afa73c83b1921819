"""YAML text to data in one pass over the parser's events, with every limit checked as
the events arrive.

PyYAML's own composer builds the whole node tree before anything can be counted: a
hostile file of a few megabytes (one long list) used to take minutes and gigabytes
before its size was refused. Here the data is built straight from the event stream of
PyYAML's parser (libyaml's C parser where PyYAML has it, else the pure-Python one), and
the counts of values, aliases and depth are checked at each event, so a file is refused
at the first value over a limit, in time and memory proportional to that limit.
Hand-written because PyYAML offers no composer with limits; the parser, scanner and
reader remain PyYAML's.

Scalars are resolved with the YAML 1.2 core schema (``yes``/``on`` stay strings, ``1e-3``
is a number, dates stay strings); tags other than the standard str/int/float/bool/null/
seq/map ones are refused, and so are merge keys, recursive and undefined aliases,
non-finite numbers and non-scalar keys. An alias is a copy of its anchored value and
counts as that many values.

>>> data, where = compose_text("a: &x [1, 2]\\nb: *x\\n", "<string>", FileError)
>>> data
{'a': [1, 2], 'b': [1, 2]}
>>> where[("b",)], where[("b", 1)]  # the alias's copy is located at the anchored value
((2, 1), (1, 11))
"""

from __future__ import annotations

import copy
import math
import re
from dataclasses import dataclass, field
from typing import Any, NoReturn

import yaml
from yaml import events as ev

from acdm.errors import FileError, quote

__all__ = ["MAX_ALIASES", "MAX_DEPTH", "MAX_NODES", "compose_text"]

#: Deepest nesting of mappings and lists in a file.
MAX_DEPTH = 64
#: Most alias uses (``*name``) a YAML file may contain.
MAX_ALIASES = 100
#: Most values (scalars, keys, lists, mappings, counting alias expansions) in one file.
MAX_NODES = 100_000

KeyPath = tuple[str | int, ...]
Locations = dict[KeyPath, tuple[int, int]]

_TAG = "tag:yaml.org,2002:"
_NULL = re.compile(r"(?:~|null|Null|NULL|)\Z")
_BOOL = re.compile(r"(?:true|True|TRUE|false|False|FALSE)\Z")
_INT = re.compile(r"(?:[-+]?[0-9]+|0o[0-7]+|0x[0-9a-fA-F]+)\Z")
_FLOAT = re.compile(r"(?:[-+]?(?:\.[0-9]+|[0-9]+(?:\.[0-9]*)?)(?:[eE][-+]?[0-9]+)?"
                    r"|[-+]?\.(?:inf|Inf|INF)|\.(?:nan|NaN|NAN))\Z")


class _PythonEvents(yaml.reader.Reader, yaml.scanner.Scanner, yaml.parser.Parser):
    """PyYAML's pure-Python reader, scanner and parser: events, nothing built."""

    def __init__(self, text: str) -> None:
        yaml.reader.Reader.__init__(self, text)
        yaml.scanner.Scanner.__init__(self)
        yaml.parser.Parser.__init__(self)


def _event_source() -> type[Any]:
    """libyaml's parser (C, about 20 times faster) where PyYAML was built with it."""
    try:
        from yaml._yaml import CParser
    except ImportError:  # pragma: no cover - PyYAML without libyaml
        return _PythonEvents
    return CParser


_EVENTS = _event_source()


def _mark(event: Any) -> tuple[int, int]:
    mark = event.start_mark
    return mark.line + 1, mark.column + 1


def _short(tag: str) -> str:
    return "!!" + tag.removeprefix(_TAG) if tag.startswith(_TAG) else tag


@dataclass
class _Open:
    """A list or mapping being built: its value, path, depth and (for mappings) the
    pending key and the keys seen so far."""

    value: list[object] | dict[object, object]
    path: KeyPath
    depth: int
    anchor: str | None
    first_location: int
    first_node: int
    key: object = None
    has_key: bool = False
    seen: dict[str, tuple[int, int]] = field(default_factory=dict)


@dataclass(frozen=True)
class _Anchored:
    value: object
    nodes: int
    height: int
    locations: tuple[tuple[KeyPath, tuple[int, int]], ...]


class _Composer:
    def __init__(self, path: str, error: type[FileError], json_mode: bool,
                 infinite_keys: frozenset[str] = frozenset()) -> None:
        self.path = path
        self.error = error
        self.json_mode = json_mode
        self.infinite_keys = infinite_keys
        self.located: list[tuple[KeyPath, tuple[int, int]]] = []
        self.nodes = 0
        self.aliases = 0
        self.anchors: dict[str, _Anchored] = {}
        self.open_anchors: set[str] = set()
        self.stack: list[_Open] = []
        self.heights: list[int] = []  # height of the subtree last closed at each level
        self.root: object = None
        self.done = False

    def fail(self, message: str, key_path: KeyPath, event: Any) -> NoReturn:
        line, column = _mark(event)
        raise self.error(message, path=self.path, key_path=key_path, line=line, column=column)

    # ------------------------------------------------------------------ placing values
    def slot(self, event: Any) -> tuple[KeyPath, int, bool]:
        """Where the value of ``event`` goes: its key path, depth, and whether it is a key."""
        if not self.stack:
            if self.done:
                self.fail("invalid YAML: expected a single document in the stream, but found "
                          "another document", (), event)
            return (), 1, False
        top = self.stack[-1]
        if isinstance(top.value, list):
            path = (*top.path, len(top.value))
            self.located.append((path, _mark(event)))
            return path, top.depth + 1, False
        if not top.has_key:
            return top.path, top.depth + 1, True
        return (*top.path, top.key), top.depth + 1, False  # type: ignore[arg-type]

    def count(self, nodes: int, depth: int, key_path: KeyPath, event: Any) -> None:
        self.nodes += nodes
        if self.nodes > MAX_NODES:
            self.fail(f"more than {MAX_NODES} values (aliases count as copies)", key_path, event)
        if depth > MAX_DEPTH:
            self.fail(f"nested more than {MAX_DEPTH} levels deep", key_path, event)

    def place(self, value: object, event: Any, is_key: bool, key_path: KeyPath) -> None:
        if not self.stack:
            self.root = value
            self.done = True
            return
        top = self.stack[-1]
        if isinstance(top.value, list):
            top.value.append(value)
        elif is_key:
            self.add_key(top, value, event)
        else:
            top.value[top.key] = value
            top.has_key = False

    def add_key(self, top: _Open, key: object, event: Any) -> None:
        if isinstance(key, bool) or not isinstance(key, str | int):
            self.fail(f"a key must be a string or an integer, got {quote(key)}", top.path,
                      event)
        here = _mark(event)
        if str(key) in top.seen:
            first = top.seen[str(key)]
            where = (f"line {first[0]}, again at line {here[0]}" if first[0] != here[0] else
                     f"line {first[0]} column {first[1]}, again at column {here[1]}")
            self.fail(f"duplicate key {quote(key)} (first at {where})", (*top.path, key),
                      event)
        top.seen[str(key)] = here
        top.key, top.has_key = key, True
        self.located.append(((*top.path, key), here))

    # ------------------------------------------------------------------ events
    def feed(self, event: Any) -> None:
        if isinstance(event, ev.ScalarEvent):
            self.scalar_event(event)
        elif isinstance(event, ev.SequenceStartEvent | ev.MappingStartEvent):
            self.start(event)
        elif isinstance(event, ev.SequenceEndEvent | ev.MappingEndEvent):
            self.end()
        elif isinstance(event, ev.AliasEvent):
            self.alias(event)
        elif isinstance(event, ev.DocumentStartEvent) and self.done:
            self.fail("invalid YAML: expected a single document in the stream, but found "
                      "another document", (), event)

    def scalar_event(self, event: Any) -> None:
        key_path, depth, is_key = self.slot(event)
        self.count(1, depth, key_path, event)
        if is_key and event.style in (None, "") and event.value == "<<":
            self.fail("YAML merge keys ('<<') are not supported; write the keys out",
                      key_path, event)
        value = self.scalar(event, key_path)
        if self.heights:
            self.heights[-1] = max(self.heights[-1], 1)
        if not self.stack and not isinstance(value, dict):
            self.fail(f"the top level must be a mapping of keys to values, got a "
                      f"{type(value).__name__}", (), event)
        if event.anchor is not None:
            self.anchors[event.anchor] = _Anchored(value, 1, 1, ())
        self.place(value, event, is_key, key_path)

    def start(self, event: Any) -> None:
        key_path, depth, is_key = self.slot(event)
        is_list = isinstance(event, ev.SequenceStartEvent)
        if is_key:
            self.fail("a key must be a plain string or integer, not a list or mapping",
                      key_path, event)
        self.count(1, depth, key_path, event)
        tag = event.tag
        if tag not in (None, "!", _TAG + ("seq" if is_list else "map")):
            self.fail(f"YAML tag {quote(_short(tag))} is not allowed; use plain lists and mappings",
                      key_path, event)
        if not self.stack and is_list:
            self.fail("the top level must be a mapping of keys to values, got a list", (),
                      event)
        if event.anchor is not None:
            self.open_anchors.add(event.anchor)
        self.stack.append(_Open([] if is_list else {}, key_path, depth, event.anchor,
                                len(self.located), self.nodes - 1))
        self.heights.append(0)

    def end(self) -> None:
        top = self.stack.pop()
        height = self.heights.pop() + 1
        if self.heights:
            self.heights[-1] = max(self.heights[-1], height)
        if top.anchor is not None:
            self.open_anchors.discard(top.anchor)
            prefix = len(top.path)
            inner = tuple((p[prefix:], loc) for p, loc in self.located[top.first_location:])
            self.anchors[top.anchor] = _Anchored(top.value, self.nodes - top.first_node,
                                                 height, inner)
        if not self.stack:
            self.root, self.done = top.value, True
        else:
            parent = self.stack[-1]
            if isinstance(parent.value, list):
                parent.value.append(top.value)
            else:
                parent.value[parent.key] = top.value
                parent.has_key = False

    def alias(self, event: Any) -> None:
        key_path, depth, is_key = self.slot(event)
        self.aliases += 1
        if self.aliases > MAX_ALIASES:
            self.fail(f"more than {MAX_ALIASES} YAML aliases", key_path, event)
        if event.anchor in self.open_anchors:
            self.fail("recursive YAML alias (a value that contains itself)", key_path, event)
        anchored = self.anchors.get(event.anchor)
        if anchored is None:
            self.fail(f"invalid YAML: found undefined alias {quote(event.anchor)}",
                      key_path, event)
        self.count(anchored.nodes, depth + anchored.height - 1, key_path, event)
        if is_key and not isinstance(anchored.value, str | int):
            self.fail("a key must be a plain string or integer, not a list or mapping",
                      key_path, event)
        if self.heights:
            self.heights[-1] = max(self.heights[-1], anchored.height)
        self.located.extend(((*key_path, *p), loc) for p, loc in anchored.locations)
        self.place(copy.deepcopy(anchored.value), event, is_key, key_path)

    def scalar(self, event: Any, key_path: KeyPath) -> object:
        tag, text = event.tag, event.value
        if tag in (None, "!"):
            if tag is not None or not event.implicit[0]:
                return self.plain_string(text, event, key_path)
            tag = _resolve(text)
        if tag == _TAG + "str":
            return self.plain_string(text, event, key_path) if event.style in (None, "") \
                else text
        if tag == _TAG + "null":
            return None
        if tag == _TAG + "bool" and text.lower() in ("true", "false"):
            return text.lower() == "true"
        if tag not in (_TAG + "int", _TAG + "float"):
            self.fail(f"YAML tag {quote(_short(tag))} is not allowed here; valid scalars are "
                      "strings, numbers, true/false and null", key_path, event)
        body = text.lstrip("+-")
        try:
            if tag == _TAG + "int":
                base = {"0x": 16, "0o": 8}.get(body[:2].lower(), 10)
                value = int(body[2:] if base != 10 else body, base)
                return -value if text.startswith("-") else value
            number = math.nan if body.lower() in (".inf", ".nan") else float(text)
        except ValueError as exc:
            problem = f"cannot read {quote(text)} as {_short(tag)}: {quote(str(exc), 80)}"
        else:
            if math.isfinite(number):
                return number
            problem = f"non-finite number {quote(text)} is not allowed; write a finite number"
        self.fail(problem, key_path, event)

    def plain_string(self, text: str, event: Any, key_path: KeyPath) -> str | float:
        if self.json_mode and event.style in (None, "") and text in (
                "NaN", "Infinity", "-Infinity"):
            if text != "NaN" and key_path and key_path[-1] in self.infinite_keys:
                return -math.inf if text.startswith("-") else math.inf
            self.fail(f"non-finite number {text} is not allowed", key_path, event)
        return text


def _resolve(text: str) -> str:
    for name, pattern in (("null", _NULL), ("bool", _BOOL), ("int", _INT), ("float", _FLOAT)):
        if pattern.match(text):
            return _TAG + name
    return _TAG + "str"


def _position(text: str, offset: int) -> tuple[int, int]:
    before = text[:offset]
    return before.count("\n") + 1, offset - (before.rfind("\n") + 1) + 1


def compose_text(text: str, path: str, error: type[FileError], json_mode: bool = False,
                 infinite_keys: frozenset[str] = frozenset()
                 ) -> tuple[dict[object, object], Locations]:
    """Read the YAML ``text`` as data and the 1-based (line, column) of every key and list
    item by key path.

    Args:
        text: The YAML (or JSON) text.
        path: What to call the source in messages.
        error: The :class:`~acdm.errors.FileError` subclass to raise.
        json_mode: Refuse the bare words ``NaN``, ``Infinity`` and ``-Infinity`` (the
            text is JSON read for its locations), except ``±Infinity`` as the value of a
            key in ``infinite_keys``.
        infinite_keys: See ``json_mode``.

    Returns:
        The top-level mapping and the locations.

    Raises:
        FileError: (of class ``error``) with key path, line and column, for malformed
            YAML and for each refusal listed in the module docstring.
    """
    composer = _Composer(path, error, json_mode, infinite_keys)
    parser: Any = None
    try:
        parser = _EVENTS(text)
        while parser.check_event():
            composer.feed(parser.get_event())
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line, column = (mark.line + 1, mark.column + 1) if mark is not None else (1, 1)
        problem = " ".join(p for p in (exc.context, exc.problem) if p)
        if "maximum nesting depth" in problem:  # libyaml's own cap (1000) met first
            raise error(f"nested more than {MAX_DEPTH} levels deep", path=path, line=line,
                        column=column) from None
        raise error(f"invalid {'JSON' if json_mode else 'YAML'}: {problem}", path=path,
                    line=line, column=column) from None
    except yaml.reader.ReaderError as exc:
        line, column = _position(text, exc.position)
        raise error(f"character {quote(chr(exc.character))} is not allowed in YAML", path=path,
                    line=line, column=column) from None
    except UnicodeEncodeError as exc:  # a lone surrogate in a str given as YAML text
        line, column = _position(text, exc.start)
        raise error(f"character {quote(text[exc.start])} is not allowed in YAML", path=path,
                    line=line, column=column) from None
    except yaml.YAMLError as exc:  # pragma: no cover - every PyYAML error is one of the above
        raise error(f"invalid YAML: {quote(str(exc), 200)}", path=path) from None
    finally:
        if parser is not None and hasattr(parser, "dispose"):
            parser.dispose()
    if not composer.done or composer.root is None:
        raise error("the file is empty; expected a mapping of keys to values", path=path)
    if not isinstance(composer.root, dict):  # pragma: no cover - refused at its first event
        raise error("the top level must be a mapping of keys to values", path=path)
    locations: Locations = {}
    for key_path, where in composer.located:
        locations.setdefault(key_path, where)
    return composer.root, locations
