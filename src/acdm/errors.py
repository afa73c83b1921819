"""The one error tree of ``acdm``.

Every error that ``acdm`` raises on purpose derives from :class:`AcdmError`, so a
caller can catch bad input with a single ``except``. Errors about text carry the
1-based ``line`` and ``column`` of the fault and render a caret under it; errors
about files carry the file name and the key path inside the file.

>>> err = ParseError("unexpected ')'", source="R1 · R2)", line=1, column=8,
...                  expected=("'·'", "'×'", "end of input"))
>>> print(err)
1:8: unexpected ')'
  R1 · R2)
         ^
expected one of: '·', '×', end of input
"""

from __future__ import annotations

from collections.abc import Sequence

__all__ = [
    "AcdmError",
    "AcdmWarning",
    "CatalogError",
    "ExpressionError",
    "FileError",
    "ModelError",
    "NestingDepthError",
    "NotSupportedError",
    "ParseError",
    "RobotFileError",
    "quote",
    "shorten",
]


class AcdmError(Exception):
    """Root of every error ``acdm`` raises on purpose."""


#: Longest piece of user text that an error message quotes (characters): a line's worth.
EXCERPT_WIDTH = 60
#: Longest message an error renders; user text inside is already cut to EXCERPT_WIDTH,
#: so this only guards against a message that quotes many pieces.
MESSAGE_WIDTH = 1000
_CARET_WINDOW = 40


def shorten(text: str, width: int = EXCERPT_WIDTH) -> str:
    """``text`` cut to at most ``width`` characters, ``…`` marking the cut.

    >>> shorten("R1 · R2", 10), shorten("x" * 100, 10)
    ('R1 · R2', 'xxxxxxxxx…')
    """
    return text if len(text) <= width else text[:width - 1] + "…"


def quote(value: object, width: int = EXCERPT_WIDTH) -> str:
    """``repr(value)`` cut to ``width`` characters: how messages quote user text.

    >>> quote("wrist"), quote("9" * 300, 12)
    ("'wrist'", "'9999999999…")
    """
    return shorten(repr(value), width)


def caret_excerpt(source: str, line: int, column: int) -> str:
    """Return the source line ``line`` and a caret under ``column`` (both 1-based).

    Control characters are shown as ``\\xNN`` escapes so that the caret stays aligned.
    A line longer than a line's worth is cut to the part around ``column``.

    >>> print(caret_excerpt("a\\nbc d", 2, 4))
      bc d
         ^
    >>> print(caret_excerpt("R1 · " * 1000 + ")", 1, 5001))
      …R1 · R1 · R1 · R1 · R1 · R1 · R1 · R1 · )
                                               ^
    """
    lines = source.splitlines() or [""]
    if not 1 <= line <= len(lines):
        return ""
    text = lines[line - 1]
    start = max(0, column - 1 - _CARET_WINDOW)
    end = min(len(text), column - 1 + _CARET_WINDOW)
    shown: list[str] = ["…"] if start > 0 else []
    caret_at = len(shown)
    for i in range(start, end):
        ch = text[i]
        if i == column - 1:
            caret_at = sum(len(s) for s in shown)
        shown.append(ch if ch.isprintable() else f"\\x{ord(ch):02x}" if ord(ch) < 256 else ch)
    if column - 1 >= end:
        caret_at = sum(len(s) for s in shown)
    if end < len(text):
        shown.append("…")
    return f"  {''.join(shown)}\n  {' ' * caret_at}^"


class ParseError(AcdmError, ValueError):
    """A configuration expression (or an angle expression) that cannot be read.

    Attributes:
        message: What is wrong, in words.
        source: The whole text that was being parsed.
        line: 1-based line of the fault (``None`` when the error has no source text,
            e.g. for an expression tree built in code).
        column: 1-based column of the fault (``None`` likewise).
        text: The offending text (a token or character), ``""`` at end of input.
        expected: What would have been valid at that place.
    """

    def __init__(
        self,
        message: str,
        *,
        source: str = "",
        line: int | None = None,
        column: int | None = None,
        text: str = "",
        expected: Sequence[str] = (),
    ) -> None:
        self.message = message
        self.source = source
        self.line = line
        self.column = column
        self.text = text
        self.expected = tuple(expected)
        super().__init__(self._render())

    def _render(self) -> str:
        message = shorten(self.message, MESSAGE_WIDTH)
        parts = [message if self.line is None else f"{self.line}:{self.column or 1}: {message}"]
        excerpt = ""
        if self.source and self.line is not None:
            excerpt = caret_excerpt(self.source, self.line, self.column or 1)
        if excerpt:
            parts.append(excerpt)
        if self.expected:
            parts.append(shorten("expected one of: " + ", ".join(self.expected),
                                 MESSAGE_WIDTH))
        return "\n".join(parts)

    def __reduce__(self):  # type: ignore[no-untyped-def]
        # Keep errors picklable (Dask, multiprocessing) despite keyword-only init.
        return (_rebuild_parse_error, (type(self), self.message, self.source, self.line,
                                       self.column, self.text, self.expected))


def _rebuild_parse_error(cls, message, source, line, column, text, expected):  # type: ignore[no-untyped-def]
    return cls(message, source=source, line=line, column=column, text=text, expected=expected)


class NestingDepthError(ParseError):
    """An expression nested deeper than :data:`acdm.algebra.MAX_DEPTH` levels."""


class ExpressionError(ParseError):
    """An expression that parses but means nothing: duplicate position numbers,
    ``×`` with a link operand, an undefined or recursive name, and so on."""


class FileError(AcdmError, ValueError):
    """A robot or catalog file (or mapping) with invalid content.

    Attributes:
        message: What is wrong and what would be valid.
        path: File name, or ``"<mapping>"`` for in-memory data.
        key_path: Keys from the document root to the fault, e.g.
            ``("modules", "Type4", "surfaces", "2", "rpy")``.
        line: 1-based line in the file where known (YAML), else ``None``.
        column: 1-based column where known, else ``None``.
    """

    def __init__(
        self,
        message: str,
        *,
        path: str = "<mapping>",
        key_path: Sequence[str | int] = (),
        line: int | None = None,
        column: int | None = None,
    ) -> None:
        self.message = message
        self.path = path
        self.key_path = tuple(key_path)
        self.line = line
        self.column = column
        super().__init__(self._render())

    @property
    def dotted(self) -> str:
        """The key path as ``modules.R1.type`` (``<root>`` for the whole document); a
        long key is cut to a line's worth, a deep path keeps its first and last keys."""
        keys = [shorten(str(k), EXCERPT_WIDTH) for k in self.key_path]
        if len(keys) > 12:
            keys = [*keys[:4], f"…({len(keys) - 8} keys)…", *keys[-4:]]
        return ".".join(keys) or "<root>"

    def _render(self) -> str:
        where = shorten(self.path, 200)
        if self.line is not None:
            where += f":{self.line}"
            if self.column is not None:
                where += f":{self.column}"
        if not self.key_path:  # the whole file: no key path to name
            return f"{where}: {shorten(self.message, MESSAGE_WIDTH)}"
        return f"{where}: {self.dotted}: {shorten(self.message, MESSAGE_WIDTH)}"

    def __reduce__(self):  # type: ignore[no-untyped-def]
        return (_rebuild_file_error, (type(self), self.message, self.path, self.key_path,
                                      self.line, self.column))


def _rebuild_file_error(cls, message, path, key_path, line, column):  # type: ignore[no-untyped-def]
    return cls(message, path=path, key_path=key_path, line=line, column=column)


class CatalogError(FileError):
    """A module catalog (file or mapping) that is not valid."""


class RobotFileError(FileError):
    """A robot description (file or mapping) that is not valid."""


class TaskFileError(FileError):
    """A CoBRA task or solution file (or mapping) that is not valid, or that asks for
    something acdm cannot honour (the message says which and what would be valid)."""


class ModelError(AcdmError):
    """A robot that cannot be turned into a kinematic model, or a computation on it
    that was given inputs of the wrong shape or kind."""


class JointLimitError(ModelError):
    """Joint values outside the ranges of their modules (with ``check_limits="error"``,
    or ``--strict`` on the command line); the message names each joint, its value and
    its range."""


class NotSupportedError(ModelError):
    """A valid description whose model this version of ``acdm`` cannot build yet."""


class AcdmWarning(UserWarning):
    """Input that ``acdm`` accepted after correcting it (e.g. a joint axis that was not
    a unit vector and was normalised); the message says what was changed and where."""


class JointLimitWarning(AcdmWarning):
    """Joint values outside the ranges of their modules (``check_limits="warn"``, the
    default): the result is computed, and the message says which joints and by how much.

    Attributes:
        detail: Which joints, their values and ranges (the message without the advice
            on what to do, which differs between the library and the command line).
    """

    def __init__(self, detail: str, advice: str = "") -> None:
        super().__init__(detail + advice)
        self.detail = detail


class ModuleDataWarning(AcdmWarning):
    """Physically inconsistent data of a module database, used as given: the data is
    the vendor's and a user cannot fix it (IMPROV's ``L5``: an inertia whose principal
    moments break the triangle inequality). The message names the module, the numbers
    and where they are. ``--strict`` on the command line, ``strict=True`` of
    :func:`acdm.load` and :func:`acdm.load_catalog`, or
    ``warnings.simplefilter("error", ModuleDataWarning)`` make it an error
    (:class:`CatalogError` / :class:`RobotFileError` with the key path).

    Attributes:
        module: The module type's name (the command line says each module's once).
    """

    def __init__(self, message: str, module: str = "") -> None:
        super().__init__(message)
        self.module = module


class UrdfError(FileError):
    """A URDF or MJCF file (XML) that cannot be read: malformed XML, a missing or
    duplicate element, a cyclic tree, a zero axis, a value that is not a finite
    number. The key path names the element (``joint[elbow].axis.xyz``)."""


class TableError(FileError):
    """A D-H table file (CSV or YAML) that cannot be read."""


__all__ += ["JointLimitError", "JointLimitWarning", "ModuleDataWarning", "TableError",
            "TaskFileError", "UrdfError"]
