"""LaTeX of the symbolic model, typeset as the paper does (``c\\theta_{1}``, ``s\\theta_{1}``)."""

from __future__ import annotations

from typing import Any

from acdm.symbolic.model import SymbolicModel

__all__ = ["factors_latex", "matrix_latex", "model_equations"]


def _compact(M: Any) -> Any:
    """Replace ``cos(θ_i)``/``sin(θ_i)`` of a single symbol by ``cθ_i``/``sθ_i`` symbols."""
    import sympy

    mapping = {}
    for fn, letter in ((sympy.cos, "c"), (sympy.sin, "s")):
        for atom in M.atoms(fn):
            (arg,) = atom.args
            if isinstance(arg, sympy.Symbol):
                mapping[atom] = sympy.Symbol(f"{letter}{sympy.latex(arg)}")
    return M.xreplace(mapping)


def matrix_latex(M: Any, *, compact: bool = True) -> str:
    """A sympy matrix as a LaTeX ``bmatrix``.

    >>> import sympy
    >>> t = sympy.Symbol("theta_1")
    >>> matrix_latex(sympy.Matrix([[sympy.cos(t), -sympy.sin(t)], [0, 420]]))
    '\\\\begin{bmatrix}c\\\\theta_{1} & - s\\\\theta_{1}\\\\\\\\0 & 420\\\\end{bmatrix}'
    """
    import sympy

    return str(sympy.latex(_compact(M) if compact else M, mat_delim="", mat_str="bmatrix"))


def factors_latex(model: SymbolicModel, *, compact: bool = True) -> str:
    """``T`` as LaTeX: one matrix, or the product of its factors' matrices side by side
    when it is factored (:attr:`SymbolicModel.factors`)."""
    return " ".join(matrix_latex(f.matrix, compact=compact) for f in model.factors)


def model_equations(model: SymbolicModel, *, compact: bool = True) -> list[tuple[str, str]]:
    """``(name, LaTeX)`` pairs: ``A_1 = …`` for every instance, then ``T = …``; a factored
    ``T`` is ``T = F_1 ⋯ F_m`` followed by ``F_k = A_i ⋯ A_j = …`` for every factor."""
    out = []
    for i, (name, A) in enumerate(zip(model.names, model.A, strict=True), start=1):
        out.append((f"A_{i}", f"A_{{{i}}} = {matrix_latex(A, compact=compact)}  % {name}"))
    factors = model.factors
    if len(factors) == 1:
        out.append(("T", f"T = {matrix_latex(factors[0].matrix, compact=compact)}"))
        return out
    out.append(("T", "T = " + " ".join(f"F_{{{k}}}" for k in range(1, len(factors) + 1))))
    for k, f in enumerate(factors, start=1):
        out.append((f"F_{k}", f"F_{{{k}}} = {f.latex} = "
                    f"{matrix_latex(f.matrix, compact=compact)}"))
    return out
