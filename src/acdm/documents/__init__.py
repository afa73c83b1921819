"""Reading user files as data: YAML/JSON documents with the line of every key, safe XML,
and pydantic validation errors turned into one located error.

Every reader of a user file (catalogs, robot files, design inventories and tasks, URDF)
builds on :func:`load_document` (data plus locations) and :func:`raise_validation_error`
(pydantic errors to one :class:`~acdm.errors.FileError` with key path and line). Nothing
here knows what the documents mean; that is the business of the layers above.
"""

from __future__ import annotations

from acdm.documents.validation import raise_validation_error
from acdm.documents.yamlsource import Document, load_document

__all__ = ["Document", "load_document", "raise_validation_error"]
