"""Hypothesis strategies that damage files: text edits and value replacements."""

from __future__ import annotations

import copy
from typing import Any

from hypothesis import strategies as st

from tests.fuzzing import HOSTILE_TEXT, HOSTILE_VALUES


@st.composite
def edited_text(draw: st.DrawFn, seed: str) -> str:
    """``seed`` after a few random edits: hostile pieces inserted, spans deleted or
    replaced, lines repeated."""
    text = seed
    for _ in range(draw(st.integers(1, 4))):
        where = draw(st.integers(0, max(0, len(text))))
        kind = draw(st.sampled_from(["insert", "delete", "replace", "repeat"]))
        piece = draw(st.sampled_from(HOSTILE_TEXT) | st.text(max_size=4))
        span = draw(st.integers(0, 12))
        if kind == "insert":
            text = text[:where] + piece + text[where:]
        elif kind == "delete":
            text = text[:where] + text[where + span:]
        elif kind == "replace":
            text = text[:where] + piece + text[where + span:]
        else:
            lines = text.splitlines(keepends=True) or [""]
            k = where % len(lines)
            text = "".join(lines[:k] + [lines[k]] * draw(st.integers(2, 50)) + lines[k:])
    return text


def _paths(data: Any, prefix: tuple[Any, ...] = ()) -> list[tuple[Any, ...]]:
    out = [prefix]
    stack = [(data, prefix)]
    while stack:
        value, path = stack.pop()
        items = value.items() if isinstance(value, dict) else (
            enumerate(value) if isinstance(value, list) else ())
        for key, item in items:
            out.append((*path, key))
            stack.append((item, (*path, key)))
    return out


@st.composite
def damaged_data(draw: st.DrawFn, seed: dict[str, Any]) -> dict[str, Any]:
    """``seed`` (parsed data) with one to three values replaced by hostile ones, or a
    key added where none belongs."""
    data = copy.deepcopy(seed)
    for _ in range(draw(st.integers(1, 3))):
        paths = [p for p in _paths(data) if p]
        path = draw(st.sampled_from(paths))
        parent: Any = data
        for key in path[:-1]:
            parent = parent[key]
        value = draw(st.sampled_from(HOSTILE_VALUES))
        if draw(st.booleans()) or not isinstance(parent, dict):
            parent[path[-1]] = copy.deepcopy(value)
        else:
            parent[draw(st.sampled_from(["bogus", "joint", "dh", "xyz", "modules"]))] = \
                copy.deepcopy(value)
    return data
