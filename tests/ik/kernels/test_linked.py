"""Kernels compiled once and called by symbol (acdm.ik.kernels.linked): the callers get
the callee's answers and exceptions, carry a declaration of it and not its code, and
the closed forms' and the IK solver's large functions are linked so."""

from __future__ import annotations

import numpy as np
import pytest

numba = pytest.importorskip("numba")

from acdm.ik.kernels.linked import jit_linked  # noqa: E402

_t = numba.types


@jit_linked(_t.float64(_t.float64[::1], _t.float64), cache=False)
def _scaled_sum(a, s):  # type: ignore[no-untyped-def]
    t = 0.0
    for i in range(a.shape[0]):
        a[i] *= s
        t += a[i]
    if t < 0:
        raise ValueError("a negative sum")
    return t


@numba.njit(cache=False)
def _twice(a):  # type: ignore[no-untyped-def]
    return _scaled_sum(a, 2) + _scaled_sum(np.ones(3), 1.0)  # an int converted


@numba.njit(cache=False)
def _once(a):  # type: ignore[no-untyped-def]
    return _scaled_sum(a, 0.5)


def test_callers_get_the_answers_and_the_arrays_written() -> None:
    a = np.arange(4.0)
    assert _twice(a) == 15.0
    assert a.tolist() == [0.0, 2.0, 4.0, 6.0]
    assert _once(a) == 6.0


def test_an_exception_in_the_callee_reaches_the_caller() -> None:
    with pytest.raises(ValueError, match="a negative sum"):
        _once(-np.ones(2))


def test_the_callers_declare_the_callee_and_do_not_compile_it_again() -> None:
    _twice(np.zeros(2))
    _once(np.zeros(2))
    callee = _scaled_sum.dispatcher
    (sig,) = callee.signatures
    name = callee.overloads[sig].fndesc.llvm_func_name
    assert f"@{name}" in callee.inspect_llvm(sig)
    for caller in (_twice, _once):
        ir = caller.inspect_llvm(caller.signatures[0])
        declared = [line for line in ir.splitlines() if "acdm.linked." in line
                    and line.startswith("declare")]
        assert len(declared) == 1 and "_scaled_sum" in declared[0]
        assert f"@{name}" not in ir  # the callee's own function is not in the caller's module


def test_arguments_of_another_type_are_refused() -> None:
    @numba.njit(cache=False)
    def bad(a):  # type: ignore[no-untyped-def]
        return _scaled_sum(a.astype(np.int64), 1.0)

    with pytest.raises(numba.core.errors.TypingError):
        bad(np.zeros(2))


def test_the_large_kernels_are_linked() -> None:
    from acdm.ik.kernels import (
        closed_kernel,
        family_kernel,
        lm_kernel,
        order_kernel,
        quartic_family_kernel,
        quartic_kernel,
    )

    for fn in (closed_kernel._candidates, closed_kernel._all, order_kernel.order,
               family_kernel.spherical,
               family_kernel.three_parallel, family_kernel.arm_wrist,
               quartic_family_kernel.spherical_general,
               quartic_family_kernel.three_parallel_general, quartic_kernel.SP5,
               quartic_kernel.SP6, lm_kernel.solve_in_linked):
        assert len(fn.dispatcher.signatures) == 1
        assert fn.dispatcher.targetoptions.get("no_cpython_wrapper") is True


def test_the_linked_kernels_and_their_callers_are_cached_under_every_source_file() -> None:
    from acdm.ik.kernels import closed_kernel, lm_kernel, pose_kernel
    from acdm.ik.kernels.linked import STAMP

    names = {name for name, _, _ in STAMP}
    assert {"closed_kernel.py", "family_kernel.py", "subproblem6.py", "fk_kernel.py"} <= names
    for dispatcher in (closed_kernel.closed_into, closed_kernel.closed_batch,
                       lm_kernel.solve_batch, pose_kernel.solve_pose,
                       closed_kernel._candidates.dispatcher):
        # numba's stamp of the function's own file, and every file's (an edited callee
        # in another file compiles its callers again: they call it by its symbol)
        assert dispatcher._cache._cache_file._source_stamp[1] == STAMP
        assert not dispatcher._can_compile and len(dispatcher.signatures) == 1
