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

import atexit
import contextlib
import os
import stat
from collections.abc import Sequence
from importlib import resources
from pathlib import Path

from acdm.errors import CatalogError, FileError, quote

__all__ = ["COBRA_NAMES", "LEGACY_NAMES", "PREFIX", "SETS", "catalog_source", "is_portable",
           "portable_name", "sets_folder", "shipped_set", "shipped_sets"]

#: What starts a portable name.
PREFIX = "acdm:"

#: Portable name → the set's folder under ``acdm/catalog/sets/`` (its database is the
#: folder's ``modules.json``; the meshes lie beside it). Both are CoBRA / Timor module
#: databases from the ``timor-python`` 1.1.1 sources (MIT licence: ``sets/LICENSE-timor``).
#: (portable name, folder, the name CoBRA and Timor know the set by: a solution's
#: ``moduleSet``), the one table the others derive from.
_TABLE = (("acdm:improv", "improv", "IMPROV"),
          ("acdm:geometric-primitives", "geometric-primitives", "geometric_primitive_modules"))
SETS = {name: folder for name, folder, _ in _TABLE}

#: Portable name → the set's CoBRA name (``IMPROV``).
COBRA_NAMES = {name: cobra for name, _, cobra in _TABLE}

#: The names robot files gave the shipped sets before the portable names (relative to
#: the examples folder, as the page wrote them: ``modules/improv/modules.json``) → the
#: portable name; the page still opens such files as the same set.
LEGACY_NAMES = {f"modules/{folder}/modules.json": name for name, folder in SETS.items()}


def sets_folder() -> Path:
    """The folder of the shipped sets in the installed package.

    The catalog reader opens a set's files by path (meshes by relative name), so the
    resource must be a real folder. An ordinary install is plain files; from a
    zip-imported install the folder is extracted once to a temporary folder
    (:func:`importlib.resources.as_file`, which extracts folders from Python 3.12 on,
    removed at exit).

    Raises:
        CatalogError: The folder cannot be made a real one (a zip-imported acdm on
            Python 3.11): the message says to install acdm unzipped.
    """
    global _extracted
    folder = resources.files("acdm.catalog") / "sets"
    if isinstance(folder, Path):
        return folder
    if _extracted is None:
        try:
            _extracted = _kept.enter_context(resources.as_file(folder))
        except (OSError, TypeError, ValueError):
            raise CatalogError("the module sets that ship with acdm (acdm:improv, ...) need "
                               "acdm installed as plain files, not imported from a zip "
                               "archive: install acdm with pip (unzipped), or name the set's "
                               "modules.json by its path", path="acdm:") from None
    return _extracted


#: A set folder extracted from a zip-imported install (see :func:`sets_folder`), kept
#: until exit.
_extracted: Path | None = None
_kept = contextlib.ExitStack()
atexit.register(_kept.close)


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


def _path_text(text: str, width: int = 100) -> str:
    """A path quoted for a message, its start cut when it is long (the file's own name,
    at the end, is what tells the user which file)."""
    return repr(text) if len(text) <= width else "…" + repr(text[-(width - 1):])


def catalog_source(source: str | os.PathLike[str], *, path: str | None = None,
                   key_path: Sequence[str | int] = (), line: int | None = None,
                   column: int | None = None, error: type[FileError] = CatalogError) -> Path:
    """The catalog file ``source`` names, the one resolver of every place a user names a
    catalog or module database (``acdm.load_catalog``, ``load_module_set``, ``--catalog``,
    ``--modules``): a portable name (``acdm:improv``) is the shipped set's
    ``modules.json``, anything else a path, which must be a readable file.

    Args:
        source: The portable name or the path, as given.
        path: Where it is given (a file, or an option such as ``"--modules"``) for the
            error; ``None``: the source itself.
        key_path: Where the name is in that file.
        line: Its line, where known.
        column: Its column, where known.
        error: The :class:`~acdm.errors.FileError` subclass to raise.

    Raises:
        FileError: (of class ``error``) an unknown portable name (listing the valid
            ones), a set missing from the installation, or a path that is no readable
            file (what the system said, and that a portable name would do).
    """
    text = os.fspath(source)
    if is_portable(text):
        return shipped_set(text, path=path or text, key_path=key_path, line=line,
                           column=column, error=error)
    file = Path(text)
    what = None
    try:
        mode = os.stat(file).st_mode
        if stat.S_ISDIR(mode):
            what = "is a folder"
        elif not stat.S_ISREG(mode):  # a FIFO would block the probe below: never opened
            what = "is not a regular file (a FIFO, device or socket); acdm reads regular files"
        else:
            with file.open("rb"):
                pass
    except OSError as exc:
        what = (exc.strerror or type(exc).__name__).lower()
    if what is not None:
        raise error(f"cannot read the catalog {_path_text(text)}: {what}; give a catalog or "
                    "module database file (.yaml, .yml, .json) or the name of a set that "
                    f"ships with acdm ({', '.join(sorted(SETS))})", path=path or text,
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
