"""The loop-closure equations of a closed-chain robot as exact sympy expressions.

Built from the same steps as the numeric model (one source of truth, through
:func:`acdm.kinematics.chain.symbolic_fk`). For leg ``i`` with end frame ``E_i(θ)``
(carrier frame) and platform anchor ``A_i``, the loop closes when

    ``E_i(θ) − X · A_i = 0``,   ``X = Trans(x, y, z) · Rz(γ) · Ry(β) · Rx(α)``

``X`` is the platform pose in the carrier frame, with symbols ``x_P, y_P, z_P`` (length
unit) and roll-pitch-yaw ``α_P, β_P, γ_P`` (rad). Joint symbols follow the serial model
(:mod:`acdm.symbolic.model`): ``θ_i`` for ``R^i``, ``d_i`` for ``D^i``; for an instance
with explicit D-H parameters the symbol includes the offset (``θ_i = q_i + offset``).
:attr:`SymbolicLoops.equations` lists the entries of the top three rows that are not
identically zero after simplification (12 per leg at most; six of them independent).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from acdm.description import RobotDescription
from acdm.kinematics.backend import SYMPY
from acdm.kinematics.chain import Chain, symbolic_fk
from acdm.kinematics.steps import MDH, joint_kind
from acdm.kinematics.transforms import pose
from acdm.parallel.model import ClosedChainModel

__all__ = ["SymbolicLoops", "symbolic_loops"]


@dataclass(frozen=True)
class SymbolicLoops:
    """Exact loop-closure equations.

    Attributes:
        legs: Leg names (first instances), one per loop.
        symbols: Joint symbols of every leg joint, leg by leg in chain order.
        offsets: For each, the constant ``c`` with ``symbol = q + c``.
        platform_symbols: ``(x_P, y_P, z_P, α_P, β_P, γ_P)``.
        platform: ``X`` as a sympy Matrix in those symbols.
        ends: Each leg's end frame ``E_i`` (sympy Matrix, carrier frame).
        anchors: Each leg's platform anchor ``A_i`` (exact constant Matrix).
        equations: The scalar equations ``e = 0``, leg by leg.
        equation_legs: For each equation, the index of its leg.
        length_unit: Unit of the translation entries.
    """

    legs: tuple[str, ...]
    symbols: tuple[Any, ...]
    offsets: tuple[Any, ...]
    platform_symbols: tuple[Any, ...]
    platform: Any
    ends: tuple[Any, ...]
    anchors: tuple[Any, ...]
    equations: tuple[Any, ...]
    equation_legs: tuple[int, ...]
    length_unit: str


def symbolic_loops(description: RobotDescription, model: ClosedChainModel, *,
                   simplify: bool = True) -> SymbolicLoops:
    """The loop-closure equations of ``model`` (see the module docstring).

    Args:
        description: The robot description (instance positions name the symbols).
        model: Its closed-chain model.
        simplify: Contract sums of products into sum-angle terms (exact).
    """
    import sympy

    from acdm.symbolic.model import simplify_entry

    by_name = {i.name: i for i in description.instances}
    px, py, pz, ra, rb, rg = sympy.symbols("x_P y_P z_P alpha_P beta_P gamma_P", real=True)
    X = pose((px, py, pz), (ra, rb, rg), SYMPY)
    symbols, offsets, ends, anchors, equations, owners = [], [], [], [], [], []
    for i, leg in enumerate(model.legs):
        values = []
        joint_steps = [s for s in leg.chain.steps if joint_kind(s) is not None]
        for j, step in zip(leg.joints, joint_steps, strict=True):
            inst = by_name[model.joint_names[j]]
            label = inst.term.position if inst.term.position is not None else j + 1
            sym = sympy.Symbol(f"theta_{label}" if model.joint_kinds[j] == "R" else f"d_{label}",
                               real=True)
            off = sympy.Integer(0)
            if isinstance(step, MDH):
                off = SYMPY.const(step.theta if step.joint == "R" else step.d)
            symbols.append(sym)
            offsets.append(off)
            values.append(sym - off)
        E = symbolic_fk(leg.chain, values)
        A = symbolic_fk(Chain(leg.anchor), [])
        if simplify:
            E = E.applyfunc(simplify_entry)
        G = X * A
        ends.append(E)
        anchors.append(A)
        G = G.applyfunc(sympy.expand)
        for r in range(3):
            for c in range(4):
                e = E[r, c] - G[r, c]
                if e.free_symbols or sympy.expand(e) != 0:
                    equations.append(e)
                    owners.append(i)
    return SymbolicLoops(legs=tuple(leg.name for leg in model.legs), symbols=tuple(symbols),
                         offsets=tuple(offsets), platform_symbols=(px, py, pz, ra, rb, rg),
                         platform=X, ends=tuple(ends), anchors=tuple(anchors),
                         equations=tuple(equations), equation_legs=tuple(owners),
                         length_unit=model.length_unit)
