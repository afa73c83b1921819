"""A candidate's key: its canonical expression, then which module type each instance is.

``R1_2 * L2_1 | R1=Type1 L2=Link100``. A type name with a space, a quote, ``=`` or
``|`` in it (CoBRA modules are named ``Revolute Joint``, ``I shaped link 0.08-0.08-15``)
is written as a JSON string, ``R1="Revolute Joint"``; every other name as it is, so
the keys of plain names stay what they always were (stored results remain valid).
What follows the bindings (a tree's ``| attach …``, a parallel mechanism's
``| parallel {…}``) is the *tail*.

Written by hand (a few lines): the format is acdm's own, and a general quoting library
(``shlex``) would change the keys of names that need no quotes.

>>> text = bound_text(("R1", "L2"), ("Revolute Joint", "Base"))
>>> text
'R1="Revolute Joint" L2=Base'
>>> split_key("R1_1 * L2_1 | " + text + " | attach L2=1")
('R1_1 * L2_1', (('R1', 'Revolute Joint'), ('L2', 'Base')), 'attach L2=1')
"""

from __future__ import annotations

import json
import re
from collections.abc import Sequence

__all__ = ["bound_text", "split_key", "type_text"]

_PLAIN = re.compile(r'[^\s"=|]+')
_NAME = re.compile(r"([A-Za-z][A-Za-z0-9_.]*)=")
_VALUE = re.compile(r"\S+")
_DECODER = json.JSONDecoder()


def type_text(name: str) -> str:
    """A type name as a key writes it: as it is, or as a JSON string when it holds a
    space, a quote, ``=`` or ``|`` (or is empty)."""
    return name if _PLAIN.fullmatch(name) else json.dumps(name, ensure_ascii=False)


def bound_text(names: Sequence[str], types: Sequence[str]) -> str:
    """``R1=Type1 L2="I shaped link"``: each instance name bound to its type."""
    return " ".join(f"{n}={type_text(t)}" for n, t in zip(names, types, strict=True))


def split_key(key: str) -> tuple[str, tuple[tuple[str, str], ...], str]:
    """``(expression, ((instance, type), …), tail)`` of a key (module docstring).

    Raises:
        ValueError: Not a key.
    """
    expression, sep, rest = key.partition(" | ")
    if not sep:
        raise ValueError(f"not a candidate key: {key!r}")
    out: list[tuple[str, str]] = []
    pos, tail = 0, ""
    while pos < len(rest):
        m = _NAME.match(rest, pos)
        if m is None:
            raise ValueError(f"not a candidate key: {key!r}")
        pos = m.end()
        if rest.startswith('"', pos):
            try:
                value, pos = _DECODER.raw_decode(rest, pos)
            except json.JSONDecodeError as exc:
                raise ValueError(f"not a candidate key: {key!r}") from exc
            if not isinstance(value, str):
                raise ValueError(f"not a candidate key: {key!r}")
        else:
            v = _VALUE.match(rest, pos)
            if v is None:
                raise ValueError(f"not a candidate key: {key!r}")
            value, pos = v.group(), v.end()
        out.append((m.group(1), value))
        if rest.startswith(" | ", pos):
            tail = rest[pos + 3:]
            break
        if pos < len(rest):
            if rest[pos] != " ":
                raise ValueError(f"not a candidate key: {key!r}")
            pos += 1
    return expression, tuple(out), tail
