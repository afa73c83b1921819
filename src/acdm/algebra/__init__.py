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

__all__ = [
    "MAX_DEPTH",
    "Cross",
    "Expr",
    "Kind",
    "Parallel",
    "Serial",
    "Span",
    "Term",
    "cross",
    "iter_nodes",
    "parallel",
    "serial",
]
