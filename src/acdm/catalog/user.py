"""User catalog files: read one and merge it over the built-in catalog (or another).

>>> cat = load_catalog({"modules": {"Tiny": {"kind": "L", "envelope": [40, 40, 50],
...                     "layout": "box", "mass": 0.2}}})
>>> cat["Tiny"].surface().xyz, "Type1" in cat
((Real('0'), Real('0'), Real('50')), True)
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from typing import Any

from acdm.catalog.builtin import builtin_catalog
from acdm.catalog.loader import catalog_from_document
from acdm.catalog.types import Catalog
from acdm.documents.yamlsource import load_document
from acdm.errors import CatalogError

__all__ = ["load_catalog"]


def load_catalog(
    source: str | os.PathLike[str] | Mapping[str, Any],
    *,
    base: Catalog | None = None,
    name: str | None = None,
) -> Catalog:
    """Read a user catalog and merge it over ``base``.

    Args:
        source: A ``.yaml``/``.yml``/``.json`` path, YAML text, or a mapping (see
            :func:`acdm.documents.yamlsource.load_document`).
        base: The catalog the file's types override or extend (see
            :meth:`Catalog.merged_over`); ``None`` means the built-in catalog. Pass
            ``Catalog()`` to get the file's types alone.
        name: What to call the source in messages.

    Returns:
        The merged catalog.

    Raises:
        CatalogError: With file, key path and line, for any invalid content.

    >>> cat = load_catalog({"modules": {"Tiny": {"kind": "L", "envelope": [40, 40, 50],
    ...                     "layout": "box", "mass": 0.2}}})
    >>> cat["Tiny"].surface().xyz, "Type1" in cat
    ((Real('0'), Real('0'), Real('50')), True)
    """
    doc = load_document(source, error=CatalogError, name=name)
    catalog = catalog_from_document(doc)
    return catalog.merged_over(builtin_catalog() if base is None else base)
