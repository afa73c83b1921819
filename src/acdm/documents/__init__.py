"""Reading user files as data: YAML/JSON documents with the line of every key, safe XML,
and pydantic validation errors turned into one located error.

Every reader of a user file (catalogs, robot files, design inventories and tasks, URDF)
builds on :func:`load_document` (data plus locations) and :func:`raise_validation_error`
(pydantic errors to one :class:`~acdm.errors.FileError` with key path and line). Nothing
here knows what the documents mean; that is the business of the layers above.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from acdm.lazy import lazy_exports

if TYPE_CHECKING:
    from acdm.documents.validation import raise_validation_error
    from acdm.documents.yamlsource import Document, load_document
else:  # the names load their module on first use (acdm.lazy)
    __getattr__, __dir__ = lazy_exports(__name__, {
        "acdm.documents.validation": ["raise_validation_error"],
        "acdm.documents.yamlsource": ["Document", "load_document"],
    })

__all__ = ["Document", "load_document", "raise_validation_error"]
