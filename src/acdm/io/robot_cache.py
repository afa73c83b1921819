"""A cache of checked robot files, so that a command on an unchanged file starts fast.

Reading a robot file means building its pydantic schema, the expression grammar and
the catalogs it names: about 0.4 s of CPU before any kinematics, paid by every
``acdm fk`` call of a script. :func:`cached_description` keeps the checked
:class:`~acdm.description.types.RobotDescription` of a file, and gives it back while
the entry is still true:

- the key is the robot file's bytes, the path as given, the current folder, the
  ``--allow-path`` folders, the Python version and a stamp of acdm's own files (their
  names, sizes and modification times), so that another file, place, option or version
  of acdm never meets the entry;
- the entry names every file the reading opened (the catalogs and what they name,
  through :func:`acdm.documents.files.recording_reads`) with a BLAKE2 digest of its
  bytes; one changed, moved or missing file makes the entry stale, and the file is read
  afresh;
- acdm's warnings of the reading (what is wrong with the file) are kept and given again
  on every use; another library's warnings, and any the garbage collector happened to
  give meanwhile, are given once, when they happen; where the caller's filters make one
  of acdm's warnings an error (``--strict``, ``strict=True``), the cache
  is not used at all, so such a file is refused exactly as without it.

Entries live in ``$ACDM_CACHE_DIR``, else ``$XDG_CACHE_HOME/acdm/robots``, else
``~/.cache/acdm/robots``; ``ACDM_CACHE_DIR=off`` (or ``0``/``no``) turns the cache off.
They are Python pickles written by acdm itself, never user files; they are read only
from a folder of the current user's that nobody else may write to, and through an
unpickler that admits acdm's own classes and a few plain value types only (no
function can be named in an entry). A damaged or foreign entry is ignored and
rewritten. Writes are atomic (a temporary file, then ``os.replace``), so concurrent
commands never read half an entry.
"""

from __future__ import annotations

import functools
import hashlib
import io
import os
import pickle
import stat
import sys
import tempfile
import warnings
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from acdm.documents.files import recording_reads
from acdm.errors import AcdmWarning, JointLimitWarning, ModuleDataWarning

if TYPE_CHECKING:
    from acdm.description.types import RobotDescription

__all__ = ["cache_dir", "cached_description"]

FORMAT = 1
"""The entry layout; a new layout never reads an old entry."""

_OFF = {"off", "0", "no", "false"}
_PLAIN = {("fractions", "Fraction"), ("builtins", "set"), ("builtins", "frozenset"),
          ("builtins", "complex"), ("builtins", "object"), ("copyreg", "_reconstructor"),
          ("numpy", "ndarray"), ("numpy", "dtype"),
          ("numpy._core.multiarray", "_reconstruct"), ("numpy.core.multiarray", "_reconstruct"),
          ("numpy._core.multiarray", "scalar"), ("numpy.core.multiarray", "scalar")}


@dataclass(frozen=True)
class _Entry:
    """What the cache keeps for one robot file."""

    format: int
    reads: tuple[tuple[str, str], ...]  # (absolute path, BLAKE2 digest) of every file read
    warned: tuple[Warning, ...]
    description: RobotDescription


def cache_dir() -> Path | None:
    """The folder of the entries, or ``None`` when the cache is off."""
    chosen = os.environ.get("ACDM_CACHE_DIR")
    if chosen is not None:
        return None if chosen.strip().lower() in _OFF or not chosen.strip() else Path(chosen)
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "acdm" / "robots"


def cached_description(path: str | os.PathLike[str], *,
                       allow_paths: Sequence[str | os.PathLike[str]] = ()) -> RobotDescription:
    """The checked description of the robot file ``path``, from the cache while the
    entry is true, else read by :func:`acdm.io.robot_file.load_description` (and kept).

    Raises:
        RobotFileError: as :func:`~acdm.io.robot_file.load_description` (errors are
            never cached).
        CatalogError: as :func:`~acdm.io.robot_file.load_description`.
    """
    folder = cache_dir()
    data = _file_bytes(path)
    if folder is None or data is None or _strict():
        return _read(path, allow_paths)
    key = _key(path, allow_paths, data)
    entry = _load(folder / f"{key}.pickle")
    if entry is not None:
        for warning in entry.warned:
            warnings.warn(warning, stacklevel=2)
        return entry.description
    with recording_reads() as reads, warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", AcdmWarning)  # said on every use, so kept
        description = _read(path, allow_paths)
    said = [w.message if isinstance(w.message, Warning) else w.category(w.message)
            for w in caught]
    for warning in said:  # to the caller, as if not recorded
        warnings.warn(warning, stacklevel=2)
    digests = tuple((p, d) for p in dict.fromkeys(reads) if (d := _digest(p)) is not None)
    if len(digests) == len(dict.fromkeys(reads)):  # every file still there: keep it
        kept = tuple(w for w in said if isinstance(w, AcdmWarning))  # about the file
        _store(folder, key, _Entry(FORMAT, digests, kept, description))
    return description


def _strict() -> bool:
    """Whether the caller's filters may make one of acdm's warnings an error (``--strict``,
    ``strict=True``, ``-W error``): then the reading itself must see it. For each of
    acdm's warning classes the first filter that applies decides, as in :mod:`warnings`;
    a filter that names a message or a module may apply, so its "error" counts."""
    for category in (ModuleDataWarning, JointLimitWarning, AcdmWarning):
        for action, message, cls, module, _ in warnings.filters:
            if not issubclass(category, cls):
                continue
            if action == "error":
                return True
            if message is None and module is None:
                break  # this filter decides, and it is not "error"
    return False


def _read(path: str | os.PathLike[str], allow_paths: Sequence[str | os.PathLike[str]]
          ) -> RobotDescription:
    from acdm.io.robot_file import load_description

    return load_description(os.fspath(path) if not isinstance(path, str) else path,
                            allow_paths=allow_paths)


def _file_bytes(path: str | os.PathLike[str]) -> bytes | None:
    """The robot file's bytes, or ``None`` for anything but a small regular file (the
    reader then gives its own error)."""
    try:
        with open(path, "rb", opener=_nonblocking) as stream:
            if not stat.S_ISREG(os.fstat(stream.fileno()).st_mode):
                return None
            data = stream.read(16 << 20)
            return None if stream.read(1) else data
    except OSError:
        return None


def _nonblocking(file: str, flags: int) -> int:
    return os.open(file, flags | os.O_NONBLOCK)


def _key(path: str | os.PathLike[str], allow_paths: Sequence[str | os.PathLike[str]],
         data: bytes) -> str:
    h = hashlib.blake2b(digest_size=20)
    for part in (str(FORMAT), sys.version, os.getcwd(), os.fspath(path),
                 *(os.fspath(p) for p in allow_paths), _code_stamp()):
        h.update(part.encode("utf-8", "surrogateescape") + b"\0")
    h.update(data)
    return h.hexdigest()


@functools.cache
def _code_stamp() -> str:
    """acdm's own files (name, size, modification time): an edited acdm — a new release
    or a developer's change — never reads an entry of another."""
    root = Path(__file__).resolve().parent.parent
    h = hashlib.blake2b(digest_size=16)
    for folder, dirs, files in os.walk(root):
        dirs[:] = sorted(d for d in dirs if d != "__pycache__")
        for name in sorted(files):
            if name.endswith((".py", ".yaml", ".yml", ".json", ".lark")):
                st = os.stat(os.path.join(folder, name))
                h.update(f"{folder}/{name}:{st.st_size}:{st.st_mtime_ns}\n".encode(
                    "utf-8", "surrogateescape"))
    return h.hexdigest()


def _digest(path: str) -> str | None:
    try:
        with open(path, "rb", opener=_nonblocking) as stream:
            if not stat.S_ISREG(os.fstat(stream.fileno()).st_mode):
                return None
            return hashlib.file_digest(stream, "blake2b").hexdigest()
    except OSError:
        return None


class _Unpickler(pickle.Unpickler):
    """Admits acdm's classes and a few value types; names nothing else."""

    def find_class(self, module: str, name: str) -> Any:
        if (module, name) in _PLAIN:
            return super().find_class(module, name)
        if module.startswith("acdm.") or module == "builtins":  # classes, never functions
            found = super().find_class(module, name)
            if isinstance(found, type) and (module != "builtins" or issubclass(found, Warning)):
                return found
        raise pickle.UnpicklingError(f"{module}.{name} is not allowed in a robot cache entry")


def _private(path: Path) -> bool:
    """Whether ``path`` is the current user's and nobody else may write it."""
    try:
        st = os.stat(path)
    except OSError:
        return False
    return st.st_uid == os.getuid() and not st.st_mode & (stat.S_IWGRP | stat.S_IWOTH)


def _load(file: Path) -> _Entry | None:
    if not (_private(file.parent) and _private(file)):
        return None
    try:
        with open(file, "rb", opener=_nonblocking) as stream:
            entry = _Unpickler(io.BytesIO(stream.read())).load()
    except Exception:  # a damaged or foreign entry: read the file afresh, rewrite it
        return None
    if not isinstance(entry, _Entry) or entry.format != FORMAT:
        return None
    if any(_digest(p) != d for p, d in entry.reads):
        return None
    return entry


def _store(folder: Path, key: str, entry: _Entry) -> None:
    """Write ``entry`` atomically; a cache that cannot be written is no error."""
    try:
        folder.mkdir(parents=True, exist_ok=True, mode=0o700)
        if not _private(folder):
            return
        fd, tmp = tempfile.mkstemp(dir=folder, prefix=".", suffix=".tmp")
        try:
            with os.fdopen(fd, "wb") as stream:
                pickle.dump(entry, stream, protocol=pickle.HIGHEST_PROTOCOL)
            os.replace(tmp, folder / f"{key}.pickle")
        except BaseException:
            os.unlink(tmp)
            raise
    except (OSError, pickle.PicklingError, TypeError, AttributeError):
        return
