"""The loop-closure equations of a closed-chain robot as exact sympy expressions.

Built from the same steps as the numeric model (one source of truth, through
:func:`acdm.kinematics.chain.symbolic_fk`). For arc ``i`` with end frame
``X_r · E_i(θ)`` (``X_r`` its root platform, or the identity for the base piece) and
platform anchor ``A_i``, the loop closes when

    ``X_r · E_i(θ) − X_t · A_i = 0``,   ``X = Trans(x, y, z) · Rz(γ) · Ry(β) · Rx(α)``

``X`` is a platform pose in the base frame, with symbols ``x_P, y_P, z_P`` (length
unit) and roll-pitch-yaw ``α_P, β_P, γ_P`` (rad). Joint symbols follow the serial model
(:mod:`acdm.symbolic.model`): ``θ_i`` for ``R^i``, ``d_i`` for ``D^i``; for an instance
with explicit D-H parameters the symbol includes the offset (``θ_i = q_i + offset``).
:attr:`SymbolicLoops.equations` lists the entries of the top three rows that are not
identically zero after simplification (12 per leg at most; six of them independent).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from acdm.description import RobotDescription
from acdm.kinematics.backend import SYMPY
from acdm.kinematics.chain import Chain, symbolic_fk
from acdm.kinematics.steps import MDH, joint_kind
from acdm.kinematics.transforms import pose
from acdm.parallel.model import BASE, ClosedChainModel

__all__ = ["SymbolicLoops", "symbolic_loops"]


@dataclass(frozen=True)
class SymbolicLoops:
    """Exact loop-closure equations.

    Attributes:
        legs: Leg names, one per arc.
        symbols: Joint symbols of every joint in the equations: the loop joints
            (``model.leg_joints`` order), then the serial joints before them.
        offsets: For each, the constant ``c`` with ``symbol = q + c``.
        platform_symbols: ``(x_P, y_P, z_P, α_P, β_P, γ_P)`` of the main platform.
        platform: The main platform's ``X`` as a sympy Matrix in those symbols.
        ends: Each arc's end frame ``E_i`` (sympy Matrix, base frame).
        anchors: Each arc's platform anchor ``A_i`` (exact constant Matrix).
        equations: The scalar equations ``e = 0``, arc by arc.
        equation_legs: For each equation, the index of its arc.
        length_unit: Unit of the translation entries.
        joints: For each symbol, the index of its joint in ``q``.
        platforms: Every platform's ``X`` and its six symbols, by name (with several
            platforms the symbols are ``x_L10 …``).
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
    joints: tuple[int, ...] = ()
    platforms: dict[str, tuple[Any, tuple[Any, ...]]] = field(default_factory=dict)


def _platform_symbols(model: ClosedChainModel) -> list[tuple[Any, ...]]:
    import sympy

    out = []
    for name in model.platforms:
        tag = "P" if model.n_platforms == 1 else name
        out.append(tuple(sympy.symbols(f"x_{tag} y_{tag} z_{tag} alpha_{tag} beta_{tag} "
                                       f"gamma_{tag}", real=True)))
    return out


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
    psyms = _platform_symbols(model)
    Xs = [pose(ps[:3], ps[3:], SYMPY) for ps in psyms]
    symbols: dict[int, tuple[Any, Any]] = {}
    ends, anchors, equations, owners = [], [], [], []
    for i, arc in enumerate(model.arcs):
        values = []
        joint_steps = [st for st in arc.chain.steps if joint_kind(st) is not None]
        for j, step in zip(arc.joints, joint_steps, strict=True):
            if j not in symbols:
                inst = by_name[model.joint_names[j]]
                label = inst.term.position if inst.term.position is not None else j + 1
                sym = sympy.Symbol(f"theta_{label}" if model.joint_kinds[j] == "R"
                                   else f"d_{label}", real=True)
                off = sympy.Integer(0)
                if isinstance(step, MDH):
                    off = SYMPY.const(step.theta if step.joint == "R" else step.d)
                symbols[j] = (sym, off)
            sym, off = symbols[j]
            values.append(sym - off)
        E = symbolic_fk(arc.chain, values)
        if arc.root != BASE:
            E = Xs[arc.root] * E
        A = symbolic_fk(Chain(arc.anchor), [])
        if simplify:
            E = E.applyfunc(simplify_entry)
        G = (Xs[arc.target] * A).applyfunc(sympy.expand)
        ends.append(E)
        anchors.append(A)
        for r in range(3):
            for c in range(4):
                e = E[r, c] - G[r, c]
                if e.free_symbols or sympy.expand(e) != 0:
                    equations.append(e)
                    owners.append(i)
    order = [j for j in model.leg_joints if j in symbols] + \
        [j for j in symbols if j not in model.leg_joints]
    return SymbolicLoops(legs=tuple(arc.name for arc in model.arcs),
                         symbols=tuple(symbols[j][0] for j in order),
                         offsets=tuple(symbols[j][1] for j in order),
                         platform_symbols=psyms[model.main], platform=Xs[model.main],
                         ends=tuple(ends), anchors=tuple(anchors), equations=tuple(equations),
                         equation_legs=tuple(owners), length_unit=model.length_unit,
                         joints=tuple(order),
                         platforms={n: (Xs[p], psyms[p]) for p, n in enumerate(model.platforms)})
