"""Module types as data: the built-in catalog and user catalog files.

>>> from acdm.catalog import builtin_catalog
>>> t1 = builtin_catalog()["Type1"]
>>> t1.kind.value, t1.envelope, t1.joint.rated_effort, t1.surface_codes
('R', (146.0, 146.0, 293.0), 580.0, (1, 2, 3, 4, 5))
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from acdm.lazy import lazy_exports

if TYPE_CHECKING:
    from acdm.catalog.builtin import builtin_catalog
    from acdm.catalog.types import Catalog, Joint, MassProperties, ModuleType, Pose
    from acdm.catalog.user import load_catalog
else:  # the names load their module on first use (acdm.lazy)
    __getattr__, __dir__ = lazy_exports(__name__, {
        "acdm.catalog.builtin": ["builtin_catalog"],
        "acdm.catalog.types": ["Catalog", "Joint", "MassProperties", "ModuleType", "Pose"],
        "acdm.catalog.user": ["load_catalog"],
    })

__all__ = [
    "Catalog",
    "Joint",
    "MassProperties",
    "ModuleType",
    "Pose",
    "builtin_catalog",
    "load_catalog",
]
