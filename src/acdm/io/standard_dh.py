"""``convention: standard`` in a robot file: its ``dh`` values read as a *standard* D-H
table and converted to the modified (Craig) parameters the model uses.

A published arm (a UR5, a Puma) usually comes as a standard table, ``A_i =
RotZ(θ_i)·TransZ(d_i)·TransX(a_i)·RotX(α_i)``; acdm's ``dh`` is modified, ``A_i =
RotX(α_{i-1})·TransX(a_{i-1})·RotZ(θ_i)·TransZ(d_i)``. Pasting one into the other gives
another robot without any error, so the robot file says which it holds. The conversion
is :func:`acdm.io.dh_import.standard_to_modified` (exact): modified row ``i`` takes
``α, a`` of standard row ``i−1`` and ``θ, d`` of row ``i``; the last ``a, α`` become a
transform before the file's ``tool``. It needs a serial chain in which every instance
has ``dh`` (a standard table describes nothing else).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import replace

import numpy as np

from acdm.algebra.ast import Expr, Kind, Serial, Term, iter_nodes
from acdm.catalog import Pose
from acdm.description import Binding, DHParams
from acdm.errors import RobotFileError
from acdm.exact import Real
from acdm.io.dh_import import DHRow, standard_to_modified

__all__ = ["standard_bindings"]

Fail = Callable[[str, tuple[str | int, ...]], RobotFileError]


def standard_bindings(expression: Expr, bindings: Mapping[str, Binding], tool: Pose | None,
                      fail: Fail) -> tuple[dict[str, Binding], Pose | None]:
    """The bindings with their standard ``dh`` converted to modified, and the tool pose
    with the last row's ``TransX(a)·RotX(α)`` before it.

    Raises:
        RobotFileError: the expression is not a serial chain, or an instance has no
            ``dh`` (at ``convention`` / ``modules.NAME``).
    """
    if any(not isinstance(n, Serial | Term) for n in iter_nodes(expression)):
        raise fail("convention: standard needs a serial chain (only '·' between modules): "
                   "a standard D-H table describes no '×' or '+'; write those with "
                   "convention: modified", ("convention",))
    terms = expression.terms()
    names = [t.name for t in terms]
    rows = []
    for term in terms:
        b = bindings.get(term.name)
        if b is None or b.dh is None:
            raise fail(f"convention: standard reads every instance's dh as a standard D-H "
                       f"row, and {term.name} has none: give it dh {{alpha, a, d, theta}}",
                       ("modules", term.name))
        kind = b.kind if term.kind is Kind.N and b.kind is not None else term.kind
        rows.append(DHRow(kind, b.dh.alpha, b.dh.a, b.dh.d, b.dh.theta, None))
    modified, flange = standard_to_modified(rows)
    out = dict(bindings)
    for name, row in zip(names, modified, strict=True):
        old = bindings[name].dh
        out[name] = replace(bindings[name], dh=DHParams(alpha=row.alpha, a=row.a, d=row.d,
                                                        theta=row.theta,
                                                        flip=old is not None and old.flip))
    return out, _then(flange, tool)


def _then(flange: Pose, tool: Pose | None) -> Pose | None:
    """``flange · tool``: exact when either is the identity, else in floating point."""
    zero = Real(0)
    if all(v == zero for v in (*flange.xyz, *flange.rpy)):
        return tool
    if tool is None or all(v == zero for v in (*tool.xyz, *tool.rpy)):
        return flange
    return Pose.from_matrix(np.asarray(flange.as_matrix()) @ np.asarray(tool.as_matrix()))
