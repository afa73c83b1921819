"""What keeps the kernels' first compile short (issue 31; the figures are in the docstring of
acdm.kinematics.kernels.warm): kernels are not inlined at numba's level (numba types an
inlined body again at every call site; LLVM inlines instead, ``forceinline``), every entry
point is compiled for exactly one signature, and the helpers only kernels call have no
Python wrapper to build. (A few small helpers of the collision tests are the exception
to the first rule, see acdm.kinematics.kernels.jit.jit_numba_inline.) Timings are not
asserted (they depend on the machine)."""

from __future__ import annotations

import importlib
import sys
from typing import Any

import pytest

numba = pytest.importorskip("numba")

from acdm.cli.kernel_notice import groups  # noqa: E402


def _dispatchers() -> list[tuple[str, Any]]:
    """Every numba dispatcher of acdm, once the groups' modules are imported."""
    for group in groups():
        for name in group.modules:
            importlib.import_module(name)
    out = []
    for name, module in sorted(sys.modules.items()):
        if not name.startswith("acdm.") or module is None:
            continue
        for attr, value in vars(module).items():
            if (isinstance(value, numba.core.registry.CPUDispatcher)
                    and value.py_func.__module__ == name):
                out.append((f"{name}.{attr}", value))
    return out


def test_only_the_collision_tests_small_helpers_are_inlined_at_numbas_level() -> None:
    found = _dispatchers()
    assert len(found) > 50  # the groups' kernels and helpers were found
    inlined = {n for n, d in found if d.targetoptions.get("inline", "never") != "never"}
    # measurably faster numba-inlined than LLVM-inlined (acdm.kinematics.kernels.jit)
    assert inlined <= {f"acdm.collision.{n}" for n in (
        "gjk._support", "gjk._project", "gjk._at", "obb.separated", "kernel._centre",
        "kernel._box_sphere", "kernel._status", "kernel.unpack", "kernel.unpack_parts",
        "kernel._decide")}
    # the GJK its three callers share is compiled once
    assert "acdm.collision.gjk.gjk" not in inlined


def test_every_entry_point_has_exactly_one_signature() -> None:
    entries = [(n, d) for n, d in _dispatchers() if not d._can_compile]
    assert len(entries) >= 10
    assert {n: len(d.signatures) for n, d in entries if len(d.signatures) != 1} == {}


def test_the_helpers_of_the_ik_solver_have_no_python_wrapper() -> None:
    from acdm.ik.kernels import linalg_kernel, lm_kernel

    for helper in (lm_kernel.solve_in, lm_kernel._evaluate, linalg_kernel.normal):
        assert helper.targetoptions.get("no_cpython_wrapper") is True
    assert lm_kernel.solve_batch.targetoptions.get("no_cpython_wrapper") is not True


def test_the_collision_helpers_are_compiled_once() -> None:
    # A helper typed for other argument types is compiled again whole (a literal
    # constant argument does it to a helper numba does not inline). Counted in numba's
    # cache index (what was compiled, in whichever process) and in this process.
    found = dict(_dispatchers())
    shared = ["acdm.collision.gjk." + n for n in (
        "gjk", "_closest", "_inside", "shapes_apart", "shapes_overlap", "distance_bound")]
    shared.append("acdm.collision.kernel._pair_status")
    compiled = {n: max(len(found[n]._cache._cache_file._load_index()),
                       len(found[n].signatures)) for n in shared}
    assert compiled == dict.fromkeys(shared, 1)
