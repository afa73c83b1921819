"""Structural edits on the page: what an edited expression leaves behind.

The page edits the expression of a robot that came from a file; the file's other keys
name instances too (``branches`` by a leg's first instance, ``actuated``, ``attach``,
``modules``). When an edit removes an instance — a leg of a closed chain deleted from
the expression — those entries speak of something that is gone, and the robot file
reader rightly refuses them (``branches.R7: 'R7' does not start a leg``). On the
page the user removed the leg, so its anchors, its actuated joint and its bindings go
with it: :func:`drop_removed` takes them out and says what it took, in the page's
words. A file opened as it is (``/api/open``) is read strictly.
"""

from __future__ import annotations

from collections.abc import Mapping
from functools import lru_cache
from typing import Any

from acdm.algebra import parse
from acdm.algebra.ast import Term, iter_nodes
from acdm.errors import AcdmError

__all__ = ["drop_removed"]


@lru_cache(maxsize=64)
def _term_names(text: str) -> frozenset[str] | None:
    """The instance names of expression ``text``, or ``None`` when it does not parse.
    Kept for the latest expressions: every request of the page (each pose update)
    sends its robot, and parsing it again was a few ms each time."""
    try:
        return frozenset(n.name for n in iter_nodes(parse(text)) if isinstance(n, Term))
    except (AcdmError, RecursionError):
        return None


def drop_removed(mapping: Mapping[str, Any]) -> tuple[dict[str, Any], list[str]]:
    """The robot mapping without the entries that name instances its expression no
    longer has, and a note for each kind dropped. A mapping whose expression does not
    parse is returned as it is (the parse error is the one to show)."""
    out = dict(mapping)
    text = mapping.get("expression")
    names = _term_names(text) if isinstance(text, str) else None
    if names is None:
        return out, []
    notes = []
    branches = mapping.get("branches")
    if isinstance(branches, Mapping):
        gone = [k for k in branches if isinstance(k, str) and k not in names]
        if gone:
            out["branches"] = {k: v for k, v in branches.items() if k not in gone}
            notes.append(f"the anchors of the leg{'s' if len(gone) > 1 else ''} starting at "
                         f"{', '.join(gone)} were dropped with the leg")
    actuated = mapping.get("actuated")
    if isinstance(actuated, list):
        gone = [a for a in actuated if isinstance(a, str) and a not in names]
        if gone:
            out["actuated"] = [a for a in actuated if a not in gone]
            notes.append(f"{', '.join(gone)} {'is' if len(gone) == 1 else 'are'} no longer "
                         "actuated (not in the expression)")
    attach = mapping.get("attach")
    if isinstance(attach, Mapping):
        gone = [k for k in attach if isinstance(k, str) and k not in names]
        if gone:
            out["attach"] = {k: v for k, v in attach.items() if k not in gone}
    modules = mapping.get("modules")
    if isinstance(modules, Mapping):
        gone = [k for k in modules if isinstance(k, str) and k not in names]
        if gone:
            out["modules"] = {k: v for k, v in modules.items() if k not in gone}
    return out, notes
