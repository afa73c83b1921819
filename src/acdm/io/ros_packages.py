"""Finding the mesh files a URDF names: ``package://`` URIs, ``file://`` URIs, paths.

- ``package://pkg/path``: the package ``pkg`` is looked up in the folders given
  (``--package-path DIR``, repeatable, first) and then in ``ROS_PACKAGE_PATH``
  (folders separated by ``os.pathsep``): a folder is the package ``pkg`` when its
  ``package.xml`` says ``<name>pkg</name>`` (as ROS finds it) or when the folder is
  called ``pkg`` (as pinocchio and yourdfpy find it); each root is searched breadth-first, at most
  :data:`MAX_DEPTH` folders deep and :data:`MAX_FOLDERS` folders in all, not below a
  package. The path must stay inside the package.
- A relative path is relative to the URDF's folder; a relative path, an absolute path
  or a ``file://`` URI must lie inside the URDF's folder, the package the URDF belongs
  to (the nearest folder above it with a ``package.xml``) or a package-path folder:
  nothing else on the disk is opened.
- Other URLs (``http://``) are never fetched.

A mesh that cannot be resolved is not an error: :meth:`MeshFinder.find` says why, and
the import drops it with a note (never silently).
"""

from __future__ import annotations

import os
import re
from collections import deque
from collections.abc import Mapping, Sequence
from pathlib import Path
from urllib.parse import unquote

__all__ = ["MAX_DEPTH", "MAX_FOLDERS", "MeshFinder", "package_roots"]

#: How deep below a package-path folder a package is looked for.
MAX_DEPTH = 5
#: How many folders one lookup visits at most (a root of a whole disk stays bounded).
MAX_FOLDERS = 20_000
_NAME = re.compile(rb"<name>\s*([^<\s]+)\s*</name>")


def package_roots(package_paths: Sequence[str | os.PathLike[str]] = (),
                  environ: Mapping[str, str] | None = None) -> tuple[Path, ...]:
    """The folders packages are looked up in: ``package_paths``, then the entries of
    ``ROS_PACKAGE_PATH`` (of ``environ``, default the process environment), as given."""
    env = os.environ if environ is None else environ
    extra = [p for p in env.get("ROS_PACKAGE_PATH", "").split(os.pathsep) if p.strip()]
    roots = [Path(p).expanduser() for p in (*package_paths, *extra)]
    return tuple(dict.fromkeys(roots))  # as given: messages show them so


def _package_name(folder: Path) -> str | None:
    """The ``<name>`` of ``folder/package.xml`` (its first 64 KiB), if it has one."""
    try:
        with open(folder / "package.xml", "rb") as stream:
            head = stream.read(65536)
    except OSError:
        return None
    found = _NAME.search(head)
    return found.group(1).decode("utf-8", "replace") if found else ""


def _inside(path: Path, folder: Path) -> bool:
    return path == folder or folder in path.parents


class MeshFinder:
    """Resolves a URDF's mesh file names (see the module docstring).

    Args:
        urdf: The URDF file's path (``None``: text without a file; relative paths then
            cannot be resolved).
        roots: Package-path folders (:func:`package_roots`).
    """

    def __init__(self, urdf: str | os.PathLike[str] | None, roots: Sequence[Path]) -> None:
        self.roots = tuple(roots)
        self.folder = None if urdf is None else Path(urdf).resolve().parent
        self.allowed = [r.resolve() for r in self.roots]
        if self.folder is not None:
            self.allowed.append(self.folder)
            own = next((p for p in (self.folder, *self.folder.parents)
                        if (p / "package.xml").is_file()), None)
            if own is not None:
                self.allowed.append(own)
        self._packages: dict[str, Path | None] = {}

    def package(self, name: str) -> Path | None:
        """The folder of package ``name``, or ``None`` (cached)."""
        if name not in self._packages:
            self._packages[name] = self._search(name)
        return self._packages[name]

    def _search(self, name: str) -> Path | None:
        visited = 0
        for root in self.roots:
            queue: deque[tuple[Path, int]] = deque([(root, 0)])
            while queue and visited < MAX_FOLDERS:
                folder, depth = queue.popleft()
                visited += 1
                own = _package_name(folder)  # None: no package.xml
                if own == name or folder.name == name:
                    return folder
                if own is not None or depth >= MAX_DEPTH:
                    continue  # never below a package
                try:
                    subs = sorted(p for p in folder.iterdir()
                                  if p.is_dir() and not p.name.startswith("."))
                except OSError:
                    continue
                queue.extend((p, depth + 1) for p in subs)
        return None

    def find(self, filename: str) -> tuple[str | None, str]:
        """``(absolute path, "")`` of the mesh ``filename``, or ``(None, why not)``."""
        text = filename.strip()
        if text.startswith("package://"):
            rest = unquote(text[len("package://"):]).lstrip("/")  # package:///pkg/… too
            pkg, _, inner = rest.partition("/")
            if not pkg or not inner:
                return None, "the package:// URI names no package and file"
            folder = self.package(pkg)
            if folder is None:
                where = ", ".join(str(r) for r in self.roots) or "none given"
                return None, (f"package {pkg!r} was not found (package paths: {where}; give "
                              "--package-path DIR or set ROS_PACKAGE_PATH)")
            target = (folder / inner).resolve()
            if not _inside(target, folder.resolve()):
                return None, f"the path leads out of package {pkg!r}"
        elif "://" in text and not text.startswith("file://"):
            return None, "URLs are not fetched"
        else:
            raw = unquote(text[len("file://"):]) if text.startswith("file://") else text
            path = Path(raw).expanduser()
            if not path.is_absolute():
                if self.folder is None:
                    return None, "a relative path needs the URDF's own folder (text was given)"
                path = self.folder / path
            target = path.resolve()
            if not any(_inside(target, root) for root in self.allowed):
                return None, ("it lies outside the URDF's folder, its package and the "
                              "package paths (nothing else is read)")
        if not target.is_file():
            return None, f"the file {str(target)!r} does not exist"
        return str(target), ""
