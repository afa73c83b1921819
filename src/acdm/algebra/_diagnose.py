"""Turn lark's exceptions into :class:`~acdm.errors.ParseError` messages in words.

The parser state at the failure (the LALR value stack) tells what came just before the
offending token, which is what a helpful message needs: ``R1 · · R2`` is "two operators
in a row", ``(R1 +)`` is "a parallel group needs a branch after '+'", ``()`` is "empty
parentheses". Expected tokens are given by name ("a module term like R1", "')'",
"end of input"), never as lark terminal names.
"""

from __future__ import annotations

import unicodedata
from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any

from lark import Token
from lark.exceptions import UnexpectedCharacters, UnexpectedInput, UnexpectedToken

from acdm.algebra._raw import LineMap, RawDef, RawOp, RawRef, RawTerm
from acdm.algebra.names import x_hint
from acdm.errors import ParseError

__all__ = ["LOOKALIKES", "Scan", "diagnose"]


@dataclass(frozen=True, slots=True)
class Scan:
    """What the pre-scan learnt: offsets of unclosed ``(`` and of the first extra ``)``."""

    unclosed: tuple[int, ...]
    extra_close: int | None


_MEANT = {"·": "'·' (serial)", "*": "'*' (serial)", "×": "'×' or ' x ' (cross)",
          "+": "'+' (parallel)", "(": "'('", ")": "')'", ";": "';'", "=": "'='"}
#: Characters that look like an operator of the language, and the operator meant.
LOOKALIKES: dict[str, str] = {
    **dict.fromkeys("\u2022\u2219\u2027\u30fb\uff65\u0387\u2e31\u02d9\u25cf\u2981", "·"),
    **dict.fromkeys("\u2217\uff0a\u2731\u204e\u066d\uff0e", "*"),
    **dict.fromkeys("\u2715\u2716\u2a2f\u2573\u2613\u0445\u0425\u2179\u2169\u03c7\uff58\uff38"
                    "\u2a09\u2a30\u2a31", "×"),
    **dict.fromkeys("\uff0b\u2795\ufe62\u207a\u208a\u2214", "+"),
    **dict.fromkeys("[\uff08\u207d\u208d\u2768\u276a\ufe59", "("),
    **dict.fromkeys("]\uff09\u207e\u208e\u2769\u276b\ufe5a", ")"),
    **dict.fromkeys("\uff1b\u037e", ";"),
    **dict.fromkeys("\uff1d\u207c\u208c", "="),
}

_WORDS = {
    "TERM": "a module term like R1", "NAME": "a name", "LPAR": "'('", "RPAR": "')'",
    "_CROSS": "'×'", "_SERIAL": "'·'", "_PLUS": "'+'", "_EQ": "'='",
    "_SEP": "a new line or ';'", "$END": "end of input",
}
_OP_NAMES = {"_SERIAL": "serial", "_CROSS": "cross", "_PLUS": "parallel"}
_SCRIPTS = "⁰¹²³⁴⁵⁶⁷⁸⁹₀₁₂₃₄₅₆₇₈₉"
_OPERAND = "an operand (a module term like R1, a name, or '(')"
_TWO_BRANCHES = "a parallel group (+) needs at least two branches, like (R1 + R2)"


def expected_words(names: Iterable[str]) -> tuple[str, ...]:
    """Human names of lark terminals, in a fixed order."""
    wanted = set(names)
    return tuple(word for name, word in _WORDS.items() if name in wanted)


def describe_char(char: str) -> str:
    """``'•' (U+2022 BULLET)``; control characters by code point only."""
    code = f"U+{ord(char):04X}"
    name = unicodedata.name(char, "")
    if char.isprintable() and not char.isspace():
        return f"'{char}' ({code} {name})" if name else f"'{char}' ({code})"
    return f"{code} {name}".rstrip()


def _kind(item: Any) -> str | None:
    if item is None:
        return None
    if isinstance(item, Token):
        return str(item.type)
    return "operand"


def _end(item: Any) -> int:
    if isinstance(item, Token):
        return item.end_pos or 0
    if isinstance(item, RawTerm | RawRef | RawOp | RawDef):
        return item.end
    return 0


def _start(item: Any) -> int:
    if isinstance(item, Token):
        return item.start_pos or 0
    if isinstance(item, RawTerm | RawRef | RawOp | RawDef):
        return item.start
    return 0


def _shown(text: str, item: Any) -> str:
    piece = " ".join(text[_start(item):_end(item)].split())
    return f"'{piece}'" if len(piece) <= 30 else f"'{piece[:27]}...'"


def _token_words(token: Token) -> str:
    kind, value = token.type, str(token.value)
    if kind == "$END":
        return "end of input"
    if kind == "_SEP":
        return "';'" if value == ";" else "the end of the line"
    if kind == "TERM":
        return f"module term '{value}'"
    if kind == "NAME":
        return f"name '{value}'"
    return f"'{value}'"


class _Diagnosis:
    def __init__(self, error: UnexpectedInput, text: str, lines: LineMap, scan: Scan) -> None:
        self.text, self.lines, self.scan = text, lines, scan
        state = getattr(error, "state", None)
        self.stack: list[Any] = list(getattr(state, "value_stack", None) or [])
        try:
            table = state.parse_conf.states[state.position]  # type: ignore[union-attr]
            self.acceptable = expected_words(k for k in table if k.isupper())
        except (AttributeError, KeyError, TypeError):
            self.acceptable = ()
        self.previous = self.stack[-1] if self.stack else None

    def error(self, message: str, offset: int, text: str = "",
              expected: tuple[str, ...] | None = None) -> ParseError:
        line, column = self.lines.locate(offset)
        return ParseError(message, source=self.text, line=line, column=column, text=text,
                          expected=self.acceptable if expected is None else expected)

    def unclosed(self) -> ParseError:
        where = self.scan.unclosed[-1]
        count = len(self.scan.unclosed)
        message = "'(' is never closed; add ')' to close it"
        if count > 1:
            message = f"{count} '(' are never closed; this is the innermost; add ')' to close them"
        return self.error(message, where, "(", expected=())

    def token(self, token: Token) -> ParseError:
        kind, prev = str(token.type), _kind(self.previous)
        at = _end(self.previous) if kind == "$END" else _start(token)
        value = "" if kind == "$END" else str(token.value)
        scan = self.scan
        if kind == "RPAR" and scan.extra_close == token.start_pos:
            return self.error("unmatched ')': no '(' is open here", at, value)
        if scan.unclosed and (kind in ("$END", "_SEP") or (
                scan.unclosed[-1] < at and self.lines.locate(at)[0]
                > self.lines.locate(_end(self.previous))[0])):
            return self.unclosed()
        if kind == "$END" and not self.stack:
            return self.error("empty input: there is no expression, only white space, comments "
                              "or ';'; write a configuration expression such as R1 · R2", 0,
                              expected=())
        if kind == "_SEP" and any(isinstance(v, Token) and v.type == "LPAR" for v in self.stack):
            opened = next(v for v in reversed(self.stack)
                          if isinstance(v, Token) and v.type == "LPAR")
            line, column = self.lines.locate(_start(opened))
            return self.error(f"{_token_words(token)} ends the statement inside the parentheses "
                              f"opened at {line}:{column}; close them with ')' first", at, value)
        return self.error(self.token_message(token, kind, prev), at, value)

    def token_message(self, token: Token, kind: str, prev: str | None) -> str:
        words = _token_words(token)
        prev_value = str(self.previous.value) if isinstance(self.previous, Token) else ""
        if kind in _OP_NAMES:
            if kind == "_PLUS" and prev in (None, "_SEP", "LPAR", "_EQ", *_OP_NAMES):
                return f"empty branch before '+' in a parallel group; {_TWO_BRANCHES}"
            if prev in _OP_NAMES:
                return (f"two operators in a row: {words} follows '{prev_value}' with nothing "
                        f"between them; {_OPERAND} must come between")
            if prev in (None, "_SEP", "LPAR", "_EQ"):
                alone = ("; 'x' alone is the cross operator and cannot be a name"
                         if str(token.value) == "x" and prev in (None, "_SEP") else "")
                return f"{words} ({_OP_NAMES[kind]}) needs {_OPERAND} on its left{alone}"
        if kind in ("RPAR", "$END", "_SEP") and prev in _OP_NAMES:
            if prev == "_PLUS":
                return f"empty branch after '+' in a parallel group; {_TWO_BRANCHES}"
            return (f"'{prev_value}' ({_OP_NAMES[prev]}) needs {_OPERAND} on its right, "
                    f"but {words} follows")
        if kind == "RPAR" and prev == "LPAR":
            return "empty parentheses '()': parentheses must hold an expression"
        if kind in ("RPAR", "$END", "_SEP") and prev == "_EQ":
            return "nothing after '=': a definition needs an expression, like wrist = R5 × R6"
        if kind == "_EQ":
            return self.equals_message(prev, prev_value)
        if kind in ("TERM", "NAME", "LPAR") and prev in ("operand", "RPAR", "TERM", "NAME"):
            message = (f"missing operator between {_shown(self.text, self.previous)} and "
                       f"{words}: join them with '·' (serial), '×' (cross) or '+' (parallel)")
            hint = self.glued_x_hint(token)
            return message + (f"; did you mean {hint}?" if hint else "")
        return f"unexpected {words}"

    def equals_message(self, prev: str | None, prev_value: str) -> str:
        if isinstance(self.previous, RawTerm) or prev == "TERM":
            return (f"cannot define {_shown(self.text, self.previous)}: it is a module term; "
                    "a name must not look like one, e.g. `wrist = R5 × R6`")
        if prev == "_CROSS" and prev_value == "x":
            return "'x' is the cross operator and cannot be a name"
        return ("'=' defines a name and may only follow a name at the start of a statement: "
                "`name = expression`")

    def glued_x_hint(self, token: Token) -> str | None:
        prev = self.previous
        if str(token.value) in ("X", "х", "Х"):
            return "lower-case 'x' or '×' for cross"
        name = prev.name if isinstance(prev, RawRef) else (
            str(prev.value) if isinstance(prev, Token) and prev.type == "NAME" else "")
        if name.endswith("x") and x_hint(name + "R"):
            return f"'{name[:-1]} x {token.value}'"
        if token.type == "NAME" and str(token.value).startswith("x") and x_hint(
                "R" + str(token.value)):
            return f"'x {str(token.value)[1:]}'"
        return None

    def character(self, offset: int) -> ParseError:
        char = self.text[offset]
        if char == "\x00":
            return self.error("NUL character (U+0000) in the text; is this a binary file, or "
                              "text saved as UTF-16?", offset, char)
        if char in LOOKALIKES:
            meant = LOOKALIKES[char]
            what = "an operator" if meant in "·*×+" else "part of the language"
            return self.error(f"{describe_char(char)} is not {what}; did you mean "
                              f"{_MEANT[meant]}?", offset, char)
        if unicodedata.category(char).startswith("C"):
            return self.error(f"invisible or control character {describe_char(char)} is not "
                              "allowed; delete it", offset, char)
        if char in "0123456789":
            return self.error(f"'{char}' has no module letter before it; a number belongs "
                              "right after R, D, L or N, as in R1", offset, char)
        if char in _SCRIPTS or char in "^_{}":
            return self.error(f"{describe_char(char)} must follow a module letter R, D, L or N "
                              "directly, as in R¹₂, R^1_2 or R^{12}_{3}", offset, char)
        if char == "x":
            return self.error("'x' is the cross operator only with white space or parentheses "
                              "on both sides: write 'R1 x R2', or use '×'", offset, char)
        if char.isascii() and char.isalpha():
            return self.word(offset)
        if char.isalpha():
            return self.error(f"{describe_char(char)} is not allowed: names use ASCII letters, "
                              "digits and '_'", offset, char)
        return self.error(f"unexpected character {describe_char(char)}; the operators are '·' "
                          "(or '*', '.', '\\cdot'), '×' (or ' x ', '\\times') and '+', "
                          "grouped with '(' and ')'", offset, char)

    def word(self, offset: int) -> ParseError:
        end = offset
        allowed = set("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_^{}")
        while end < len(self.text) and (self.text[end] in allowed or self.text[end] in _SCRIPTS):
            end += 1
        word = self.text[offset:end]
        plain = word.translate(str.maketrans(_SCRIPTS, "0123456789" * 2))
        hint = x_hint(plain)
        message = f"cannot read '{word}' as a module term or a name"
        if hint:
            message += (f"; did you mean '{' x '.join(word.split('x'))}'? ('x' is the cross "
                        "operator only with spaces around it)")
        else:
            message += ("; a module term is one letter R, D, L or N with its numbers "
                        "(R1, R1_2, R^1_2, R¹₂), a name uses ASCII letters, digits and '_'")
        return self.error(message, offset, word)


def diagnose(error: UnexpectedInput, text: str, lines: LineMap, scan: Scan) -> ParseError:
    """The :class:`ParseError` that explains ``error`` (raised while parsing ``text``)."""
    diagnosis = _Diagnosis(error, text, lines, scan)
    if isinstance(error, UnexpectedToken):
        return diagnosis.token(error.token)
    if isinstance(error, UnexpectedCharacters):
        return diagnosis.character(error.pos_in_stream or 0)
    return diagnosis.error("cannot parse this text", 0)  # pragma: no cover - defensive
