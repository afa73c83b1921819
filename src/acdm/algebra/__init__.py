"""The configuration language: grammar, expression tree, parser and printers."""

from typing import TYPE_CHECKING

from acdm.lazy import lazy_exports

if TYPE_CHECKING:
    from acdm.algebra.ast import (
        MAX_DEPTH,
        Cross,
        Expr,
        Kind,
        Parallel,
        Serial,
        Span,
        Term,
        cross,
        iter_nodes,
        parallel,
        serial,
    )
    from acdm.algebra.checks import check_expression, positions
    from acdm.algebra.parser import MAX_TERMS, parse
    from acdm.algebra.printers import format_tree, to_ascii, to_latex, to_unicode
else:  # the names load their module on first use (acdm.lazy)
    __getattr__, __dir__ = lazy_exports(__name__, {
        "acdm.algebra.ast": ["Cross", "Expr", "Kind", "MAX_DEPTH", "Parallel", "Serial", "Span",
                             "Term", "cross", "iter_nodes", "parallel", "serial"],
        "acdm.algebra.checks": ["check_expression", "positions"],
        "acdm.algebra.parser": ["MAX_TERMS", "parse"],
        "acdm.algebra.printers": ["format_tree", "to_ascii", "to_latex", "to_unicode"],
    })

__all__ = [
    "MAX_DEPTH",
    "MAX_TERMS",
    "Cross",
    "Expr",
    "Kind",
    "Parallel",
    "Serial",
    "Span",
    "Term",
    "check_expression",
    "cross",
    "format_tree",
    "iter_nodes",
    "parallel",
    "parse",
    "positions",
    "serial",
    "to_ascii",
    "to_latex",
    "to_unicode",
]
