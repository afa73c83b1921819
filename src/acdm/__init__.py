"""acdm: Algebraic Configuration Description Method for modular reconfigurable robots."""

from acdm.algebra.parser import parse

__all__ = ["parse"]
