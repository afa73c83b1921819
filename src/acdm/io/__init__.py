"""File formats: robot files, URDF and MJCF export, URDF and D-H import.

The document layer these readers build on is :mod:`acdm.documents`; its names are
re-exported here for compatibility (loaded on first use, as every package's names are:
:mod:`acdm.lazy`).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from acdm.documents import Document, load_document, raise_validation_error

__all__ = ["Document", "load_document", "raise_validation_error"]


def __getattr__(name: str) -> Any:
    # Outside this package, so not through acdm.lazy (lazy_loader attaches submodules only).
    if name in __all__:
        import acdm.documents

        return getattr(acdm.documents, name)
    raise AttributeError(f"module 'acdm.io' has no attribute {name!r}")
