"""Symbolic transforms ``A_1 … A_n`` and ``T`` from the same steps as the numeric model.

Joint symbols follow the paper: an R instance ``R^i`` has the angle ``θ_i`` and a D
instance ``D^i`` the displacement ``d_i``; the joints of a module with several
joints ``N^i`` are ``θ_i.1``, ``θ_i.2``, … (one ``A_i`` for the whole module). For
an instance with explicit D-H parameters the symbol is the *whole* D-H variable, offset
included (``θ_i = q_i + θ_offset_i``), which is how Equations (3)–(8) are written; the
relation to ``q`` is kept in :attr:`SymbolicModel.offsets`.

The model is lazy: :func:`symbolic_model` builds the ``A_i`` (cheap, linear in the
number of modules); ``T`` is computed on first use, as a product of simplified
factors (:mod:`acdm.symbolic.factored`) or written out in one matrix.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from acdm.description import RobotDescription
from acdm.kinematics.backend import SYMPY
from acdm.kinematics.chain import Chain, symbolic_fk
from acdm.kinematics.model import KinematicModel
from acdm.kinematics.steps import MDH, joint_kind
from acdm.symbolic.factored import DEFAULT_MAX_TERMS, Factor, factor_product, multiply_out
from acdm.symbolic.simplify import simplify_entry

__all__ = ["EXPANDED_MAX_TERMS", "SymbolicModel", "simplify_entry", "symbolic_model"]

EXPANDED_MAX_TERMS = 20_000
"""Largest ``T`` (estimated terms) that :attr:`SymbolicModel.T` writes out in one matrix
unless asked to with ``expanded(max_terms=None)``."""


@dataclass(frozen=True)
class SymbolicModel:
    """Exact sympy matrices of a serial robot; ``T`` is computed when first asked for.

    The ``A_i`` are built at once. ``T`` comes in two forms, each computed on first use
    and kept: :attr:`factors`, a product of simplified factors whose cost grows about
    linearly with the number of modules, and :attr:`T`, the same product written out
    in one matrix. For an arm of up to about 7 joints they are the same matrix.

    Attributes:
        names: Instance names, one per ``A_i`` (``R1`` …).
        symbols: Joint symbols in joint order (``θ_1`` … or ``d_i``).
        offsets: For each joint, the constant ``c`` with ``symbol = q + c``.
        A: One 4×4 ``sympy.Matrix`` per instance, in expression order.
        base: Constant base transform (identity when the file gives none).
        tool: Constant tool transform (identity when the file gives none).
        length_unit: Unit of the translation entries.
        simplify: Whether ``T`` is contracted into sum-angle terms (else only expanded).
    """

    names: tuple[str, ...]
    symbols: tuple[Any, ...]
    offsets: tuple[Any, ...]
    A: tuple[Any, ...]
    base: Any
    tool: Any
    length_unit: str
    simplify: bool = True
    _cache: dict[Any, Any] = field(default_factory=dict, compare=False, repr=False)

    def factored(self, *, max_terms: int | None = DEFAULT_MAX_TERMS,
                 progress: bool | None = False) -> tuple[Factor, ...]:
        """``T = F_1 ⋯ F_m``: runs of parallel axes, neighbours multiplied out while a
        factor stays within ``max_terms`` terms (``None``: one factor, ``0``: the runs
        apart); see :func:`acdm.symbolic.factored.factor_product`. Kept once computed.

        Args:
            max_terms: Budget of a factor, in terms of its 12 entries.
            progress: Progress bar on standard error (``None``: when it is a terminal).
        """
        key = ("factors", max_terms)
        if key not in self._cache:
            self._cache[key] = factor_product(self.A, self.symbols, self.base, self.tool,
                                              simplify=self.simplify, max_terms=max_terms,
                                              progress=progress)
        factors: tuple[Factor, ...] = self._cache[key]
        return factors

    @property
    def factors(self) -> tuple[Factor, ...]:
        """``T`` as a product of simplified factors (:meth:`factored`, default budget)."""
        return self.factored()

    def expanded(self, *, max_terms: int | None = EXPANDED_MAX_TERMS,
                 progress: bool | None = False) -> Any:
        """``base · A_1 ⋯ A_n · tool`` written out in one matrix, simplified.

        Args:
            max_terms: Refuse a matrix of more (estimated) terms; ``None``: no limit
                (the size grows geometrically with the number of turning joints).
            progress: Progress bar on standard error (``None``: when it is a terminal).

        Raises:
            ModelError: It would have more than ``max_terms`` terms.
        """
        factors = self.factored(progress=progress)
        if len(factors) == 1:
            return factors[0].matrix
        if "expanded" not in self._cache:
            self._cache["expanded"] = multiply_out(factors, max_terms=max_terms,
                                                   progress=progress)
        return self._cache["expanded"]

    @property
    def T(self) -> Any:
        """``base · A_1 ⋯ A_n · tool``, simplified, in one matrix (:meth:`expanded`)."""
        return self.expanded()

    def substitute(self, q: Any) -> Any:
        """``T`` with joint values ``q`` (in the joint order), as a sympy Matrix: the
        factors substituted, then multiplied."""
        values = {s: qi + off for s, qi, off in zip(self.symbols, q, self.offsets, strict=True)}
        factors = self.factors
        M = factors[0].matrix.subs(values)
        for f in factors[1:]:
            M = M * f.matrix.subs(values)
        return M


def symbolic_model(description: RobotDescription, model: KinematicModel, *,
                   simplify: bool = True,
                   end_effector: str | int | None = None) -> SymbolicModel:
    """The symbolic model of the chain from the base to one end effector.

    Only the ``A_i`` are built here; ``T`` is computed when first asked for.

    Args:
        description: The robot description (for instance names and positions).
        model: Its kinematic model (same steps as the numeric FK: one source of truth).
        simplify: Trigonometric simplification of ``T`` (entries of ``A_i`` are exact
            as built).
        end_effector: For a tree, which end effector (name or index).
    """
    import sympy

    branch = model.branch(end_effector)
    names, symbols, offsets = [], [], []
    A: list[Any] = []
    for index in branch.segments:
        seg = model.segments[index]
        inst = description.instance(seg.instance)
        values = []
        if seg.joint is not None:
            label = inst.term.position if inst.term.position is not None else seg.joint + 1
            kind = next(joint_kind(step) for step in seg.steps if joint_kind(step) is not None)
            part = "" if seg.part == 0 else f".{seg.part}"
            symbol = sympy.Symbol(f"theta_{label}{part}" if kind == "R" else f"d_{label}{part}",
                                  real=True)
            offset = sympy.Integer(0)
            for step in seg.steps:
                if isinstance(step, MDH) and step.joint is not None:
                    offset = SYMPY.const(step.theta if step.joint == "R" else step.d)
            symbols.append(symbol)
            offsets.append(offset)
            values.append(symbol - offset)
        M = symbolic_fk(Chain(seg.steps), values)
        if seg.part > 1:  # one A_i per module: the parts of a module with several joints
            A[-1] = A[-1] * M
            continue
        names.append(seg.instance)
        A.append(M)
    base = symbolic_fk(Chain(model.base), [])
    tool = symbolic_fk(Chain(model.tool), [])
    return SymbolicModel(names=tuple(names), symbols=tuple(symbols), offsets=tuple(offsets),
                         A=tuple(A), base=base, tool=tool, length_unit=model.length_unit,
                         simplify=simplify)
