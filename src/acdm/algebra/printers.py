"""Print expression trees: canonical Unicode, ASCII, LaTeX, and an indented tree.

Every printer writes the canonical tree as it is (``+`` branches already sorted), so
equal expressions print identically. :func:`to_unicode` is what ``str(expr)`` returns;
:func:`to_unicode` and :func:`to_ascii` both re-parse to the same tree. Parentheses go
around a parallel group or a multi-DOF joint (``×``) inside a serial chain; nothing else
needs them (``×`` binds tighter than ``·``, which binds tighter than ``+``).

>>> from acdm.algebra.ast import Kind, Term, cross, serial
>>> e = serial(Term(Kind.R, 1), cross(Term(Kind.R, 2), Term(Kind.R, 3)), Term(Kind.L, 4, 2))
>>> to_unicode(e)
'R¹ · (R² × R³) · L⁴₂'
>>> to_ascii(e)
'R1 * (R2 x R3) * L4_2'
>>> to_latex(e)
'R^{1} \\\\cdot (R^{2} \\\\times R^{3}) \\\\cdot L^{4}_{2}'
"""

from __future__ import annotations

from acdm.algebra.ast import Cross, Expr, Parallel, Serial, Term, render
from acdm.algebra.notation import ASCII, LATEX, UNICODE

__all__ = ["format_tree", "to_ascii", "to_latex", "to_unicode"]

def to_unicode(expr: Expr) -> str:
    """The canonical text of ``expr`` (what ``str(expr)`` returns).

    Superscript position, subscript surface, `` · `` serial, `` × `` cross, `` + ``
    parallel.

    >>> from acdm.algebra.ast import Kind, Term, parallel
    >>> to_unicode(parallel(Term(Kind.R, 2), Term(Kind.D, 1, 3)))
    'D¹₃ + R²'
    """
    return render(expr, UNICODE)


def to_ascii(expr: Expr) -> str:
    """``expr`` in plain ASCII: ``R1 * R2 * (R3 x R4) * L5_2``; re-parses to ``expr``.

    >>> from acdm.algebra.ast import Kind, Term, cross
    >>> to_ascii(cross(Term(Kind.R, 1, 2), Term(Kind.D, 3)))
    'R1_2 x D3'
    """
    return render(expr, ASCII)


def to_latex(expr: Expr) -> str:
    """``expr`` as LaTeX math: ``R^{1} \\cdot (R^{2} \\times R^{3})``.

    >>> from acdm.algebra.ast import Kind, Term, serial
    >>> print(to_latex(serial(Term(Kind.R, 1), Term(Kind.L, 2, 1))))
    R^{1} \\cdot L^{2}_{1}
    """
    return render(expr, LATEX)


_LABELS = {Serial: "serial (·)", Cross: "cross (×)", Parallel: "parallel (+)"}


def format_tree(expr: Expr) -> str:
    """An indented tree of the operators of ``expr``, one node per line (for the CLI).

    >>> from acdm.algebra.ast import Kind, Term, cross, serial
    >>> print(format_tree(serial(Term(Kind.R, 1), cross(Term(Kind.R, 2), Term(Kind.R, 3)))))
    serial (·)
    ├─ R¹
    └─ cross (×)
       ├─ R²
       └─ R³
    """

    def label(node: Expr) -> str:
        return UNICODE.term(node) if isinstance(node, Term) else _LABELS[type(node)]

    lines = [label(expr)]
    stack: list[tuple[Expr, str, bool]] = []
    if not isinstance(expr, Term):
        stack.extend((item, "", i == 0) for i, item in enumerate(reversed(expr.items)))
    while stack:
        node, prefix, last = stack.pop()
        lines.append(f"{prefix}{'└─ ' if last else '├─ '}{label(node)}")
        if not isinstance(node, Term):
            inner = prefix + ("   " if last else "│  ")
            stack.extend((item, inner, i == 0) for i, item in enumerate(reversed(node.items)))
    return "\n".join(lines)
