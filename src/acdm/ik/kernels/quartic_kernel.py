"""Subproblems 5 and 6 and the quartic they rest on, compiled from the reference code
itself: :mod:`acdm.ik.closed.subproblem6` (with its degenerate cases,
:mod:`acdm.ik.closed.subproblem6_degenerate`) and :mod:`acdm.ik.closed.subproblem5`
are written in scalar floats and preallocated arrays so that numba compiles them
unchanged. Each function is compiled from its own code object with globals in which
the functions it calls are the compiled ones (numba resolves a global call when it
compiles), so there is one source for both paths and they agree to rounding (numba's
``cmath`` and libm against CPython's; tested to 1e-12).

Subproblems 5 and 6 (:data:`SP5`, :data:`SP6`) and their large parts (the quartic's
trigonometric roots, the split and least-squares cases, the two circles) are compiled
once each when this module is imported and called by symbol
(:mod:`acdm.ik.kernels.linked`): linked into every caller instead, they were optimised
and machine-compiled again a dozen times (issue 31). The small helpers are compiled as
their callers' code, without wrappers. Cached by numba next to the reference modules.
:func:`sp5`, :func:`sp6` and :func:`two_circles` are copies Python can call (compiled
only when so called: the tests compare them with the reference).
"""

from __future__ import annotations

import types
from collections.abc import Callable
from typing import Any

import numba

from acdm.ik.closed import subproblem5, subproblem6, subproblem6_degenerate
from acdm.ik.kernels.linked import jit_linked
from acdm.kinematics.kernels.jit import jit, jit_callee

__all__ = ["SP5", "SP6", "compiled_from", "sp5", "sp6", "two_circles"]

_t: Any = numba.types
_F1, _F2, _B, _F, _I = _t.float64[::1], _t.float64[:, ::1], _t.boolean, _t.float64, _t.int64
_PAIRS = _t.Tuple((_F2, _I, _B, _B))


def _copy(fn: Any, space: dict[str, Any], qualname: str) -> Any:
    copy = types.FunctionType(fn.__code__, space, fn.__name__, fn.__defaults__)
    copy.__qualname__ = qualname
    copy.__module__ = fn.__module__
    return copy


def compiled_from(modules: tuple[types.ModuleType, ...], names: tuple[str, ...],
                  extra: dict[str, Any], python: tuple[str, ...] = (),
                  linked: tuple[tuple[str, Any], ...] = ()
                  ) -> tuple[dict[str, Any], dict[str, Callable[..., Any]]]:
    """The functions ``names`` of ``modules`` compiled with shared globals: the modules'
    own, the compiled functions in place of the Python ones, and ``extra``: ``(for
    kernels, for Python)``. Those ``linked`` (name and signature, in the order they
    call one another: a function first, then its callers) are compiled once each, at
    once, and called by symbol (:mod:`acdm.ik.kernels.linked`); the others lazily, as
    their callers' code, without wrappers. Those named in ``python`` can also be
    called from Python: a copy compiled lazily when called so (for the tests)."""
    space: dict[str, Any] = {}
    for module in modules:
        space.update(vars(module))
    space.update(extra)
    callable_: dict[str, Callable[..., Any]] = {}
    source = {name: next(vars(m)[name] for m in modules if name in vars(m)) for name in names}
    signatures = dict(linked)
    for name in names:
        fn = source[name]
        if name in python:
            callable_[name] = jit(None)(_copy(fn, space, fn.__qualname__))
        if name not in signatures:
            space[name] = jit_callee(_copy(fn, space, fn.__qualname__))
    for name, signature in linked:  # own cache files: the Python copy has the name
        fn = source[name]
        space[name] = jit_linked(signature)(_copy(fn, space, fn.__qualname__ + "_linked"))
    return {name: space[name] for name in names}, callable_


_SIX = compiled_from((subproblem6_degenerate, subproblem6),
                     ("_cubic_largest", "_polish", "quartic_real_roots", "_trig_eval",
                      "trig_roots", "trig_coefficients", "residual", "newton", "cost_step",
                      "_one_angle",
                      "split", "least_squares_pair", "two_circles", "_row", "sp6"), {},
                     ("two_circles", "sp6"),
                     (("trig_roots", _I(_F1, _F1)),
                      ("split", _t.Tuple((_I, _B))(_F2, _F1, _F, _F2)),
                      ("least_squares_pair", _F2(_F2, _F1, _F2)),
                      ("two_circles", _PAIRS(_F2, _F1, _B, _F)),
                      ("sp6", _PAIRS(_F2, _F2, _F2, _F, _F, _B, _F))))
_FIVE = compiled_from((subproblem5,), ("rotate", "_coefficients", "sp5"),
                      {"two_circles": _SIX[0]["two_circles"]}, ("sp5",),
                      (("sp5", _PAIRS(_F1, _F1, _F1, _F1, _F1, _F1, _F1, _B, _F, _F)),))

#: Subproblems 5 and 6 for the kernels (called by symbol).
SP5, SP6 = _FIVE[0]["sp5"], _SIX[0]["sp6"]
#: The same, and :func:`two_circles`, callable from Python (compiled when so called).
two_circles = _SIX[1]["two_circles"]
sp6 = _SIX[1]["sp6"]
sp5 = _FIVE[1]["sp5"]
