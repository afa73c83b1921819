"""The symbolic model at the size of real modular robots (issue 21): step ``symbolic``.

Chains of Type3 joints each on the previous one's side surface 2 (``R1_2 · … · Rn_2``,
consecutive axes perpendicular: the worst case, no sum angles to contract) of 6, 12
and 24 joints, timed side by side in one run: ``robot.symbolic()`` and its ``T`` (the
model's form, :attr:`SymbolicModel.factors`) on a fresh robot each repeat, the sizes
taking turns, sympy's cache cleared before each. Also measured, not targets: the same
with ``T`` written out in one matrix (:attr:`SymbolicModel.T`, whose size grows
geometrically), the other chain families of tests/symbolic/chains.py at 24 joints, and
the LaTeX and generated FK code of the 24-joint model.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np
from report import Row
from sympy.core.cache import clear_cache

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from tests.symbolic.chains import chain  # noqa: E402

from acdm.symbolic.codegen import generate_fk  # noqa: E402
from acdm.symbolic.latex import model_equations  # noqa: E402
from acdm.symbolic.model import SymbolicModel  # noqa: E402

TARGETS = {12: 10.0, 24: 60.0}
"""Most time for n joints, as a multiple of the time for 6."""


def _once(n: int, what: Callable[[SymbolicModel], object], family: str = "side") -> float:
    robot = chain(family, n)  # built outside the timed region (file, catalog, model)
    robot.model  # noqa: B018
    clear_cache()  # sympy's: each repeat computes from scratch
    t0 = time.perf_counter()
    what(robot.symbolic())
    return time.perf_counter() - t0


def _medians(sizes: tuple[int, ...], what: Callable[[SymbolicModel], object], repeats: int
             ) -> dict[int, float]:
    got: dict[int, list[float]] = {n: [] for n in sizes}
    for _ in range(repeats):
        for n in sizes:
            got[n].append(_once(n, what))
    return {n: float(np.median(v)) for n, v in got.items()}


def _factors(sym: SymbolicModel) -> object:
    return sym.factors


def _one_matrix(sym: SymbolicModel) -> object:
    return sym.T


def symbolic_rows(repeats: int) -> list[Row]:
    """Rows for benchmarks/RESULTS.md: 12 and 24 joints against 6."""
    _once(6, _factors)  # warm-up: sympy's import and caches
    t = _medians((6, 12, 24), _factors, repeats)
    rows = []
    for n, limit in TARGETS.items():
        ratio = t[n] / t[6]
        rows.append(Row(f"symbolic model, {n} Type3 joints on side surfaces: symbolic() + T "
                        "(factored), time vs 6 joints", f"{t[n]:.3f} s", f"6 joints: {t[6]:.3f} s",
                        ratio, f"≤ {limit:g}×", ratio <= limit))
    whole = _medians((6, 9, 12), _one_matrix, max(1, repeats // 2))
    for n in (9, 12):
        rows.append(Row(f"symbolic model, {n} Type3 joints on side surfaces: symbolic() + T in "
                        "one matrix (SymbolicModel.T, fully expanded), time vs 6 joints",
                        f"{whole[n]:.3f} s", f"6 joints: {whole[6]:.3f} s", whole[n] / whole[6],
                        "measured, no target", None))
    others = {f: float(np.median([_once(24, _factors, f) for _ in range(3)]))
              for f in ("top", "prismatic", "spatial", "mixed")}
    rows.append(Row("symbolic model, 24 joints of the other chains of tests/symbolic/chains.py: "
                    "symbolic() + T (factored)", "; ".join(f"{f} {t:.3f} s"
                                                           for f, t in others.items()),
                    "—", None, "measured, no target", None))
    sym = chain("side", 24).symbolic()
    sym.factors  # noqa: B018
    t0 = time.perf_counter()
    model_equations(sym)
    t1 = time.perf_counter()
    generate_fk(sym)
    t2 = time.perf_counter()
    rows.append(Row("symbolic model, 24 Type3 joints on side surfaces: LaTeX of the A_i and "
                    "the factored T; generated FK code", f"{t1 - t0:.3f} s; {t2 - t1:.3f} s",
                    "—", None, "measured, no target", None))
    return rows
