"""Lazy package exports: a package's public names import their module on first use.

Every ``acdm`` package re-exports its main names (``from acdm.catalog import
builtin_catalog``), but importing any of its modules runs the package's
``__init__``; eager re-exports there made ``import acdm.kinematics.forward`` load
pydantic, the built-in catalog and lark (0.75 s of CPU before ``acdm fk`` did any work).
The packages therefore name their exports for type checkers under ``TYPE_CHECKING``
and load them at run time through :func:`lazy_exports`, a typed wrapper of
``lazy_loader.attach`` (scientific-python SPEC 1).

>>> import acdm.catalog, sys
>>> "acdm.catalog.loader" in sys.modules or callable(acdm.catalog.builtin_catalog)
True
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from typing import Any

import lazy_loader

__all__ = ["lazy_exports"]


def lazy_exports(package: str, exports: Mapping[str, Sequence[str]]
                 ) -> tuple[Callable[[str], Any], Callable[[], list[str]]]:
    """The ``__getattr__`` and ``__dir__`` of ``package`` for ``exports``: module
    (absolute name) → the names it gives. A name that is itself a submodule of the module
    (``"acdm.kinematics.kernels": ["backend"]``) loads that submodule.

    Args:
        package: The package's ``__name__``.
        exports: Absolute module name → names the package re-exports from it.

    Returns:
        The package's ``__getattr__`` and ``__dir__`` (the sorted exported names).
    """
    prefix = package + "."
    submod_attrs: dict[str, list[str]] = {}
    for module, names in exports.items():
        if not module.startswith(prefix):
            raise ValueError(f"{module} is not inside {package}")
        submod_attrs[module[len(prefix):]] = list(names)
    getattr_, dir_, _ = lazy_loader.attach(package, submod_attrs=submod_attrs)
    return getattr_, dir_
