"""``T`` as a product of simplified factors, at a cost linear in the number of modules.

Written out in one matrix, ``T = A_1 ⋯ A_n`` of a chain whose consecutive axes turn
(side-mounted joints) has a number of terms that grows geometrically with ``n`` (about
×1.6 a joint: 108 terms for 6 Type3 joints, 464 for 9, 650,000 expected for 24), so no
simplification of it can be linear. Its exact form stays small as a *product*:

1. **Runs.** ``A_1 … A_n`` split into maximal runs of consecutive instances whose
   revolute axes are parallel (or antiparallel); prismatic joints and links join any
   run, as they turn nothing. Sum angles such as ``cos(θ_2 - θ_3)`` arise only inside
   such a run (a planar sub-chain).
2. **Planar products.** Each run is multiplied out one ``A_i`` at a time; after each
   step the terms with the new joint are contracted into sum angles
   (:func:`~acdm.symbolic.simplify.contract_with`). The entries of a planar product
   stay small, so a run costs about linear in its length.
3. **Composition.** Neighbouring factors are multiplied out (expanded, without the
   costly contraction: across non-parallel axes it finds nothing on the modules'
   axis-aligned geometry) as long as the product stays within ``max_terms`` terms.
   The base transform is folded into the first run and the tool transform into the
   last (contracted with them: a base turned about the first axis gives a sum angle).

The product of the factors is ``T`` exactly. With the default budget a 6- or 7-joint
arm is one factor, ``T`` written out as before (the paper's robot: Equations 3–9 with
``cos(θ_2 - θ_3)``); ``max_terms=None`` multiplies everything out (the fully expanded
form, whose cost grows with its size), ``max_terms=0`` keeps the runs apart.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from acdm.errors import ModelError
from acdm.symbolic.simplify import contract_with, count_terms

__all__ = ["DEFAULT_MAX_TERMS", "Factor", "estimate_terms", "factor_product", "multiply_out",
           "parallel_runs", "size"]

DEFAULT_MAX_TERMS = 300
"""Budget of a factor (terms in its 12 entries): a 7-joint arm of side-mounted joints
(176 terms) stays one matrix, a longer chain becomes several factors."""

PARALLEL_TOL = 1e-9
"""Axes whose unit vectors have a cross product at most this long are parallel."""

Tick = Callable[[int], object]


@dataclass(frozen=True)
class Factor:
    """One factor of ``T``: the instances ``A_first ⋯ A_last`` multiplied out.

    Attributes:
        first: 1-based index of its first ``A_i`` (``last + 1`` when it has none).
        last: 1-based index of its last ``A_i``.
        matrix: The exact 4×4 ``sympy.Matrix``, simplified.
        base: Whether the robot's base transform is multiplied in on the left.
        tool: Whether the robot's tool transform is multiplied in on the right.
    """

    first: int
    last: int
    matrix: Any
    base: bool = False
    tool: bool = False

    def _parts(self, a: Callable[[int], str], dots: str, base: str, tool: str) -> list[str]:
        n = self.last - self.first + 1
        middle = ([a(self.first), dots, a(self.last)] if n > 3 else
                  [a(i) for i in range(self.first, self.last + 1)])
        return ([base] if self.base else []) + middle + ([tool] if self.tool else [])

    @property
    def text(self) -> str:
        """What it is the product of, as plain text.

        >>> Factor(2, 3, None).text, Factor(1, 7, None, tool=True).text
        ('A_2 · A_3', 'A_1 · ⋯ · A_7 · tool')
        """
        return " · ".join(self._parts(lambda i: f"A_{i}", "⋯", "base", "tool")) or "I"

    @property
    def latex(self) -> str:
        r"""What it is the product of, in LaTeX.

        >>> Factor(1, 2, None, base=True).latex
        'T_{\\mathrm{base}} A_{1} A_{2}'
        """
        return " ".join(self._parts(lambda i: f"A_{{{i}}}", r"\cdots", r"T_{\mathrm{base}}",
                                    r"T_{\mathrm{tool}}")) or "I"


def size(M: Any) -> int:
    """Terms in the first three rows of a 4×4 transform (its last row is ``0 0 0 1``)."""
    return sum(count_terms(M[r, c]) for r in range(3) for c in range(4))


def _counts(M: Any) -> NDArray[np.float64]:
    return np.array([[count_terms(M[r, c]) for c in range(4)] for r in range(4)],
                    dtype=np.float64)


def estimate_terms(left: NDArray[np.float64], right: NDArray[np.float64]
                   ) -> NDArray[np.float64]:
    """Term counts of a product from those of its two factors: an upper bound, as
    expanding merges equal terms (floats: a long chain's bound passes 2**63).

    >>> c = np.array([[2, 1, 0, 3], [1, 2, 0, 3], [0, 0, 1, 1], [0, 0, 0, 1]])
    >>> float(estimate_terms(c, c)[:3].sum())
    45.0
    """
    return left @ right


def _axis(A: Any, symbol: Any) -> NDArray[np.float64] | None:
    """The revolute axis of ``A(symbol)`` in the frame before it, or ``None`` when the
    symbol does not turn it (a prismatic joint)."""
    R0 = np.array(A[:3, :3].subs(symbol, 0).evalf(), dtype=np.float64)
    R1 = np.array(A[:3, :3].subs(symbol, 1).evalf(), dtype=np.float64)
    turn = R1 @ R0.T  # rotation by 1 rad about the axis
    v = 0.5 * np.array([turn[2, 1] - turn[1, 2], turn[0, 2] - turn[2, 0],
                        turn[1, 0] - turn[0, 1]])
    norm = float(np.linalg.norm(v))
    return None if norm < 1e-6 else v / norm


def parallel_runs(A: Sequence[Any], symbols: Sequence[Any]) -> list[range]:
    """Maximal runs of consecutive ``A_i`` (0-based ranges) whose revolute axes are
    parallel. The axes are compared in the base frame at ``q = 0``: between two
    revolute joints of a run only prismatic joints and constants act, so parallel at
    one ``q`` is parallel at every ``q``.
    """
    joint_symbols = set(symbols)
    runs: list[range] = []
    start = 0
    frame = np.eye(3)
    run_axis: NDArray[np.float64] | None = None
    for i, M in enumerate(A):
        mine = M.free_symbols & joint_symbols
        axis = None
        if len(mine) > 1:  # a module with several joints: a run of its own
            if i > start:
                runs.append(range(start, i))
            runs.append(range(i, i + 1))
            start, run_axis = i + 1, None
            frame = frame @ np.array(M[:3, :3].subs({x: 0 for x in mine}).evalf(),
                                     dtype=np.float64)
            continue
        if mine:
            (symbol,) = mine
            local = _axis(M, symbol)
            axis = None if local is None else frame @ local
            M0 = M[:3, :3].subs(symbol, 0)
        else:
            M0 = M[:3, :3]
        if axis is not None:
            if run_axis is not None and np.linalg.norm(np.cross(run_axis, axis)) > PARALLEL_TOL:
                runs.append(range(start, i))
                start = i
            run_axis = axis
        frame = frame @ np.array(M0.evalf(), dtype=np.float64)
    runs.append(range(start, len(A)))
    return [r for r in runs if len(r)] or [range(0)]


def _planar(A: Sequence[Any], symbols: set[Any], run: range, simplify: bool, tick: Tick, *,
            left: Any = None, right: Any = None) -> Any:
    """The product of a run, contracted step by step (a joint's step: the terms with its
    angle; a linear axis or a link adds no angle). ``left`` and ``right`` are constant
    transforms (base, tool) multiplied in at its ends; one that turns is contracted
    with the run's angles too."""
    import sympy

    def step(P: Any, M: Any, symbol: Any) -> Any:
        return (P * M).applyfunc(lambda e: contract_with(e, symbol))

    P = sympy.eye(4) if left is None else left
    turned = left is not None and left[:3, :3] != sympy.eye(3)
    for i in run:
        mine = sorted((s for s in A[i].free_symbols & symbols if A[i][:3, :3].has(s)),
                      key=str)
        if simplify and len(mine) > 1:  # a module with several joints: each angle
            P = _multiply(P, A[i])
            for symbol in mine:
                P = P.applyfunc(lambda e, x=symbol: contract_with(e, x))
        elif simplify and (mine or (turned and i == run[0])):
            P = step(P, A[i], mine[0] if mine else None)
        else:
            P = _multiply(P, A[i])
        tick(1)
    if right is None:
        return P
    if simplify and right[:3, :3] != sympy.eye(3):
        return step(P, right, None)
    return _multiply(P, right)


def _multiply(left: Any, right: Any) -> Any:
    import sympy

    return (left * right).applyfunc(sympy.expand)


def factor_product(A: Sequence[Any], symbols: Sequence[Any], base: Any, tool: Any, *,
                   simplify: bool = True, max_terms: int | None = DEFAULT_MAX_TERMS,
                   progress: bool | None = False) -> tuple[Factor, ...]:
    """``base · A_1 ⋯ A_n · tool`` as a product of simplified factors (module docstring).

    Args:
        A: The per-instance transforms (exact 4×4 sympy matrices).
        symbols: The joint symbols (each ``A_i`` holds at most one).
        base: Constant base transform.
        tool: Constant tool transform.
        simplify: Contract sums of products into sum angles inside the runs.
        max_terms: Largest factor made by multiplying neighbours out; ``None``: one
            factor (the fully expanded ``T``); ``0``: the runs alone.
        progress: Progress bar on standard error (``None``: when it is a terminal).

    >>> import sympy
    >>> from acdm.kinematics import MDH, Chain, symbolic_fk
    >>> a, b = sympy.symbols("a b")
    >>> A = [symbolic_fk(Chain((MDH(0, 100, 0, 0),)), [s]) for s in (a, b)]
    >>> (F,) = factor_product(A, [a, b], sympy.eye(4), sympy.eye(4))
    >>> F.text, F.matrix[0, 0]
    ('A_1 · A_2', cos(a + b))
    """
    from tqdm import tqdm

    runs = parallel_runs(A, symbols)
    with tqdm(total=len(A) + len(runs), desc="symbolic T", unit="step", leave=False,
              disable=None if progress is None else not progress) as bar:
        ends = (None if base == _eye() else base, None if tool == _eye() else tool)
        pieces = [_planar(A, set(symbols), run, simplify, bar.update,
                          left=ends[0] if k == 0 else None,
                          right=ends[1] if k == len(runs) - 1 else None)
                  for k, run in enumerate(runs)]
        factors: list[Factor] = []
        current, counts = pieces[0], _counts(pieces[0])
        lo, hi = runs[0].start, runs[0].stop
        for run, piece in zip(runs[1:], pieces[1:], strict=True):
            more = _counts(piece)
            if max_terms is None or float(estimate_terms(counts, more)[:3].sum()) <= max_terms:
                current = _multiply(current, piece)
                counts = _counts(current)
            else:
                factors.append(Factor(lo + 1, hi, current))
                current, counts, lo = piece, more, run.start
            hi = run.stop
            bar.update(1)
        factors.append(Factor(lo + 1, hi, current))
        bar.update(1)
    out = [Factor(f.first, f.last, f.matrix, base=k == 0 and base != _eye(),
                  tool=k == len(factors) - 1 and tool != _eye())
           for k, f in enumerate(factors)]
    return tuple(out)


def _eye() -> Any:
    import sympy

    return sympy.eye(4)


def multiply_out(factors: Sequence[Factor], *, max_terms: int | None,
                 progress: bool | None = False) -> Any:
    """The product of ``factors`` in one expanded matrix.

    Args:
        factors: The factors, in order.
        max_terms: Refuse a product of more (estimated) terms; ``None``: no limit.
        progress: Progress bar on standard error (``None``: when it is a terminal).

    Raises:
        ModelError: The product would have more than ``max_terms`` terms (estimated
            from the factors before any work is done).
    """
    from tqdm import tqdm

    counts = _counts(factors[0].matrix)
    for f in factors[1:]:
        counts = estimate_terms(counts, _counts(f.matrix))
    estimate = float(counts[:3].sum())
    if max_terms is not None and estimate > max_terms:
        raise ModelError(
            f"T written out in one matrix would have about {estimate:,.0f} terms (more than "
            f"max_terms={max_terms:,}); use the factored form (SymbolicModel.factors, "
            f"{len(factors)} factors; what acdm model shows without --expanded), the "
            "generated code (Robot.fk_function), or SymbolicModel.expanded(max_terms=None) "
            "to multiply it out anyway")
    M = factors[0].matrix
    for f in tqdm(factors[1:], desc="T in one matrix", unit="factor", leave=False,
                  disable=None if progress is None else not progress):
        M = _multiply(M, f.matrix)
    return M
