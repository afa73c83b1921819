"""User catalog files: read one and merge it over the built-in catalog (or another).

>>> cat = load_catalog({"modules": {"Tiny": {"kind": "L", "envelope": [40, 40, 50],
...                     "layout": "box", "mass": 0.2}}})
>>> cat["Tiny"].surface().xyz, "Type1" in cat
((Real('0'), Real('0'), Real('50')), True)
"""

from __future__ import annotations

import functools
import os
import re
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from acdm.catalog.builtin import builtin_catalog
from acdm.catalog.loader import catalog_from_document, folder_of
from acdm.catalog.portable import catalog_source, is_portable, portable_name, shipped_set
from acdm.catalog.types import Catalog
from acdm.documents.files import read_limited
from acdm.documents.paths import AllowPaths, named_file
from acdm.documents.yamlsource import MAX_BYTES, load_document
from acdm.errors import CatalogError, FileError, quote

__all__ = ["load_catalog", "load_named_catalogs"]

#: A one-line source that names a catalog file rather than holding YAML text (no
#: ``key: value``, no flow collection; ends in a catalog file's suffix).
_FILE_NAME = re.compile(r"(?!.*:\s)[^\n{}\[\]]*\.(?:json|ya?ml)", re.IGNORECASE)

#: A top-level ``modules`` key, in YAML (at the start of a line) or JSON.
_MODULES_KEY = re.compile(r'^["\']?modules["\']?[ \t]*:|"modules"\s*:', re.MULTILINE)


def load_catalog(
    source: str | os.PathLike[str] | Mapping[str, Any],
    *,
    base: Catalog | None = None,
    name: str | None = None,
    strict: bool = False,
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
        strict: Refuse physically inconsistent data (a CoBRA module whose inertia breaks
            the triangle inequality, such as IMPROV's ``L5``); by default the module is
            kept as given, ``ModuleType.defect`` says what is wrong, and a robot using
            it warns (:class:`~acdm.errors.ModuleDataWarning`).

    Returns:
        The merged catalog.

    Raises:
        CatalogError: With file, key path and line, for any invalid content (and, if
            ``strict``, for physically inconsistent data).

    >>> cat = load_catalog({"modules": {"Tiny": {"kind": "L", "envelope": [40, 40, 50],
    ...                     "layout": "box", "mass": 0.2}}})
    >>> cat["Tiny"].surface().xyz, "Type1" in cat
    ((Real('0'), Real('0'), Real('50')), True)
    """
    if isinstance(source, str) and "\n" not in source and (
            is_portable(source) or _FILE_NAME.fullmatch(source.strip())):
        source = catalog_source(source)  # a shipped set's name, or a file that must exist
    if isinstance(source, os.PathLike) or (isinstance(source, str) and "\n" not in source
                                           and os.path.isfile(source)):
        source = catalog_source(source)  # a clear error where the file cannot be read
        path = os.path.abspath(os.fspath(source))
        st = os.stat(path)
        catalog = _read_file(path, name or os.fspath(source), st.st_mtime_ns, st.st_size,
                             strict)
    else:
        catalog = _read(source, name, strict)
    return catalog.merged_over(builtin_catalog() if base is None else base)


def load_named_catalogs(names: Sequence[str], naming_file: str | None, allow_paths: AllowPaths,
                        *, locate: Any, error: type[FileError], confine: bool = True
                        ) -> tuple[Catalog, list[tuple[Path, str]]]:
    """The catalogs a robot file or design inventory names (``catalogs: [...]``), merged
    in order over the built-in catalog, and each file's resolved path and text.

    Each name is a module set that ships with acdm, by its portable name
    (``acdm:improv``, :mod:`acdm.catalog.portable`), or a file in the naming file's
    folder or below, or in ``allow_paths`` (:func:`acdm.documents.paths.named_file`), or
    a path to a shipped set's database (through a link such as a source checkout's
    ``examples/modules/``). A file without a top-level ``modules``
    key is not a catalog and is refused without showing anything of its content (it
    could be any file: a password file, an environment).

    Args:
        names: The names as written.
        naming_file: The naming file's path (``None`` for text or a mapping).
        allow_paths: Further folders allowed.
        locate: ``key_path -> (line, column)`` in the naming file.
        error: The error class of the naming file.
        confine: ``False`` when the names come from a mapping built in code (see
            :func:`~acdm.documents.paths.named_file`).

    Raises:
        FileError: (``error``) a name outside the allowed folders, missing, or not a
            catalog; a portable name of no shipped set (the message lists them).
        CatalogError: An invalid catalog.
    """
    catalog = builtin_catalog()
    texts = []
    for i, name in enumerate(names):
        key_path = ("catalogs", i)
        line, column = locate(key_path)
        if is_portable(name):  # from the installed package, wherever the naming file is
            file = shipped_set(name, path=naming_file or "<mapping>", key_path=key_path,
                               line=line, column=column, error=error)
        else:
            file = _shipped_by_path(name, naming_file) or named_file(
                name, naming_file, allow_paths, key_path=key_path, error=error, line=line,
                column=column, confine=confine)
        raw = read_limited(file, MAX_BYTES, error=error)
        text = raw.decode("utf-8", errors="replace")
        if not _MODULES_KEY.search(text):
            raise error(f"{quote(name)} is not a catalog file: a catalog has a top-level "
                        "'modules' key (nothing of the file is shown)",
                        path=naming_file or "<mapping>", key_path=key_path, line=line,
                        column=column)
        catalog = load_catalog(file, base=catalog)
        texts.append((file, text))
    return catalog, texts


def _shipped_by_path(name: str, naming_file: str | None) -> Path | None:
    """The shipped set's database that the path ``name`` resolves to, or ``None``.

    A shipped set is acdm's own package data, so a link to it (a source checkout's
    ``examples/modules/``) may be followed out of the naming file's folder; any other
    file is checked by :func:`~acdm.documents.paths.named_file`."""
    folder = Path.cwd() if naming_file is None else Path(os.path.abspath(naming_file)).parent
    try:
        resolved = (Path(name) if os.path.isabs(name) else folder / name).resolve()
    except (OSError, ValueError):  # named_file gives the error
        return None
    return resolved if portable_name(resolved) is not None and resolved.is_file() else None


def _read(source: str | os.PathLike[str] | Mapping[str, Any], name: str | None,
          strict: bool = False) -> Catalog:
    from acdm.catalog.cobra_schema import INFINITE_KEYS

    doc = load_document(source, error=CatalogError, name=name, infinite_keys=INFINITE_KEYS)
    return catalog_from_document(doc, folder=folder_of(source), strict=strict)


@functools.lru_cache(maxsize=32)
def _read_file(path: str, name: str | None, mtime: int, size: int, strict: bool) -> Catalog:
    """A catalog file read once per content version (the pure-Python YAML composer that
    locates keys takes about a second for a 50 kB module database). A catalog file's
    warnings (a non-unit joint axis) come on the first read only."""
    del mtime, size  # part of the cache key only
    return _read(path, name, strict)
