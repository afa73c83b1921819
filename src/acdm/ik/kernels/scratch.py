"""Views of one block of memory for the scratch arrays of the compiled solvers, without
reference counting (numba; imported only by the kernels).

A numba array carries a reference count that every slice, every call taking the array
and every return changes with an atomic instruction; on one target (a 6-joint arm, a
few dozen small arrays) those updates and the allocations cost more than the
arithmetic of a solve. :func:`vec` and :func:`mat` give C-ordered views of a
contiguous float64 block at an offset the way ``numba.carray`` views a raw pointer:
without a reference count (numba skips the count of an array whose memory it does not
own). Hand-written because numba has no such view of an array it owns; the address
comes from an ``intrinsic``, numba's documented extension point.

The block must outlive its views: take them of an argument of the function (its caller
holds it) or of an array that stays in use after the views' last use. Views are
``float64[::1]`` and ``float64[:, ::1]`` (:func:`ivec`, :func:`uvec`: ``int64[::1]``,
``uint64[::1]`` of the same 8-byte entries), the types of ``np.empty`` arrays, so the
kernels they are passed to compile once for both. Only kernels can call them (no
Python wrappers: they cost more to compile than the views; tests/ik/kernels/test_scratch.py
calls them through a kernel).
"""

from __future__ import annotations

from typing import Any

import numba
import numpy as np
from numba.extending import intrinsic
from numpy.typing import NDArray

from acdm.ik.kernels.linked import jit_helper

__all__ = ["ivec", "mat", "uvec", "vec"]

Array = NDArray[np.float64]
_types: Any = numba.types
_carray: Any = numba.carray  # type: ignore[attr-defined]


def _address_intrinsic(dtype: Any) -> Any:
    """An intrinsic ``(base, offset)`` → the address of entry ``offset`` of ``base`` (a
    C-ordered float64 array, read flat) as a pointer to ``dtype`` (8 bytes)."""
    def address_of(typingctx: Any, base: Any, offset: Any) -> Any:
        if not (isinstance(base, _types.Array) and base.dtype == _types.float64
                and base.layout == "C"):
            return None
        sig = _types.CPointer(dtype)(base, _types.intp)

        def codegen(context: Any, builder: Any, signature: Any, args: Any) -> Any:
            array = context.make_array(signature.args[0])(context, builder, args[0])
            at = builder.gep(array.data, [args[1]])
            return builder.bitcast(at, context.get_value_type(signature.return_type))

        return sig, codegen

    return intrinsic(address_of)


_address: Any = _address_intrinsic(_types.float64)
_int_address: Any = _address_intrinsic(_types.int64)
_uint_address: Any = _address_intrinsic(_types.uint64)


@jit_helper
def vec(base: Array, offset: int, n: int) -> Array:
    """``base[offset:offset + n]`` without a reference count (see the module docstring)."""
    return _carray(_address(base, offset), n)  # type: ignore[no-any-return]


@jit_helper
def mat(base: Array, offset: int, rows: int, cols: int) -> Array:
    """``base[offset:offset + rows·cols].reshape(rows, cols)`` without a reference count."""
    return _carray(_address(base, offset), (rows, cols))  # type: ignore[no-any-return]


@jit_helper
def ivec(base: Array, offset: int, n: int) -> NDArray[np.int64]:
    """:func:`vec` as int64 (the block's float64 entries reinterpreted)."""
    return _carray(_int_address(base, offset), n)  # type: ignore[no-any-return]


@jit_helper
def uvec(base: Array, offset: int, n: int) -> NDArray[np.uint64]:
    """:func:`vec` as uint64 (the block's float64 entries reinterpreted)."""
    return _carray(_uint_address(base, offset), n)  # type: ignore[no-any-return]
