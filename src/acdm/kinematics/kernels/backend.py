"""Which kernels run: compiled (numba) when it imports, else plain numpy.

numba is imported on the first kinematic call, not by ``import acdm``. The choice can
be forced with :func:`select` or, before the first call, the environment variable
``ACDM_KERNELS`` (``numba``, ``numpy`` or ``auto``, the default).

>>> select("numpy").name
'numpy'
>>> active().name
'numpy'
>>> _ = select("auto")
"""

from __future__ import annotations

import os
from collections.abc import Callable
from dataclasses import dataclass
from types import ModuleType
from typing import Any

from acdm.errors import AcdmError, quote

__all__ = ["ACTIVE", "PARALLEL_MIN", "Kernels", "active", "numba_available", "select"]

#: Batches of at least this many rows are shared by threads on every core
#: (:mod:`acdm.kinematics.kernels.threads`); smaller ones stay on one, where starting threads would
#: cost more than they save. Set it very large to stay on one core.
PARALLEL_MIN = 32768

Kernel = Callable[..., bool]


@dataclass(frozen=True)
class Kernels:
    """One set of kernels (see :mod:`acdm.kinematics.kernels.fk_kernel` for their arguments).

    Attributes:
        name: ``"numba"`` or ``"numpy"``.
        fk_one, fk_batch: Forward kinematics of one joint vector and of a batch.
        jac_one, jac_batch: Geometric Jacobians.
        modules: The modules they come from.
    """

    name: str
    fk_one: Kernel
    fk_batch: Kernel
    jac_one: Kernel
    jac_batch: Kernel
    modules: tuple[ModuleType, ...]


def _from(name: str, fk: Any, jac: Any) -> Kernels:
    return Kernels(name, fk.fk_one, fk.fk_batch, jac.jac_one, jac.jac_batch, (fk, jac))


def _numpy() -> Kernels:
    from acdm.kinematics.kernels import numpy_kernels

    return _from("numpy", numpy_kernels, numpy_kernels)


def _numba() -> Kernels:
    from acdm.kinematics.kernels import warm

    warm.load(warm.GROUP)  # compiles once (saying so), else loads from numba's cache
    from acdm.kinematics.kernels import fk_kernel, jacobian_kernel

    return _from("numba", fk_kernel, jacobian_kernel)


#: The kernels in use (one item once chosen); read it through :func:`active`.
ACTIVE: list[Kernels] = []


def numba_available() -> bool:
    """Whether numba can be imported here."""
    try:
        import numba  # noqa: F401
    except ImportError:
        return False
    return True


def select(name: str = "auto") -> Kernels:
    """Choose the kernels: ``"numba"``, ``"numpy"`` or ``"auto"`` (numba if it imports).

    Raises:
        AcdmError: an unknown name, or ``"numba"`` where numba does not import.
    """
    if name not in ("auto", "numba", "numpy"):
        raise AcdmError(f"unknown kernels {quote(name)}; valid: auto, numba, numpy")
    if name == "numba" and not numba_available():
        raise AcdmError("numba is not installed (pip install numba); use 'numpy' or 'auto'")
    chosen = _numpy() if name == "numpy" or not numba_available() else _numba()
    ACTIVE[:] = [chosen]
    return chosen


def active() -> Kernels:
    """The kernels in use (chosen on first call from ``ACDM_KERNELS``)."""
    if not ACTIVE:
        wanted = os.environ.get("ACDM_KERNELS", "auto").strip().lower() or "auto"
        select(wanted if wanted in ("numba", "numpy") else "auto")
    return ACTIVE[0]
