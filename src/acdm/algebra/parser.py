"""Read configuration expressions: text → canonical :mod:`~acdm.algebra.ast` tree.

The language (grammar in ``grammar.lark``, LALR(1)):

**Module terms.** A kind letter — ``R`` rotary joint, ``D`` displacement joint, ``L``
link, ``N`` generic module — with a *position number* x (the instance id) and an
optional *combination-surface code* y, written in any of these notations::

    R^1_2   R_2^1   R^{12}_{3}   R_{3}^{12}     caret/underscore, either order
    R1      R1_2    R1_{2}                      shorthand: R1 = R^1, R1_2 = R^1_2
    R¹₂     R¹²₃    R₂¹                          Unicode: superscript digits = position,
                                                subscript digits = surface
    R^1     R¹                                  no surface (the type's default)
    R       R_2     R₂                          no position: only valid when the whole
                                                expression is this one module

Numbers are ASCII (or super-/subscript) digits, at most 9 of them. A term never runs into
a following identifier character: ``Rwrist``, ``N0x`` and ``R1xR2`` are names. An
upper-case letter other than R, D, L, N with numbers (``Q9``) is an error that lists the
valid kinds.

**Operators**, tightest first: cross ``×`` (U+00D7), ``\\times`` or a lower-case ``x``
standing alone between white space or parentheses (``R1 x R2``, ``(R1)x(R2)``) — a
multi-DOF joint; serial ``·`` (U+00B7), ``⋅`` (U+22C5), ``*``, ``.`` or ``\\cdot``;
parallel ``+``. So the LaTeX that :func:`~acdm.algebra.printers.to_latex` writes
(``R^{1} \\cdot (R^{2} \\times R^{3})``) reads back as the same expression. Parentheses
group. ``·`` and ``×`` are associative, ``+`` is associative and commutative; the
result is canonical (see :mod:`acdm.algebra.ast`).

**Statements.** Statements are separated by line breaks or ``;``; blank lines and
``#`` comments (to the end of the line) are ignored. A line break does not end a
statement inside parentheses, after an operator or ``=``, or before a line that starts
with an operator, so long expressions may be wrapped. ``name = expression`` defines a
name (ASCII letters, digits, ``_``; not the lone ``x`` and not shaped like a module
term); definitions may come in any order and may use each other, but not recursively,
and a name is defined once. Exactly one statement is the robot expression. Every
definition is checked on its own even when unused.

**White space.** Spaces, tabs and every Unicode space separator — including the
no-break space U+00A0, which editors and web pages insert silently — count as white
space on purpose, as does a byte-order mark.

**Look-alike characters** are rejected with the operator they resemble: ``•`` (U+2022),
``∙`` (U+2219) → ``·``; ``✕`` (U+2715), Cyrillic ``х``/``Х`` (U+0445/U+0425) → ``×``;
full-width ``＋ （ ）`` and the like. Control characters (NUL included) are rejected.

**Size cap.** A text may hold at most :data:`MAX_TERMS` module terms, counted as it is
read, and its definitions may expand to at most
:data:`~acdm.algebra.names.MAX_EXPANSION` terms in all; chains of definitions resolve in
linear time.

**Depth cap.** Parentheses nested deeper than :data:`~acdm.algebra.ast.MAX_DEPTH`
levels raise :class:`~acdm.errors.NestingDepthError` at the parenthesis that crossed
the cap; the text is pre-scanned linearly, so even 100,000 levels fail at once. Long
flat expressions (50,000 terms, megabytes of text) parse in linear time.

Errors are :class:`~acdm.errors.ParseError` (syntax; line, column, expected tokens) and
:class:`~acdm.errors.ExpressionError` (meaning: duplicate positions, ``×`` with a link,
undefined or recursive names); :func:`parse` raises nothing else.
"""

from __future__ import annotations

import re
from collections.abc import Iterator
from dataclasses import replace
from functools import cache
from importlib import resources
from typing import Any, cast

from lark import Lark, Token
from lark.exceptions import LarkError, UnexpectedInput

from acdm.algebra._diagnose import Scan, diagnose
from acdm.algebra._raw import LineMap, Located, Raw, RawDef, RawOp, RawRef, RawTerm
from acdm.algebra.ast import MAX_DEPTH, Expr, Kind
from acdm.algebra.names import resolve
from acdm.errors import AcdmError, NestingDepthError, ParseError

__all__ = ["MAX_TERMS", "parse"]

#: Most module terms one text may hold (a robot has a few dozen): counted while the text
#: is read, so that a hostile text fails within bounded time.
MAX_TERMS = 50_000
_MAX_DIGITS = 9
_SUPERSCRIPTS = "⁰¹²³⁴⁵⁶⁷⁸⁹"
_SUBSCRIPTS = "₀₁₂₃₄₅₆₇₈₉"
_FROM_SCRIPT = str.maketrans(_SUPERSCRIPTS + _SUBSCRIPTS, "0123456789" * 2)


def _n(name: str) -> str:
    return rf"(?:(?P<{name}>[0-9]+)|\{{(?P<{name}b>[0-9]+)\}})"


_TERM_PARTS = re.compile(
    rf"(?P<kind>[A-Z])(?:"
    rf"(?P<short>[0-9]+)(?:_{_n('s1')})?"
    rf"|(?P<usup>[{_SUPERSCRIPTS}]+)(?P<usub>[{_SUBSCRIPTS}]*)"
    rf"|(?P<vsub>[{_SUBSCRIPTS}]+)(?P<vsup>[{_SUPERSCRIPTS}]*)"
    rf"|\^{_n('p2')}(?:_{_n('s2')})?"
    rf"|_{_n('s3')}(?:\^{_n('p3')})?"
    rf")?\Z")
_POSITION_GROUPS = ("short", "usup", "vsup", "p2", "p2b", "p3", "p3b")
_SURFACE_GROUPS = ("s1", "s1b", "usub", "vsub", "s2", "s2b", "s3", "s3b")
_KINDS = "R (rotary joint), D (displacement joint), L (link) or N (generic module)"

_SCAN = re.compile(r"[()]|#[^\n\r\x0b\x0c\x1c\x1d\x1e\x85\u2028\u2029]*")


def parse(text: str) -> Expr:
    """Parse a configuration expression (with optional definitions) into its canonical tree.

    White space includes every Unicode space separator, on purpose: a no-break space
    (U+00A0) pasted from a web page or a word processor separates tokens like a space.
    Look-alike characters (``•``, ``∙``, ``✕``, Cyrillic ``х``) are errors that name the
    operator meant. See the module docstring for every notation.

    Args:
        text: The expression, e.g. ``"R1 · R2 · (R3 × R4) · L5 · R6"``; several lines
            may define names first (``wrist = R5 × R6``).

    Returns:
        The canonical expression tree; ``parse(str(e)) == e``.

    Raises:
        NestingDepthError: Parentheses (or names) nested deeper than ``MAX_DEPTH``.
        ExpressionError: Text that parses but means nothing (duplicate position number,
            ``×`` with a link, undefined or recursive name, ...).
        ParseError: Text that is not a configuration expression.

    >>> e = parse("R1·(R2×R3)·L4 + D5")
    >>> print(e)
    D⁵ + R¹ · (R² × R³) · L⁴
    >>> e.dof
    4
    >>> parse("wrist = R5 × R6\\nR1 · wrist") == parse("R1 · R5 × R6")
    True
    """
    if not isinstance(text, str):
        raise ParseError(f"expected the expression as text (str), got {type(text).__name__}; "
                         "decode bytes first")
    lines = LineMap(text)
    scan = _prescan(text, lines)
    # The ParseError is raised after the ``except`` blocks, not inside them, so that it
    # carries no ``__context__``: lark's exceptions hold parser state that must not
    # travel with our errors (pickling for Dask or multiprocessing would fail on it).
    failure: ParseError | None = None
    try:
        statements = cast("list[RawDef | Raw]", _lark().parse(text))
    except AcdmError:
        raise
    except Located as problem:
        line, column = lines.locate(problem.offset)
        failure = ParseError(problem.message, source=text, line=line, column=column,
                             text=problem.text)
    except UnexpectedInput as error:
        failure = diagnose(error, text, lines, scan)
    except (LarkError, RecursionError) as error:  # pragma: no cover - defensive
        failure = ParseError(f"cannot parse this text ({type(error).__name__})", source=text)
    if failure is not None:
        raise failure
    return resolve(statements, text, lines)


def _prescan(text: str, lines: LineMap) -> Scan:
    """Check parenthesis depth linearly; remember unmatched parentheses for diagnosis."""
    opened: list[int] = []
    extra: int | None = None
    for match in _SCAN.finditer(text):
        char = match.group()
        if char == "(":
            opened.append(match.start())
            if len(opened) > MAX_DEPTH:
                line, column = lines.locate(match.start())
                raise NestingDepthError(
                    f"parentheses nested more than {MAX_DEPTH} levels deep; at most "
                    f"{MAX_DEPTH} are allowed (acdm.algebra.MAX_DEPTH)",
                    source=text, line=line, column=column, text="(")
        elif char == ")":
            if opened:
                opened.pop()
            elif extra is None:
                extra = match.start()
    return Scan(unclosed=tuple(opened), extra_close=extra)


@cache
def _lark() -> Lark:
    """The parser, built once on first use from the packaged grammar."""
    grammar = resources.files("acdm.algebra").joinpath("grammar.lark").read_text("utf-8")
    return Lark(grammar, parser="lalr", lexer="basic", start="start",
                transformer=_Builder(), postlex=_Continuation(), maybe_placeholders=False)


_OPERATORS = frozenset({"_SERIAL", "_CROSS", "_PLUS"})
_CONTINUE_AFTER = _OPERATORS | {"_EQ", "LPAR"}


class _Continuation:
    """Postlexer: turn line breaks and ``;`` into statement separators ``_SEP``.

    A line break is dropped inside parentheses, after an operator, ``(`` or ``=``, and
    before a token that is an operator; leading, repeated and trailing separators are
    dropped. Iterative and linear.
    """

    always_accept = ("_NL", "_SEMI")

    def process(self, stream: Iterator[Token]) -> Iterator[Token]:
        depth = 0
        previous: str | None = None
        pending: Token | None = None
        pending_semicolon = False
        terms = 0
        for token in stream:
            kind = token.type
            if kind == "TERM":
                terms += 1
                if terms > MAX_TERMS:
                    raise Located(f"more than {MAX_TERMS} module terms; at most {MAX_TERMS} "
                                  "are allowed in one text (acdm.algebra.MAX_TERMS)",
                                  token.start_pos or 0, str(token))
            if kind in ("_NL", "_SEMI"):
                if kind == "_NL" and (depth > 0 or previous in _CONTINUE_AFTER):
                    continue
                if previous is None:
                    continue
                if pending is None:
                    pending = Token.new_borrow_pos("_SEP", token.value, token)
                pending_semicolon = pending_semicolon or kind == "_SEMI"
                continue
            if pending is not None:
                if pending_semicolon or kind not in _OPERATORS:
                    yield pending
                pending, pending_semicolon = None, False
            if kind == "LPAR":
                depth += 1
            elif kind == "RPAR":
                depth = max(0, depth - 1)
            previous = kind
            yield token


def _offsets(token: Token) -> tuple[int, int]:
    return token.start_pos or 0, token.end_pos or 0


def _number(digits: str, offset: int, token: str) -> int:
    digits = digits.translate(_FROM_SCRIPT)
    if len(digits) > _MAX_DIGITS:
        raise Located(f"number too long in {token!r}: at most {_MAX_DIGITS} digits are allowed",
                      offset, token)
    return int(digits)


def _first(match: re.Match[str], names: tuple[str, ...]) -> str | None:
    for name in names:
        value = match.group(name)
        if value:
            return value
    return None


class _Builder:
    """Parse-time callbacks (lark ``transformer=``): build :mod:`_raw` records bottom-up."""

    def term(self, children: list[Token]) -> RawTerm:
        token = children[0]
        (start, end), value = _offsets(token), str(token)
        digits = value[1:]
        if value[0] in "RDLN" and 0 < len(digits) <= _MAX_DIGITS and digits.isascii() \
                and digits.isdigit():  # fast path for the common shorthand R12
            return RawTerm(value[0], int(digits), None, start, end)
        match = _TERM_PARTS.match(value)
        if match is None:  # pragma: no cover - the grammar only lexes valid shapes
            raise Located(f"cannot read module term {value!r}", start, value)
        letter = match.group("kind")
        if letter not in Kind.__members__:
            raise Located(f"unknown module kind {letter!r} in {value!r}; a module term starts "
                          f"with {_KINDS}, as in R{value[1:]}", start, value)
        position = _first(match, _POSITION_GROUPS)
        surface = _first(match, _SURFACE_GROUPS)
        return RawTerm(
            letter,
            None if position is None else _number(position, start, value),
            None if surface is None else _number(surface, start, value),
            start, end)

    def ref(self, children: list[Token]) -> RawRef:
        token = children[0]
        return RawRef(str(token), *_offsets(token))

    def group(self, children: list[Any]) -> Raw:
        left, inner, right = children
        if isinstance(inner, RawOp):
            return replace(inner, start=_offsets(left)[0], end=_offsets(right)[1])
        return inner  # type: ignore[no-any-return]

    def _op(self, op: str, children: list[Raw]) -> RawOp:
        return RawOp(op, tuple(children), children[0].start, children[-1].end)

    def serial(self, children: list[Raw]) -> RawOp:
        return self._op("serial", children)

    def cross(self, children: list[Raw]) -> RawOp:
        return self._op("cross", children)

    def parallel(self, children: list[Raw]) -> RawOp:
        return self._op("parallel", children)

    def definition(self, children: list[Any]) -> RawDef:
        name, body = children
        return RawDef(str(name), *_offsets(name), body)

    def start(self, children: list[RawDef | Raw]) -> list[RawDef | Raw]:
        return children

