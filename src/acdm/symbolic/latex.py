"""LaTeX of the symbolic model, typeset as the paper does (``c\\theta_{1}``, ``s\\theta_{1}``)."""

from __future__ import annotations

from typing import Any

from acdm.symbolic.model import SymbolicModel

__all__ = ["matrix_latex", "model_equations"]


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


def model_equations(model: SymbolicModel, *, compact: bool = True) -> list[tuple[str, str]]:
    """``(name, LaTeX)`` pairs: ``A_1 = …`` for every instance, then ``T = …``."""
    out = []
    for i, (name, A) in enumerate(zip(model.names, model.A, strict=True), start=1):
        out.append((f"A_{i}", f"A_{{{i}}} = {matrix_latex(A, compact=compact)}  % {name}"))
    out.append(("T", f"T = {matrix_latex(model.T, compact=compact)}"))
    return out
