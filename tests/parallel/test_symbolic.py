"""The symbolic loop-closure equations vanish at assembled configurations."""

from __future__ import annotations

import numpy as np
import pytest
import sympy

from tests.parallel.helpers import robot


def _rpy(T: np.ndarray) -> tuple[float, float, float]:
    R = T[:3, :3]
    return (float(np.arctan2(R[2, 1], R[2, 2])), float(-np.arcsin(R[2, 0])),
            float(np.arctan2(R[1, 0], R[0, 0])))


@pytest.mark.parametrize(("name", "q"), [("five-bar", [1.2, 1.9]), ("planar-3rpr", None)])
def test_equations_vanish_at_an_assembly_and_not_elsewhere(name: str, q: list[float] | None
                                                           ) -> None:
    r = robot(name)
    res = r.fkine(q if q is not None else r.home().q_actuated, seeds=0)
    sym = r.symbolic()
    values = {s: res.q[r.model.leg_joints[i]] + float(off)
              for i, (s, off) in enumerate(zip(sym.symbols, sym.offsets, strict=True))}
    values.update(zip(sym.platform_symbols, [*res.platform[:3, 3], *_rpy(res.platform)],
                      strict=True))
    residual = [float(e.subs(values)) for e in sym.equations]
    assert max(abs(v) for v in residual) <= 1e-9
    values[sym.platform_symbols[0]] += 1.0
    assert max(abs(float(e.subs(values))) for e in sym.equations) >= 0.5
    assert str(sym.symbols[0]).startswith("theta_")
    assert all(isinstance(e, sympy.Expr) for e in sym.equations)
