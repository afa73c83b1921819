"""The example robots the web page offers: the robot files of one folder.

A robot file is a YAML file with an ``expression`` key (catalogs, design inventories and
tasks in the same folder are skipped). An example's ``catalogs`` are kept by name
(relative to the folder, or a shipped set's portable name, ``acdm:improv``); the server
lets a robot name exactly those catalogs (:attr:`acdm.web.api.WebConfig.known_catalogs`)
and the shipped sets, never another file.
"""

from __future__ import annotations

import os
from functools import lru_cache
from pathlib import Path
from typing import Any

from acdm.catalog.portable import is_portable, shipped_sets
from acdm.documents.yamlsource import load_document
from acdm.errors import AcdmError, RobotFileError

__all__ = ["DEFAULT_EXAMPLE", "DEFAULT_EXAMPLE_Q", "EXAMPLE_POSES", "example_catalogs",
           "example_pose",
           "list_examples", "read_example"]

#: The example shown first when ``acdm serve`` is given no file: an arm of real modules
#: (the IMPROV set, with their meshes).
DEFAULT_EXAMPLE = "improv-6dof"
#: Its pose (rad): turned, shoulder and elbow bent, so that it reads as an arm (no module
#: touches another there: tested).
DEFAULT_EXAMPLE_Q: tuple[float, ...] = (0.6, 0.7, 0.0, 1.2, 0.0, 0.8)


def _robot_files(folder: Path) -> dict[str, Path]:
    """Name (file stem) → file of each robot file in ``folder``, sorted by name (read
    again only when a file changed). Only regular files count: a FIFO, a device or a
    folder named ``*.yaml`` is skipped (opening a FIFO would wait for a writer forever)."""
    files = sorted((f for f in folder.glob("*.yaml") if f.is_file()), key=lambda f: f.stem)
    return dict(_scan(tuple(files), tuple(f.stat().st_mtime_ns for f in files)))


@lru_cache(maxsize=8)
def _scan(files: tuple[Path, ...], stamps: tuple[int, ...]) -> tuple[tuple[str, Path], ...]:
    out: dict[str, Path] = {}
    for file in files:
        try:
            data = load_document(file, error=RobotFileError).data
        except (AcdmError, OSError):
            continue
        if isinstance(data, dict) and "expression" in data:
            out[file.stem] = file
    return tuple(out.items())


def _title(file: Path) -> str:
    """The first comment line of a robot file (its one-line description), or ''."""
    with file.open(encoding="utf-8") as handle:
        for line in handle:
            if line.startswith("#"):
                return line.lstrip("#").strip()
            if line.strip():
                return ""
    return ""


def list_examples(folder: Path | None) -> list[dict[str, Any]]:
    """Each example: ``name`` (the file stem) and ``title`` (its first comment line).

    >>> [e["name"] for e in list_examples(Path("examples"))][:3]  # doctest: +SKIP
    ['arm-6dof', 'cylindrical-5dof', 'delta']
    """
    if folder is None or not folder.is_dir():
        return []
    return [{"name": name, "title": _title(file)}
            for name, file in _robot_files(folder).items()]


def read_example(folder: Path | None, name: str) -> dict[str, Any]:
    """The robot-file content of the example ``name`` (its ``catalogs`` relative to
    the folder, as :func:`example_catalogs` names them).

    Raises:
        RobotFileError: No example of that name.
    """
    files = _robot_files(folder) if folder is not None and folder.is_dir() else {}
    if name not in files:
        raise RobotFileError(f"there is no example {name[:60]!r}; the examples are "
                             f"{', '.join(files) or 'none'}")
    data = load_document(files[name], error=RobotFileError).data
    assert isinstance(data, dict)
    if "catalogs" in data:
        data["catalogs"] = [_name(files[name].parent, c) for c in data["catalogs"]]
    return data


#: The joint values (rad; mm for a D joint) an example is first shown at, where zeros
#: would show its modules in collision (tested: each opens collision-free).
EXAMPLE_POSES: dict[str, tuple[float, ...]] = {
    DEFAULT_EXAMPLE: DEFAULT_EXAMPLE_Q,
    # at zeros both arms fold into the torso (9 pairs); elbows bent apart
    "torso-two-arms": (0.0, 0.0, 1.0, 0.0, 0.0, -1.0, 0.0),
    # at zeros the wrist's distal part touches the link after it; the slide half out
    "primitives-5dof": (0.0, 30.0, 0.0, -0.5, 0.0),
}


def example_pose(name: str) -> list[float] | None:
    """The joint values an example is first shown at (``None``: zeros)."""
    q = EXAMPLE_POSES.get(name)
    return None if q is None else list(q)


def _name(folder: Path, catalog: str) -> str:
    if is_portable(catalog):  # a shipped set keeps its portable name (acdm:improv)
        return catalog
    path = Path(catalog) if os.path.isabs(catalog) else folder / catalog
    try:
        return path.resolve().relative_to(folder.resolve()).as_posix()
    except ValueError:
        return path.resolve().as_posix()


def example_catalogs(folder: Path | None) -> dict[str, Path]:
    """Name → file of every catalog an example robot file names (the names robots of
    the page may use in their ``catalogs``)."""
    if folder is None or not folder.is_dir():
        return {}
    out: dict[str, Path] = {}
    for file in _robot_files(folder).values():
        data = load_document(file, error=RobotFileError).data
        assert isinstance(data, dict)
        for catalog in data.get("catalogs", []) or []:
            if is_portable(catalog):
                if catalog in shipped_sets():
                    out[catalog] = shipped_sets()[catalog]
            elif isinstance(catalog, str):
                path = Path(catalog) if os.path.isabs(catalog) else file.parent / catalog
                if path.is_file():
                    out[_name(file.parent, catalog)] = path.resolve()
    return out
