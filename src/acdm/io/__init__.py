"""File formats: robot files, URDF and MJCF export, URDF and D-H import.

The document layer these readers build on is :mod:`acdm.documents`; its names are
re-exported here for compatibility.
"""

from __future__ import annotations

from acdm.documents import Document, load_document, raise_validation_error

__all__ = ["Document", "load_document", "raise_validation_error"]
