"""Files that a user file names (``catalogs:``, meshes): where they may be.

A robot file (or a design inventory) can name other files. Read without care, that
lets a file someone sent you read any file your account can: ``catalogs:
['/etc/shadow']``, ``../../secret.yaml``, ``/proc/self/environ``. So a named file is
resolved (symbolic links followed) and must lie in the naming file's folder or below,
or in a folder the user allowed explicitly (``allow_paths=`` in the library,
``--allow-path DIR`` on the command line). A file outside is refused before it is
opened, and its name is all the message shows.

>>> import tempfile, pathlib
>>> folder = pathlib.Path(tempfile.mkdtemp())
>>> _ = (folder / "mine.yaml").write_text("modules: {}\\n")
>>> named_file("mine.yaml", folder / "robot.yaml", (), key_path=("catalogs", 0)).name
'mine.yaml'
>>> named_file("/etc/passwd", folder / "robot.yaml", (), key_path=("catalogs", 0))
Traceback (most recent call last):
...
acdm.errors.FileError: ...: catalogs.0: '/etc/passwd' is outside the folder of ...
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path

from acdm.errors import FileError, quote

__all__ = ["AllowPaths", "named_file"]

#: Extra folders (or files) that named files may be in, besides the naming file's folder.
AllowPaths = Sequence[str | os.PathLike[str]]


def _inside(path: Path, folder: Path) -> bool:
    return path == folder or folder in path.parents


def named_file(name: str, naming_file: str | os.PathLike[str] | None, allow_paths: AllowPaths,
               *, key_path: Sequence[str | int], error: type[FileError] = FileError,
               line: int | None = None, column: int | None = None,
               confine: bool = True) -> Path:
    """The file ``name`` that ``naming_file`` names, resolved and checked.

    Args:
        name: As written (relative to the naming file's folder, or absolute).
        naming_file: The file that names it; ``None`` for text or a mapping (then names
            are relative to, and confined to, the current folder).
        allow_paths: Further folders (or single files) a named file may be in.
        key_path: Where the name is in the naming file, for the error.
        line: Its line, where known.
        column: Its column, where known.
        error: The :class:`~acdm.errors.FileError` subclass to raise.
        confine: ``False`` for names that come from code (a mapping built by a
            program), not from a file: then any existing file is accepted.

    Returns:
        The resolved path of an existing regular file inside the allowed folders.

    Raises:
        FileError: (of class ``error``, at the naming file) the file is outside the
            allowed folders, does not exist, or is not a regular file.
    """
    where = "<mapping>" if naming_file is None else os.fspath(naming_file)
    folder = (Path.cwd() if naming_file is None
              else Path(os.path.abspath(naming_file)).parent).resolve()
    target = Path(name) if os.path.isabs(name) else folder / name
    try:
        resolved = target.resolve()
        regular = resolved.is_file()
        exists = regular or resolved.exists()
    except (OSError, ValueError) as exc:  # a name too long for the system, a NUL byte
        reason = (exc.strerror if isinstance(exc, OSError) and exc.strerror else
                  "not a valid file name")
        raise error(f"{quote(name)}: {reason.lower()}", path=where, key_path=key_path,
                    line=line, column=column) from None
    allowed = [folder, *(Path(p).resolve() for p in allow_paths)]
    if confine and not any(_inside(resolved, root) for root in allowed):
        owner = "the file" if naming_file else "the current directory"
        raise error(
            f"{quote(name)} is outside the folder of {owner} ({quote(str(folder), 80)}); "
            "a file named here must be in "
            "that folder or below, unless you allow its folder (acdm.load(..., "
            "allow_paths=[DIR]); command line: --allow-path DIR)", path=where,
            key_path=key_path, line=line, column=column)
    if not regular:
        what = "does not exist" if not exists else "is not a regular file"
        raise error(f"{quote(name)} {what} ({quote(str(resolved), 80)})", path=where,
                    key_path=key_path, line=line, column=column)
    return resolved
