"""User catalog files: read one and merge it over the built-in catalog (or another).

>>> cat = load_catalog({"modules": {"Tiny": {"kind": "L", "envelope": [40, 40, 50],
...                     "layout": "box", "mass": 0.2}}})
>>> cat["Tiny"].surface().xyz, "Type1" in cat
((Real('0'), Real('0'), Real('50')), True)
"""

from __future__ import annotations

import functools
import os
from collections.abc import Mapping
from typing import Any

from acdm.catalog.builtin import builtin_catalog
from acdm.catalog.loader import catalog_from_document, folder_of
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
            :func:`acdm.documents.yamlsource.load_document`): an acdm catalog or a CoBRA /
            Timor module database (``modules.json``, :mod:`acdm.catalog.cobra`),
            told apart by content.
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
    if isinstance(source, os.PathLike) or (isinstance(source, str) and "\n" not in source
                                           and os.path.isfile(source)):
        path = os.path.abspath(os.fspath(source))
        st = os.stat(path)
        catalog = _read_file(path, name or os.fspath(source), st.st_mtime_ns, st.st_size)
    else:
        catalog = _read(source, name)
    return catalog.merged_over(builtin_catalog() if base is None else base)


def _read(source: str | os.PathLike[str] | Mapping[str, Any], name: str | None) -> Catalog:
    from acdm.catalog.cobra_schema import INFINITE_KEYS

    doc = load_document(source, error=CatalogError, name=name, infinite_keys=INFINITE_KEYS)
    return catalog_from_document(doc, folder=folder_of(source))


@functools.lru_cache(maxsize=32)
def _read_file(path: str, name: str | None, mtime: int, size: int) -> Catalog:
    """A catalog file read once per content version (the pure-Python YAML composer that
    locates keys takes about a second for a 50 kB module database). A catalog file's
    warnings (a non-unit joint axis) come on the first read only."""
    del mtime, size  # part of the cache key only
    return _read(path, name)
