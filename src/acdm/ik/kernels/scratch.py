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
``float64[::1]`` and ``float64[:, ::1]``, the types of ``np.empty`` arrays, so the
kernels they are passed to compile once for both.
"""

from __future__ import annotations

from typing import Any

import numba
import numpy as np
from numba.extending import intrinsic
from numpy.typing import NDArray

from acdm.kinematics.kernels.jit import jit_inline

__all__ = ["mat", "vec"]

Array = NDArray[np.float64]
_types: Any = numba.types
_carray: Any = numba.carray  # type: ignore[attr-defined]


def _address_of(typingctx: Any, base: Any, offset: Any) -> Any:
    """The address of entry ``offset`` of ``base`` (a C-ordered float64 array, read flat)."""
    if not (isinstance(base, _types.Array) and base.dtype == _types.float64
            and base.layout == "C"):
        return None
    sig = _types.CPointer(_types.float64)(base, _types.intp)

    def codegen(context: Any, builder: Any, signature: Any, args: Any) -> Any:
        array = context.make_array(signature.args[0])(context, builder, args[0])
        return builder.gep(array.data, [args[1]])

    return sig, codegen


_address: Any = intrinsic(_address_of)

@jit_inline
def vec(base: Array, offset: int, n: int) -> Array:
    """``base[offset:offset + n]`` without a reference count (see the module docstring).

    >>> import numpy as np
    >>> from acdm.ik.kernels.scratch import vec
    >>> base = np.arange(6.0)
    >>> vec(base, 2, 3).tolist()
    [2.0, 3.0, 4.0]
    """
    return _carray(_address(base, offset), n)  # type: ignore[no-any-return]


@jit_inline
def mat(base: Array, offset: int, rows: int, cols: int) -> Array:
    """``base[offset:offset + rows·cols].reshape(rows, cols)`` without a reference count.

    >>> import numpy as np
    >>> from acdm.ik.kernels.scratch import mat
    >>> base = np.arange(8.0)
    >>> mat(base, 2, 2, 3).tolist()
    [[2.0, 3.0, 4.0], [5.0, 6.0, 7.0]]
    """
    return _carray(_address(base, offset), (rows, cols))  # type: ignore[no-any-return]
