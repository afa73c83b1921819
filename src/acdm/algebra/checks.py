"""Semantic checks on expression trees, for parsed text and for trees built in code.

The tree constructors already refuse what can never be built (``×`` with a link or
with a serial/parallel operand, a parallel group with fewer than two branches, nesting
beyond ``MAX_DEPTH``). :func:`check_expression` adds the rules that concern the
expression as a whole: every module instance has its own position number, and a
position number may be left out only when the expression is a single module.

>>> from acdm.algebra.ast import Kind, Term, serial
>>> try:
...     check_expression(serial(Term(Kind.R, 1), Term(Kind.D, 1)))
... except ExpressionError as error:
...     print(error.message)
position number 1 is used twice (R¹ and D¹); each module instance needs its own position number
"""

from __future__ import annotations

from acdm.algebra.ast import Expr, Span, Term
from acdm.errors import ExpressionError

__all__ = ["check_expression", "positions"]


def positions(expr: Expr) -> tuple[int | None, ...]:
    """Position numbers of the module instances of ``expr``, in expression order.

    >>> from acdm.algebra.ast import Kind, Term, cross, serial
    >>> positions(serial(Term(Kind.R, 3), cross(Term(Kind.R, 1), Term(Kind.D, 2))))
    (3, 1, 2)
    """
    return tuple(term.position for term in expr.terms())


def _where(span: Span | None) -> str:
    return "" if span is None else f" at {span.line}:{span.column}"


def _error(message: str, span: Span | None, source: str | None) -> ExpressionError:
    if span is None:
        return ExpressionError(message, source=source or "")
    return ExpressionError(message, source=source or "", line=span.line, column=span.column)


def check_expression(expr: Expr, source: str | None = None) -> Expr:
    """Check the whole-expression rules; return ``expr`` unchanged when they hold.

    Args:
        expr: The expression tree (parsed or built in code).
        source: The text ``expr`` was parsed from, if any; errors then show a caret
            under the offending term (terms carry their :class:`~acdm.algebra.ast.Span`).

    Returns:
        ``expr`` itself.

    Raises:
        ExpressionError: A position number is used by two terms (both are named), or
            a term without a position number stands among other terms.

    >>> from acdm.algebra.ast import Kind, Term, serial
    >>> check_expression(Term(Kind.R)) == Term(Kind.R)
    True
    >>> try:
    ...     check_expression(serial(Term(Kind.R), Term(Kind.L, 2)))
    ... except ExpressionError as error:
    ...     print(error.message[:45])
    position number required: R has none; when an
    """
    terms = expr.terms()
    if len(terms) > 1:
        for term in terms:
            if term.position is None:
                raise _error(
                    f"position number required: {term} has none; when an expression has "
                    "more than one module, every module needs a position number, like "
                    f"{term.kind.value}1", term.span, source)
    seen: dict[int, Term] = {}
    for term in terms:
        if term.position is None:
            continue
        first = seen.get(term.position)
        if first is None:
            seen[term.position] = term
            continue
        if first.span is not None and first.span == term.span:
            raise _error(
                f"{term}{_where(term.span)} appears twice in the expression, through a name "
                "used more than once; each module instance may appear only once (define a "
                "copy with its own position numbers)", term.span, source)
        raise _error(
            f"position number {term.position} is used twice ({first}{_where(first.span)} "
            f"and {term}{_where(term.span)}); each module instance needs its own position "
            "number", term.span, source)
    return expr
