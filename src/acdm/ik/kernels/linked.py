"""Kernels compiled once and called by symbol, not compiled again in every caller.

numba links a compiled callee's LLVM code into each caller and optimises and
machine-compiles it again there (``CPUCodeLibrary.finalize``), so a large solver called
from four entry points, through a few levels of helpers, is compiled a dozen times: most
of the closed forms' and the IK solver's first compile (issue 31). :func:`jit_linked`
compiles a function for one signature (cached like every kernel), registers its machine
code under a name of its own (``llvmlite.binding.add_symbol``, as numba does for its C
helpers) and returns an intrinsic that calls it there: the callers declare the symbol
and call it with numba's own calling convention (exceptions propagate, arrays are passed
as numba passes them), so its code is compiled exactly once, whatever calls it.

A caller loaded from numba's cache calls whatever is registered under the name, so
the name carries a hash of the signature and the callers must not outlive an edit of
their callees: numba's cache of a function is valid while *its own* source file is
unchanged, so a caller whose file was not edited would call a callee compiled anew
with another signature (a symbol it cannot find: a crash, tested). :func:`jit_linked`
and :func:`jit_entry` (the entry points calling linked functions) therefore cache
under a stamp of every source file the IK kernels are compiled from (:data:`STAMP`):
editing any of them compiles them all again, which numba's own stamp would not (it
left a caller with its callee's old code). Hand-written, as numba offers no way to call a compiled
function without linking its code (``cfunc`` takes C types only, not arrays); the
machinery is numba's own (``call_conv.call_function``, as numba's ``call_internal``).
A linked function cannot be inlined into its callers: meant for functions large enough
that a call costs nothing next to their work.
"""

from __future__ import annotations

import hashlib
import inspect
import types
from collections.abc import Callable
from pathlib import Path
from typing import Any, TypeVar, cast

import numba
from llvmlite import binding as ll  # type: ignore[import-untyped]
from numba.core import cgutils
from numba.extending import intrinsic

from acdm.kinematics.kernels.jit import plain

__all__ = ["STAMP", "jit_entry", "jit_helper", "jit_linked"]

F = TypeVar("F", bound=Callable[..., Any])
_cg: Any = cgutils  # untyped

_OPTIONS: dict[str, Any] = {"cache": True, "nogil": True, "error_model": "numpy",
                            "forceinline": False, "no_cpython_wrapper": True,
                            "no_cfunc_wrapper": True}


def jit_helper(fn: F) -> F:
    """A small helper only kernels call: compiled lazily, always inlined by LLVM (as
    :func:`~acdm.kinematics.kernels.jit.jit_inline`) and without the wrappers that let
    Python or C call it. The wrappers cost more to compile than such a helper (30
    helpers of tuple arithmetic: 4.6 s of CPU with them, 1.6 s without; issue 31)."""
    return cast(F, plain(numba.njit(**{**_OPTIONS, "forceinline": True})(fn)))


def _sources() -> list[Path]:
    ik = Path(__file__).resolve().parents[1]
    closed = [ik / "closed" / f"{name}.py"
              for name in ("subproblem5", "subproblem6", "subproblem6_degenerate")]
    return (sorted((ik / "kernels").glob("*.py")) + closed
            + sorted((ik.parent / "kinematics" / "kernels").glob("*.py")))


#: Name, time and size of every source file of the IK kernels (this folder, the
#: reference code of subproblems 5 and 6, the kinematics kernels they call).
STAMP: tuple[tuple[str, int, int], ...] = tuple(
    (p.name, p.stat().st_mtime_ns, p.stat().st_size) for p in _sources())


def _compile(fn: Callable[..., Any], signature: Any, options: dict[str, Any]) -> Any:
    """``numba.njit(signature, **options)(fn)``, cached under :data:`STAMP` as well as
    numba's stamp of ``fn``'s own file."""
    dispatcher = numba.njit(**options)(fn)
    if options.get("cache"):  # the file numba's index records and checks on load
        index = dispatcher._cache._cache_file
        index._source_stamp = (index._source_stamp, STAMP)
    dispatcher.compile(signature)
    dispatcher.disable_compile()
    return dispatcher


def jit_entry(signature: Any) -> Callable[[F], F]:
    """:func:`acdm.kinematics.kernels.jit.jit` for an entry point that calls linked
    functions: cached under :data:`STAMP` too (the module docstring)."""
    def wrap(fn: F) -> F:
        return cast(F, _compile(fn, signature, {"cache": True, "nogil": True,
                                                 "error_model": "numpy",
                                                 "forceinline": False}))

    return wrap


def _symbol(fn: Callable[..., Any], signature: Any) -> str:
    digest = hashlib.sha256(str(signature).encode()).hexdigest()[:12]
    return f"acdm.linked.{fn.__module__}.{fn.__qualname__}.{digest}"


def jit_linked(signature: Any, name: str | None = None, cache: bool = True
               ) -> Callable[[F], F]:
    """Compile a function for ``signature`` (a numba signature with its return type) and
    return the intrinsic that calls it by symbol (callable only from kernels; the
    compiled dispatcher is its ``dispatcher`` attribute).

    Args:
        signature: The one signature (arguments given another type that numba can
            convert, such as an int for a float, are converted).
        name: Compile the function under this name (a copy of it, with its own cache
            files: for a function also compiled otherwise, such as the IK solver the
            design kernels call with other array layouts).
        cache: Cache the machine code (``False`` for functions defined in tests).
    """

    def wrap(fn: F) -> F:
        if name is not None:
            copy = types.FunctionType(fn.__code__, fn.__globals__, name, fn.__defaults__)
            copy.__qualname__ = name
            copy.__module__ = fn.__module__
            fn = cast(F, copy)
        dispatcher = _compile(fn, signature, {**_OPTIONS, "cache": cache})
        (sig,) = dispatcher.signatures
        cres = dispatcher.overloads[sig]
        symbol = _symbol(fn, cres.signature)
        ll.add_symbol(symbol, cres.library.get_pointer_to_function(cres.fndesc.llvm_func_name))
        restype, argtypes = cres.signature.return_type, cres.signature.args

        def typed(typingctx: Any, args: tuple[Any, ...]) -> Any:
            if len(args) != len(argtypes):
                return None
            for got, want in zip(args, argtypes, strict=True):
                if got != want and typingctx.can_convert(got, want) is None:
                    return None
            call_sig = restype(*argtypes)

            def codegen(context: Any, builder: Any, sig: Any, values: Any) -> Any:
                values = [context.cast(builder, v, t, w)
                          for v, t, w in zip(values, sig.args, argtypes, strict=True)]
                fnty = context.call_conv.get_function_type(restype, argtypes)
                callee = _cg.get_or_insert_function(builder.module, fnty, symbol)
                status, result = context.call_conv.call_function(
                    builder, callee, restype, argtypes, values)
                with _cg.if_unlikely(builder, status.is_error):
                    context.call_conv.return_status_propagate(builder, status)
                return result

            return call_sig, codegen

        # numba's intrinsics take named parameters (no *args): the typing function is
        # made with the function's own parameter names (identifiers of acdm's code)
        params = list(inspect.signature(fn).parameters)
        if not all(p.isidentifier() for p in params):
            raise TypeError(f"{fn.__qualname__}: parameters must be plain names")
        names = ", ".join(params)
        space: dict[str, Any] = {"typed": typed}
        # safe: the text is built from the parameter names of a kernel function of
        # acdm's own source (checked to be identifiers above), never from a user's file
        exec(f"def typer(typingctx, {names}):\n    return typed(typingctx, ({names},))\n",
             space)
        typer = space["typer"]
        typer.__name__ = fn.__name__
        typer.__qualname__ = fn.__qualname__
        typer.__module__ = fn.__module__
        linked = intrinsic(typer)
        linked.dispatcher = dispatcher  # type: ignore[attr-defined]
        linked.__doc__ = fn.__doc__
        return cast(F, linked)

    return wrap
