"""The built-in catalog: the paper's joint Types 1-3, the 100 mm link, two linear axes.

The data is in ``builtin.yaml`` next to this file (with the source of every number)
and goes through the same reader and schema as user catalogs.

>>> cat = builtin_catalog()
>>> cat.names
('Type1', 'Type2', 'Type3', 'Link100', 'Linear150', 'Linear300')
>>> round(cat["Type1"].joint.max_speed, 4)  # 35 rpm in rad/s
3.6652
"""

from __future__ import annotations

from functools import cache
from importlib import resources

from acdm.catalog.loader import catalog_from_document
from acdm.catalog.types import Catalog
from acdm.documents.yamlsource import load_document
from acdm.errors import CatalogError

__all__ = ["builtin_catalog"]

_NAME = "acdm/catalog/builtin.yaml"


@cache
def builtin_catalog() -> Catalog:
    """The built-in catalog (read once, then cached; the result is immutable)."""
    text = resources.files("acdm.catalog").joinpath("builtin.yaml").read_text("utf-8")
    if "\n" not in text:  # pragma: no cover - guards load_document's text detection
        raise CatalogError("built-in catalog data is damaged", path=_NAME)
    return catalog_from_document(load_document(text, error=CatalogError, name=_NAME))
