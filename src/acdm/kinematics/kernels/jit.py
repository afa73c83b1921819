"""Typed wrappers of numba's decorators (imported only when the compiled kernels load).

Every kernel is compiled with ``cache=True``: the machine code is written next to the
source (``__pycache__``) or, where that folder is read-only (a system-wide install),
to numba's user-wide cache (``$NUMBA_CACHE_DIR`` if set, else ``~/.cache/numba``), so
later processes load it instead of compiling. Entry points carry explicit signatures
(float64/int64, C order): they compile once, for every robot, and an argument of
another type raises ``TypeError`` instead of compiling a new version. Every decorator
sets ``forceinline`` itself (numba would otherwise take it from the function being
compiled when a helper is first compiled as its callee).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, TypeVar, cast

import numba
from numba import types

__all__ = ["BOOL", "F1", "F2", "F3", "I1", "I2", "U1", "jit", "jit_callee", "jit_inline",
           "jit_inline_callee", "jit_numba_inline", "plain"]

F = TypeVar("F", bound=Callable[..., Any])

#: Argument types of the entry points: bool, float64 arrays of 1–3 dimensions, int64
#: arrays of 1–2 and a uint64 array, all in C order.
BOOL: Any = types.boolean
F1: Any = types.float64[::1]
F2: Any = types.float64[:, ::1]
F3: Any = types.float64[:, :, ::1]
I1: Any = types.int64[::1]
I2: Any = types.int64[:, ::1]
U1: Any = types.uint64[::1]

_OPTIONS: dict[str, Any] = {"cache": True, "nogil": True, "error_model": "numpy"}


def plain(dispatcher: Any) -> Any:
    """Make a lazily compiled ``dispatcher`` compile for its arguments' plain types
    when a kernel calls it: numba types a constant argument as a literal
    (``Literal[int](0)``) and compiled a helper again for every distinct constant it
    was called with (a row reader of the IK searches seventeen times, the search's
    fold-root helper twice for the ``0`` of its first call; issue 31). The literal is
    converted at the call; the compiled code is the same, inlined or not, as the
    constant is propagated once LLVM inlines the helper."""
    template = type(dispatcher).get_call_template
    unliteral: Any = types.unliteral  # untyped

    def get_call_template(args: Any, kws: Any) -> Any:
        return template(dispatcher, tuple(unliteral(a) for a in args),
                        {k: unliteral(v) for k, v in kws.items()})

    dispatcher.get_call_template = get_call_template
    return dispatcher
_CALLEE: dict[str, Any] = {"forceinline": False, "no_cpython_wrapper": True,
                           "no_cfunc_wrapper": True, **_OPTIONS}


def jit(signature: Any) -> Callable[[F], F]:
    """``numba.njit`` with the options above; ``signature`` ``None`` compiles lazily (for
    helpers called only from other kernels)."""
    def wrap(fn: F) -> F:
        if signature is None:
            return cast(F, plain(numba.njit(forceinline=False, **_OPTIONS)(fn)))
        return cast(F, numba.njit(signature, forceinline=False, **_OPTIONS)(fn))

    return wrap


def jit_inline(fn: F) -> F:
    """:func:`jit` ``(None)`` always inlined into its callers by LLVM (``forceinline``:
    the ``alwaysinline`` attribute), so that loops calling it can be vectorised.

    Not numba's ``inline="always"``, which types the function's body again at every call
    site: that cost most of the kernels' first compile (issue 31: 310 → 66 s of CPU with
    the other changes of :mod:`acdm.kinematics.kernels.warm`), for code as fast."""
    return cast(F, plain(numba.njit(forceinline=True, **_OPTIONS)(fn)))


def jit_callee(fn: F) -> F:
    """:func:`jit` ``(None)`` for a function that only other kernels call: no wrappers to
    call it from Python or C are built (they cost compile time, in the function's own
    compile and again in every caller that links its code)."""
    return cast(F, plain(numba.njit(**_CALLEE)(fn)))


def jit_inline_callee(fn: F) -> F:
    """:func:`jit_inline` for a function that only other kernels call: inlined by LLVM,
    and without the wrappers :func:`jit_callee` leaves out."""
    return cast(F, plain(numba.njit(**{**_CALLEE, "forceinline": True})(fn)))


def jit_numba_inline(fn: F) -> F:
    """:func:`jit` inlined at numba's level (``inline="always"``: typed again at each call
    site, costly to compile), for the few helpers where that is measurably faster than
    :func:`jit_inline`: the collision tests' per-pair helpers (with them LLVM-inlined,
    ``in_collision`` took 17–20 % longer on the paper's robot, issue 31)."""
    return cast(F, numba.njit(inline="always", **_OPTIONS)(fn))
