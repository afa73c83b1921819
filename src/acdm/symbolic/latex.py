"""LaTeX of the symbolic model, typeset as the paper does (``c\\theta_{1}``, ``s\\theta_{1}``),
or in the short notation (``c_{1}``, ``s_{23}``), or as sympy writes it (:data:`NOTATIONS`)."""

from __future__ import annotations

import re
from typing import Any

from acdm.errors import ModelError
from acdm.symbolic.model import SymbolicModel

__all__ = ["NOTATIONS", "compact", "expr_latex", "factors_latex", "matrix_latex",
           "model_equations"]

#: How sines and cosines of joint angles are written: ``paper`` (``s\\theta_{1}``,
#: ``c\\theta_{23}`` for ``sin(θ2 + θ3)``, as the paper does), ``short`` (``s_{1}``,
#: ``c_{23}``) or ``sympy`` (``\\sin{\\left(\\theta_{1} \\right)}``).
NOTATIONS = ("paper", "short", "sympy")

_INDEXED = re.compile(r"^[A-Za-z]+_\{?(\d+)\}?$")


def _indices(arg: Any) -> tuple[str, str] | None:
    """``(latex of the angle's symbol letter part, its indices)`` of ``θ_i`` or of a sum
    ``θ_i + θ_j + …`` (each once, coefficient 1), else ``None``."""
    import sympy

    terms = arg.args if isinstance(arg, sympy.Add) else (arg,)
    if not all(isinstance(t, sympy.Symbol) for t in terms):
        return None
    found = [_INDEXED.match(t.name) for t in terms]
    if not all(found):
        return None
    letters = {t.name.split("_")[0] for t in terms}
    if len(letters) != 1:
        return None
    digits = "".join(m.group(1) for m in found if m is not None)
    return sympy.latex(sympy.Symbol(letters.pop())), digits


def compact(M: Any, notation: str = "paper") -> Any:
    """``M`` (a sympy expression or matrix) with ``cos``/``sin`` of a joint angle, or of
    a sum of joint angles, replaced by symbols written in ``notation``
    (:data:`NOTATIONS`)."""
    import sympy

    if notation not in NOTATIONS:
        raise ModelError(f"notation must be one of {', '.join(NOTATIONS)}, got {notation!r}")
    if notation == "sympy":
        return M
    mapping = {}
    for fn, letter in ((sympy.cos, "c"), (sympy.sin, "s")):
        for atom in M.atoms(fn):
            (arg,) = atom.args
            if isinstance(arg, sympy.Symbol) and _INDEXED.match(arg.name) is None:
                mapping[atom] = sympy.Symbol(f"{letter}{sympy.latex(arg)}")
                continue
            got = _indices(arg)
            if got is None:
                continue
            symbol, digits = got
            name = f"{letter}{symbol}_{{{digits}}}" if notation == "paper" \
                else f"{letter}_{{{digits}}}"
            mapping[atom] = sympy.Symbol(name)
    return M.xreplace(mapping)


def expr_latex(expr: Any, notation: str = "paper") -> str:
    """A sympy expression as LaTeX in ``notation`` (:data:`NOTATIONS`)."""
    import sympy

    return str(sympy.latex(compact(expr, notation)))


def matrix_latex(M: Any, *, compact: bool = True, notation: str = "paper") -> str:
    """A sympy matrix as a LaTeX ``bmatrix`` (``compact=False``: as sympy writes it).

    >>> import sympy
    >>> t = sympy.Symbol("theta_1")
    >>> matrix_latex(sympy.Matrix([[sympy.cos(t), -sympy.sin(t)], [0, 420]]))
    '\\\\begin{bmatrix}c\\\\theta_{1} & - s\\\\theta_{1}\\\\\\\\0 & 420\\\\end{bmatrix}'
    >>> matrix_latex(sympy.Matrix([[sympy.cos(t)]]), notation="short")
    '\\\\begin{bmatrix}c_{1}\\\\end{bmatrix}'
    """
    import sympy

    body = _compact(M, notation) if compact else M
    return str(sympy.latex(body, mat_delim="", mat_str="bmatrix"))


_compact = compact


def factors_latex(model: SymbolicModel, *, compact: bool = True, notation: str = "paper"
                  ) -> str:
    """``T`` as LaTeX: one matrix, or the product of its factors' matrices side by side
    when it is factored (:attr:`SymbolicModel.factors`)."""
    return " ".join(matrix_latex(f.matrix, compact=compact, notation=notation)
                    for f in model.factors)


def model_equations(model: SymbolicModel, *, compact: bool = True, notation: str = "paper"
                    ) -> list[tuple[str, str]]:
    """``(name, LaTeX)`` pairs: ``A_1 = …`` for every instance, then ``T = …``; a factored
    ``T`` is ``T = F_1 ⋯ F_m`` followed by ``F_k = A_i ⋯ A_j = …`` for every factor."""
    def tex(M: Any) -> str:
        return matrix_latex(M, compact=compact, notation=notation)

    out = []
    for i, (name, A) in enumerate(zip(model.names, model.A, strict=True), start=1):
        out.append((f"A_{i}", f"A_{{{i}}} = {tex(A)}  % {name}"))
    factors = model.factors
    if len(factors) == 1:
        out.append(("T", f"T = {tex(factors[0].matrix)}"))
        return out
    out.append(("T", "T = " + " ".join(f"F_{{{k}}}" for k in range(1, len(factors) + 1))))
    for k, f in enumerate(factors, start=1):
        out.append((f"F_{k}", f"F_{{{k}}} = {f.latex} = "
                    f"{tex(f.matrix)}"))
    return out
