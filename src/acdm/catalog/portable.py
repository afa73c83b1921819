"""The module sets that ship with acdm, named portably: ``acdm:improv``.

A robot file or design inventory may name a shipped module set in its ``catalogs`` by
``acdm:NAME`` instead of a path; the name is resolved from the installed package
(:mod:`importlib.resources`, the folder ``acdm/catalog/sets/``), so such a file opens
on any machine with acdm installed, beside no other file. The prefix ``acdm:`` is not
a path (a relative file name that starts with it is written ``./acdm:...``), and an
unknown name is refused with the list of the valid ones.

>>> sorted(shipped_sets())
['acdm:geometric-primitives', 'acdm:improv']
>>> is_portable("acdm:improv"), is_portable("modules/improv/modules.json")
(True, False)
>>> shipped_set("acdm:improv").name
'modules.json'
>>> portable_name(shipped_set("acdm:improv"))
'acdm:improv'
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from importlib import resources
from pathlib import Path

from acdm.errors import CatalogError, FileError, quote

__all__ = ["LEGACY_NAMES", "PREFIX", "SETS", "is_portable", "portable_name", "sets_folder",
           "shipped_set", "shipped_sets"]

#: What starts a portable name.
PREFIX = "acdm:"

#: Portable name → the set's folder under ``acdm/catalog/sets/`` (its database is the
#: folder's ``modules.json``; the meshes lie beside it). Both are CoBRA / Timor module
#: databases from the ``timor-python`` 1.1.1 sources (MIT licence: ``sets/LICENSE-timor``).
SETS = {"acdm:improv": "improv", "acdm:geometric-primitives": "geometric-primitives"}

#: The names robot files gave the shipped sets before the portable names (relative to
#: the examples folder, as the page wrote them: ``modules/improv/modules.json``) → the
#: portable name; the page still opens such files as the same set.
LEGACY_NAMES = {f"modules/{folder}/modules.json": name for name, folder in SETS.items()}


def sets_folder() -> Path:
    """The folder of the shipped sets in the installed package.

    acdm installs as plain files (the wheel is not zip-imported), so the resource is a
    real folder whose files the catalog reader opens by path (meshes by relative name);
    were it not, the path would not exist and :func:`shipped_set` says the set is
    missing from the installation.
    """
    folder = resources.files("acdm.catalog") / "sets"
    return folder if isinstance(folder, Path) else Path(str(folder))


def shipped_sets() -> dict[str, Path]:
    """Portable name → the ``modules.json`` of every shipped set."""
    root = sets_folder()
    return {name: root / folder / "modules.json" for name, folder in SETS.items()}


def is_portable(name: object) -> bool:
    """Whether ``name`` (as written in ``catalogs``) is a portable name (``acdm:...``)."""
    return isinstance(name, str) and name.startswith(PREFIX)


def shipped_set(name: str, *, path: str | None = None,
                key_path: Sequence[str | int] = (), line: int | None = None,
                column: int | None = None, error: type[FileError] = CatalogError) -> Path:
    """The ``modules.json`` of the shipped set ``name`` (``acdm:improv``).

    Args:
        name: The portable name as written.
        path: The file that names it, for the error.
        key_path: Where the name is in that file.
        line: Its line, where known.
        column: Its column, where known.
        error: The :class:`~acdm.errors.FileError` subclass to raise.

    Raises:
        FileError: (of class ``error``) an unknown name (the message lists the valid
            ones), or a set missing from the installation.
    """
    sets = shipped_sets()
    where = path or "<mapping>"
    if name not in sets:
        raise error(f"{quote(name)} is not a module set that ships with acdm; the sets are "
                    f"{', '.join(sorted(sets))} (a file whose name starts with "
                    f"{PREFIX!r} is written './{name[:40]}')", path=where,
                    key_path=key_path, line=line, column=column)
    file = sets[name]
    if not file.is_file():
        raise error(f"the module set {quote(name)} is missing from this installation of acdm "
                    f"({quote(str(file), 80)}); reinstall acdm", path=where,
                    key_path=key_path, line=line, column=column)
    return file


def portable_name(file: str | os.PathLike[str]) -> str | None:
    """The portable name of a shipped set's ``modules.json`` (``None`` for any other
    file)."""
    resolved = Path(os.fspath(file)).resolve()
    for name, set_file in shipped_sets().items():
        if set_file.resolve() == resolved:
            return name
    return None
