"""Opening user files: regular files only, never more than a limit of bytes.

Every reader of a user file (YAML/JSON documents, catalogs, URDF, D-H tables, meshes)
opens it through :func:`open_regular` or :func:`read_limited`. A FIFO, a device or a
socket would block the reader forever or stream without end (``mkfifo f.yaml; acdm
check f.yaml``), so the file is opened without blocking (``O_NONBLOCK``) and refused
unless ``fstat`` says it is a regular file — before a byte is read. A name longer than
the system allows, a missing file or a folder give a clear error, with the name cut to
a line's worth.

>>> import tempfile, os
>>> folder = tempfile.mkdtemp()
>>> fifo = os.path.join(folder, "f.yaml")
>>> os.mkfifo(fifo)
>>> read_limited(fifo, 100)
Traceback (most recent call last):
...
acdm.errors.FileError: ...f.yaml: not a regular file (a FIFO); acdm reads regular files only
"""

from __future__ import annotations

import contextlib
import contextvars
import errno
import os
import stat
from collections.abc import Iterator
from typing import BinaryIO

from acdm.errors import FileError, quote, shorten

__all__ = ["open_regular", "read_limited", "recording_reads"]

_reads: contextvars.ContextVar[list[str] | None] = contextvars.ContextVar("reads", default=None)


@contextlib.contextmanager
def recording_reads() -> Iterator[list[str]]:
    """Within the block, the absolute path of every file opened by :func:`open_regular`
    (:mod:`acdm.io.robot_cache` keeps them with a robot file's entry).

    >>> import tempfile, os
    >>> f = os.path.join(tempfile.mkdtemp(), "a.yaml")
    >>> _ = open(f, "w").write("a: 1")
    >>> with recording_reads() as reads:
    ...     _ = read_limited(f, 100)
    >>> reads == [os.path.abspath(f)]
    True
    """
    reads: list[str] = []
    token = _reads.set(reads)
    try:
        yield reads
    finally:
        _reads.reset(token)

_KINDS = ((stat.S_ISFIFO, "a FIFO"), (stat.S_ISCHR, "a character device"),
          (stat.S_ISBLK, "a block device"), (stat.S_ISSOCK, "a socket"))


def _kind(mode: int) -> str:
    return next((name for test, name in _KINDS if test(mode)), "not a file")


def open_regular(path: str | os.PathLike[str], *, error: type[FileError] = FileError,
                 name: str | None = None) -> BinaryIO:
    """``path`` opened for binary reading, if it is a regular file.

    Args:
        path: The file.
        error: The :class:`~acdm.errors.FileError` subclass to raise.
        name: What to call the file in messages (default: ``path``).

    Raises:
        FileError: (``error``) a missing file, a name too long, no permission, or a
            file that is not regular (FIFO, device, socket, folder), refused before it
            is read.
    """
    where = shorten(name or os.fspath(path), 200)
    try:
        fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_CLOEXEC", 0))
    except FileNotFoundError:
        raise error(f"file not found: {quote(where)}", path=where) from None
    except IsADirectoryError:
        raise error(f"is a directory, not a file: {quote(where)}", path=where) from None
    except OSError as exc:
        reason = ("the file name is longer than the system allows"
                  if exc.errno == errno.ENAMETOOLONG else exc.strerror or type(exc).__name__)
        raise error(f"cannot read the file: {reason}", path=where) from None
    mode = os.fstat(fd).st_mode
    if not stat.S_ISREG(mode):
        os.close(fd)
        if stat.S_ISDIR(mode):
            raise error(f"is a directory, not a file: {quote(where)}", path=where)
        raise error(f"not a regular file ({_kind(mode)}); acdm reads regular files only",
                    path=where)
    os.set_blocking(fd, True)
    reads = _reads.get()
    if reads is not None:
        reads.append(os.path.abspath(path))
    return os.fdopen(fd, "rb")


def read_limited(path: str | os.PathLike[str], max_bytes: int, *,
                 error: type[FileError] = FileError, name: str | None = None) -> bytes:
    """The bytes of the regular file ``path``, refused when longer than ``max_bytes``.

    At most ``max_bytes + 1`` bytes are ever read.

    Raises:
        FileError: (``error``) as :func:`open_regular`, or a file larger than
            ``max_bytes``.
    """
    with open_regular(path, error=error, name=name) as stream:
        data = stream.read(max_bytes + 1)
    if len(data) > max_bytes:
        raise error(f"file larger than {max_bytes} bytes", path=shorten(name or os.fspath(path),
                                                                         200))
    return data
