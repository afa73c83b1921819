"""The check of a request body of ``acdm serve``, done once at the edge (before any route
or worker sees it): UTF-8 JSON, finite numbers, no key twice in one object, at most
``depth`` levels of nesting and ``keys`` keys in all.

The standard library's parser does the reading (its ``object_pairs_hook`` sees every
object's keys in order, so a duplicate is caught as it is read); the nesting and the key
count are then counted by an iterative walk, which names the key path of a fault.
A body nested deeper than Python's recursion allows is refused by the parser itself
(``RecursionError``), never reaching a worker.
"""

from __future__ import annotations

import json
import math
from typing import Any

__all__ = ["BadBody", "check_body"]


class BadBody(ValueError):
    """A body refused: the message says what and where."""


class _Duplicated(dict[str, Any]):
    """An object that had a key twice (found by the walk, which knows its path)."""

    key: str = ""


def _pairs(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
    out = dict(pairs)
    if len(out) == len(pairs):
        return out
    dup = _Duplicated(out)
    seen: set[str] = set()
    for key, _ in pairs:
        if key in seen:
            dup.key = key
            break
        seen.add(key)
    return dup


def _no_constants(name: str) -> float:
    raise BadBody(f"{name} is not a valid number here; send finite numbers only")


def _finite(text: str) -> float:
    value = float(text)
    if not math.isfinite(value):
        raise BadBody(f"the number {text[:30]} overflows; send finite numbers only")
    return value


def _where(path: list[str]) -> str:
    return ".".join(path) or "the body"


def check_body(body: bytes, depth: int, keys: int) -> Any:
    """The JSON value of ``body``, checked.

    Raises:
        BadBody: Not UTF-8, malformed JSON (with line and column), a non-finite number,
            a key twice in one object, nesting deeper than ``depth`` or more than ``keys``
            keys (with the key path).
    """
    try:
        text = body.decode("utf-8")
    except UnicodeDecodeError:
        raise BadBody("the request body is not UTF-8 text") from None
    try:
        value = json.loads(text, parse_constant=_no_constants, parse_float=_finite,
                           object_pairs_hook=_pairs)
    except json.JSONDecodeError as error:
        raise BadBody(f"malformed JSON at line {error.lineno}, column {error.colno}: "
                      f"{error.msg}") from None
    except RecursionError:
        raise BadBody(f"the JSON is nested far deeper than {depth} levels") from None
    count = 0
    stack: list[tuple[Any, list[str]]] = [(value, [])]
    while stack:
        item, path = stack.pop()
        if len(path) > depth:
            raise BadBody(f"{_where(path)}: the JSON is nested deeper than {depth} "
                          "levels")
        if isinstance(item, _Duplicated):
            raise BadBody(f"{_where(path)}: the key {item.key[:60]!r} is given twice")
        if isinstance(item, dict):
            count += len(item)
            if count > keys:
                raise BadBody(f"the JSON has more than {keys} keys")
            stack.extend((v, [*path, str(k)[:60]]) for k, v in item.items())
        elif isinstance(item, list):
            stack.extend((v, [*path, str(i)]) for i, v in enumerate(item))
    return value
