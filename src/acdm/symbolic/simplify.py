"""Exact trigonometric simplification of the entries of a product of transforms."""

from __future__ import annotations

from typing import Any

__all__ = ["contract_with", "count_terms", "simplify_entry"]


def simplify_entry(e: Any) -> Any:
    """Expand, then contract sums of products into sum-angle terms
    (``cos a cos b + sin a sin b → cos(a - b)``, sympy's ``fu.TR10i``), to a fixed
    point. Exact, and about 50× faster than ``trigsimp`` on a 6-DOF product with the
    same result on serial chains, whose products only need this rule.

    >>> import sympy
    >>> a, b = sympy.symbols("a b")
    >>> simplify_entry(sympy.cos(a) * sympy.cos(b) - sympy.sin(a) * sympy.sin(b))
    cos(a + b)
    """
    import sympy

    if not getattr(e, "free_symbols", None):
        return e
    return _contract(sympy.expand(e))


def _contract(e: Any) -> Any:
    """``fu.TR10i`` to a fixed point on an expanded expression."""
    from sympy.simplify.fu import TR10i

    for _ in range(8):
        contracted = TR10i(e)
        if contracted == e:
            break
        e = contracted
    return e


def contract_with(e: Any, symbol: Any = None) -> Any:
    """Expand ``e`` and contract into sum angles the terms in which ``symbol`` occurs
    (every term when ``symbol`` is ``None``), leaving the others as they are: one step
    of a planar product ``P · A(symbol)``, where ``P`` is contracted already and only
    the new joint can combine with it.

    The arguments of the sum angles already there are hidden from ``fu.TR10i`` behind
    placeholders while it works (it would otherwise pair up the symbols inside
    ``cos(θ_1 + … + θ_k)`` on every step, a cost growing with the square of ``k``).

    >>> import sympy
    >>> a, b, c = sympy.symbols("a b c")
    >>> P = sympy.cos(a + b)
    >>> contract_with(P * sympy.cos(c) - sympy.sin(a + b) * sympy.sin(c) + sympy.cos(a), c)
    cos(a) + cos(a + b + c)
    """
    import sympy

    e = sympy.expand(e)
    if symbol is not None and not e.has(symbol):
        return e
    new: list[Any] = []
    old: list[Any] = []
    for term in sympy.Add.make_args(e):
        (new if symbol is None or term.has(symbol) else old).append(term)
    part = sympy.Add(*new)
    trig = part.atoms(sympy.cos, sympy.sin)
    hidden = {arg: sympy.Dummy() for f in trig for arg in f.args if arg.is_Add}
    part = _contract(part.xreplace({f: f.func(hidden[f.args[0]]) for f in trig
                                    if f.args[0] in hidden}))
    return sympy.Add(*old) + part.xreplace({d: arg for arg, d in hidden.items()})


def count_terms(e: Any) -> int:
    """How many terms an expanded entry has (0 for an exact zero).

    >>> import sympy
    >>> a = sympy.Symbol("a")
    >>> count_terms(sympy.Integer(0)), count_terms(2 * sympy.cos(a) + 3), count_terms(a)
    (0, 2, 1)
    """
    import sympy

    return 0 if e == 0 else len(sympy.Add.make_args(e))
