"""The configuration language: grammar, expression tree, parser and printers."""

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
