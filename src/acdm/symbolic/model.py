"""Symbolic transforms ``A_1 … A_n`` and ``T`` from the same steps as the numeric model.

Joint symbols follow the paper: an R instance ``R^i`` has the angle ``θ_i`` and a D
instance ``D^i`` the displacement ``d_i``; the joints of a module with several
joints ``N^i`` are ``θ_i.1``, ``θ_i.2``, … (one ``A_i`` for the whole module). For an
instance with explicit D-H parameters the symbol is the *whole* D-H variable, offset included
(``θ_i = q_i + θ_offset_i``), which is how Equations (3)–(8) are written; the
relation to ``q`` is kept in :attr:`SymbolicModel.offsets`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from acdm.description import RobotDescription
from acdm.kinematics.backend import SYMPY
from acdm.kinematics.chain import Chain, symbolic_fk
from acdm.kinematics.model import KinematicModel
from acdm.kinematics.steps import MDH, joint_kind

__all__ = ["SymbolicModel", "symbolic_model"]


@dataclass(frozen=True)
class SymbolicModel:
    """Exact sympy matrices of a serial robot.

    Attributes:
        names: Instance names, one per ``A_i`` (``R1`` …).
        symbols: Joint symbols in joint order (``θ_1`` … or ``d_i``).
        offsets: For each joint, the constant ``c`` with ``symbol = q + c``.
        A: One 4×4 ``sympy.Matrix`` per instance, in expression order.
        base: Constant base transform (identity when the file gives none).
        tool: Constant tool transform (identity when the file gives none).
        T: ``base · A_1 ⋯ A_n · tool``, simplified.
        length_unit: Unit of the translation entries.
    """

    names: tuple[str, ...]
    symbols: tuple[Any, ...]
    offsets: tuple[Any, ...]
    A: tuple[Any, ...]
    base: Any
    tool: Any
    T: Any
    length_unit: str

    def substitute(self, q: Any) -> Any:
        """``T`` with joint values ``q`` (in the joint order), as a sympy Matrix."""
        values = {s: qi + off for s, qi, off in zip(self.symbols, q, self.offsets, strict=True)}
        return self.T.subs(values)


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
    from sympy.simplify.fu import TR10i

    if not getattr(e, "free_symbols", None):
        return e
    e = sympy.expand(e)
    for _ in range(8):
        contracted = TR10i(e)
        if contracted == e:
            break
        e = contracted
    return e


def _simplify(M: Any) -> Any:
    return M.applyfunc(simplify_entry)


def symbolic_model(description: RobotDescription, model: KinematicModel, *,
                   simplify: bool = True,
                   end_effector: str | int | None = None) -> SymbolicModel:
    """The symbolic model of the chain from the base to one end effector.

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
    T = base
    for M in A:
        T = T * M
    T = T * tool
    T = _simplify(T) if simplify else T.applyfunc(sympy.expand)
    return SymbolicModel(names=tuple(names), symbols=tuple(symbols), offsets=tuple(offsets),
                         A=tuple(A), base=base, tool=tool, T=T, length_unit=model.length_unit)
