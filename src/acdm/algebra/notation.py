"""How expressions are written: the three notations (Unicode, ASCII, LaTeX) as styles.

A :class:`Style` says how a term is written and which symbols join serial, cross and
parallel connections; :func:`acdm.algebra.ast.render` walks a tree with one.

>>> from types import SimpleNamespace
>>> term = SimpleNamespace(kind=SimpleNamespace(value="R"), position=12, surface=3)
>>> UNICODE.term(term), ASCII.term(term), LATEX.term(term)
('R¹²₃', 'R12_3', 'R^{12}_{3}')
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Protocol

__all__ = ["ASCII", "LATEX", "UNICODE", "Style", "TermLike"]


class _KindLike(Protocol):
    @property
    def value(self) -> str: ...


class TermLike(Protocol):
    """What a style reads of a term: its kind letter, position number and surface code."""

    @property
    def kind(self) -> _KindLike: ...

    @property
    def position(self) -> int | None: ...

    @property
    def surface(self) -> int | None: ...


_SUPERSCRIPT = str.maketrans("0123456789", "⁰¹²³⁴⁵⁶⁷⁸⁹")
_SUBSCRIPT = str.maketrans("0123456789", "₀₁₂₃₄₅₆₇₈₉")


@dataclass(frozen=True, slots=True)
class Style:
    """One notation: how a term is written and the connection symbols."""

    term: Callable[[TermLike], str]
    serial: str
    cross: str
    parallel: str
    open: str = "("
    close: str = ")"


def _unicode_term(term: TermLike) -> str:
    position = "" if term.position is None else str(term.position).translate(_SUPERSCRIPT)
    surface = "" if term.surface is None else str(term.surface).translate(_SUBSCRIPT)
    return f"{term.kind.value}{position}{surface}"


def _ascii_term(term: TermLike) -> str:
    if term.position is None:
        return term.kind.value + ("" if term.surface is None else f"_{term.surface}")
    return f"{term.kind.value}{term.position}" + (
        "" if term.surface is None else f"_{term.surface}")


def _latex_term(term: TermLike) -> str:
    position = "" if term.position is None else f"^{{{term.position}}}"
    surface = "" if term.surface is None else f"_{{{term.surface}}}"
    return f"{term.kind.value}{position}{surface}"


UNICODE = Style(_unicode_term, " · ", " × ", " + ")
ASCII = Style(_ascii_term, " * ", " x ", " + ")
LATEX = Style(_latex_term, r" \cdot ", r" \times ", " + ")
