"""The symbolic model (sympy): per-module matrices, their product, LaTeX, code."""
