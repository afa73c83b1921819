"""Reading user files: YAML/JSON documents with locations, and validation errors.

Robot and catalog readers build on :func:`load_document` (data plus the line of
every key) and :func:`raise_validation_error` (pydantic errors to one
:class:`~acdm.errors.FileError` with key path and line).
"""

from __future__ import annotations

from acdm.io.validation import raise_validation_error
from acdm.io.yamlsource import Document, load_document

__all__ = ["Document", "load_document", "raise_validation_error"]
