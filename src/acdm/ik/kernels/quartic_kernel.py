"""Subproblems 5 and 6 and the quartic they rest on, compiled from the reference code
itself: :mod:`acdm.ik.closed.subproblem6` (with its degenerate cases,
:mod:`acdm.ik.closed.subproblem6_degenerate`) and :mod:`acdm.ik.closed.subproblem5`
are written in scalar floats and preallocated arrays so that numba compiles them
unchanged. Each function is compiled from its own code object with globals in which
the functions it calls are the compiled ones (numba resolves a global call when it
compiles), so there is one source for both paths and they agree to rounding (numba's
``cmath`` and libm against CPython's; tested to 1e-12).

Compiled lazily, as callees of the quartic family kernels
(:mod:`acdm.ik.kernels.quartic_family_kernel`); cached by numba next to the reference
modules. Only :func:`sp5`, :func:`sp6` and :func:`two_circles` can be called from Python
(the tests compare them with the reference); the helpers they call have no Python or C
wrapper (:func:`~acdm.kinematics.kernels.jit.jit_callee`: the wrappers cost compile
time, issue 31).
"""

from __future__ import annotations

import types
from collections.abc import Callable
from typing import Any

from acdm.ik.closed import subproblem5, subproblem6, subproblem6_degenerate
from acdm.kinematics.kernels.jit import jit, jit_callee

__all__ = ["compiled_from", "sp5", "sp6", "two_circles"]


def compiled_from(modules: tuple[types.ModuleType, ...], names: tuple[str, ...],
                  extra: dict[str, Any], python: tuple[str, ...] = ()
                  ) -> dict[str, Callable[..., Any]]:
    """The functions ``names`` of ``modules`` compiled (lazily) with shared globals: the
    modules' own, the compiled functions in place of the Python ones, and ``extra``.
    Those named in ``python`` can be called from Python; the others only from kernels
    (no wrappers)."""
    space: dict[str, Any] = {}
    for module in modules:
        space.update(vars(module))
    space.update(extra)
    out: dict[str, Callable[..., Any]] = {}
    for name in names:
        fn = next(vars(m)[name] for m in modules if name in vars(m))
        copy = types.FunctionType(fn.__code__, space, name, fn.__defaults__)
        copy.__qualname__ = fn.__qualname__
        copy.__module__ = fn.__module__
        compile_ = jit(None) if name in python else jit_callee
        out[name] = space[name] = compile_(copy)
    return out


_SIX = compiled_from((subproblem6_degenerate, subproblem6),
                     ("_cubic_largest", "_polish", "quartic_real_roots", "_trig_eval",
                      "trig_roots", "trig_coefficients", "residual", "newton", "cost_step",
                      "_one_angle",
                      "split", "least_squares_pair", "two_circles", "_row", "sp6"), {},
                     ("two_circles", "sp6"))
_FIVE = compiled_from((subproblem5,), ("rotate", "_coefficients", "sp5"),
                      {"two_circles": _SIX["two_circles"]}, ("sp5",))

two_circles = _SIX["two_circles"]
sp6 = _SIX["sp6"]
sp5 = _FIVE["sp5"]
