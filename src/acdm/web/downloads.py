"""The page's downloads: a robot file that opens again anywhere, zips of it with its
catalogs, URDF and MJCF zips with their meshes, and the report.

A robot file from the page names its catalogs portably: only the catalogs whose module
types the robot binds, never a path of the server (:func:`portable_catalogs`). A module
set that ships with acdm is named by its portable name (``acdm:improv``,
:mod:`acdm.catalog.portable`): the plain robot file then opens alone, in the page and
in every ``acdm`` command on any machine with acdm installed. Any other catalog is named
by a relative name (an example catalog by its name in the examples folder; a
``--catalog`` file by its file name); the page opens such a file again as it is (the
server knows those names), and any ``acdm`` command opens it where the catalogs lie
beside it, which the bundle zip (:func:`bundle_zip`) provides: the robot file, each
such catalog at its name, and every file the catalog refers to (meshes).
"""

from __future__ import annotations

import io
import os
import re
import tempfile
import zipfile
from collections.abc import Iterator, Mapping, Sequence
from functools import lru_cache
from pathlib import Path

from acdm.catalog import builtin_catalog, load_catalog
from acdm.catalog.portable import is_portable
from acdm.io.robot_writer import dump_yaml, robot_mapping
from acdm.report import model_report
from acdm.robots.closed import ParallelRobot
from acdm.robots.serial import Robot
from acdm.web.config import WebConfig, catalog_files, portable_catalogs

__all__ = ["EXPORTS", "bundle_zip", "export", "robot_file", "used_catalogs"]

#: Export format → (file name pattern, media type); ``NAME`` is the robot's name.
EXPORTS = {"robot": ("NAME.yaml", "application/yaml"),
           "bundle": ("NAME-bundle.zip", "application/zip"),
           "urdf": ("NAME-urdf.zip", "application/zip"),
           "mjcf": ("NAME-mjcf.zip", "application/zip"),
           "report": ("NAME-report.md", "text/markdown")}

AnyRobot = Robot | ParallelRobot


def _stem(robot: AnyRobot) -> str:
    """The robot's name as a safe file-name stem."""
    return re.sub(r"[^A-Za-z0-9._-]+", "_", robot.name)[:80].strip("._") or "robot"


@lru_cache(maxsize=16)
def _own_types(path: Path, stamp: int) -> frozenset[str]:
    """The module types a catalog file defines (or changes) over the built-in ones."""
    del stamp  # part of the cache key only: read again when the file changed
    builtin = {t.name: t for t in builtin_catalog().types}
    return frozenset(t.name for t in load_catalog(path).types if builtin.get(t.name) != t)


def used_catalogs(robot: AnyRobot, files: Sequence[Path]) -> list[Path]:
    """Of ``files`` (in merge order), those that define a module type the robot binds
    (the last file defining a type is the one it comes from), in that order."""
    bound = {i.module_type.name for i in robot.instances if i.module_type is not None}
    owner: dict[str, Path] = {}
    for file in files:
        for name in _own_types(file, file.stat().st_mtime_ns) & bound:
            owner[name] = file
    used = set(owner.values())
    return [f for f in files if f in used]


def _names(config: WebConfig) -> dict[Path, str]:
    """Catalog file → its portable name (:func:`acdm.web.config.portable_catalogs`)."""
    return {path.resolve(): name for name, path in portable_catalogs(config).items()}


def robot_file(robot: AnyRobot, config: WebConfig, catalogs: Sequence[object] = ()
               ) -> tuple[str, list[tuple[str, Path]]]:
    """The robot file's YAML text and the catalogs it names: ``(name, file)`` each."""
    names = _names(config)
    used = [(names[f.resolve()], f) for f in used_catalogs(robot, catalog_files(config, catalogs))]
    header = ["Written by the acdm web configurator."]
    beside = [name for name, _ in used if not is_portable(name)]
    if beside:
        header.append("It needs its catalogs beside it: " + ", ".join(beside)
                      + " (the page's 'robot file with catalogs' zip has them).")
    text = dump_yaml(robot_mapping(robot.description, [name for name, _ in used]),
                     header=header)
    return text, used


def _catalog_files(catalog: Path) -> Iterator[Path]:
    """The files a catalog refers to (mesh files, visual and collision), each once."""
    seen: set[str] = set()
    for mt in load_catalog(catalog).types:
        for body in mt.bodies:
            for shape in (*body.visual, *body.collision):
                if shape.mesh is not None and shape.mesh not in seen:
                    seen.add(shape.mesh)
                    yield Path(shape.mesh)


def _zip(entries: Mapping[str, Path | bytes]) -> bytes:
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w", zipfile.ZIP_DEFLATED) as archive:
        for name, content in entries.items():
            if isinstance(content, bytes):
                archive.writestr(name, content)
            else:
                archive.write(content, name)
    return buffer.getvalue()


def bundle_zip(robot: AnyRobot, config: WebConfig, catalogs: Sequence[object] = ()
               ) -> bytes:
    """A zip of the robot file (``NAME.yaml``), each catalog it names at that name and
    every file the catalogs refer to, at the same place relative to its catalog (a
    module set that ships with acdm, named ``acdm:...``, comes from the installed
    package instead)."""
    text, used = robot_file(robot, config, catalogs)
    entries: dict[str, Path | bytes] = {f"{_stem(robot)}.yaml": text.encode("utf-8")}
    for name, file in used:
        if is_portable(name):
            continue
        entries[name] = file
        folder = Path(os.path.dirname(name))
        for extra in _catalog_files(file):
            try:
                relative = extra.resolve().relative_to(file.resolve().parent)
            except ValueError:  # a catalog's meshes lie inside its folder (catalog rule)
                continue
            if extra.is_file():
                entries[(folder / relative).as_posix()] = extra
    return _zip(entries)


def _model_zip(robot: AnyRobot, fmt: str) -> bytes:
    """A zip of the URDF (``NAME.urdf``) or MJCF (``NAME.xml``) and its ``meshes/``."""
    from acdm.io.mjcf_files import write_mjcf
    from acdm.io.urdf_export import write_urdf

    stem = _stem(robot)
    with tempfile.TemporaryDirectory(prefix="acdm-web-export-") as folder:
        if fmt == "urdf":
            robot.to_urdf()  # refuses a closed chain, with the reason
            assert isinstance(robot, Robot)
            write_urdf(robot.description, Path(folder) / f"{stem}.urdf", robot.model)
        else:
            write_mjcf(robot.description, Path(folder) / f"{stem}.xml", text=robot.to_mjcf())
        entries: dict[str, Path | bytes] = {}
        for path in sorted(Path(folder).rglob("*")):
            if path.is_file():
                entries[path.relative_to(folder).as_posix()] = path.read_bytes()
    return _zip(entries)


def export(robot: AnyRobot, fmt: str, config: WebConfig, catalogs: Sequence[object] = ()
           ) -> tuple[bytes, str, str]:
    """``(content, file name, media type)`` of one download (:data:`EXPORTS`).

    A closed chain exports its robot file, bundle, MJCF (welds closing its loops) and
    report; URDF refuses it with the reason (it holds trees only).
    """
    pattern, media = EXPORTS[fmt]
    filename = pattern.replace("NAME", _stem(robot))
    if fmt == "robot":
        return robot_file(robot, config, catalogs)[0].encode("utf-8"), filename, media
    if fmt == "bundle":
        return bundle_zip(robot, config, catalogs), filename, media
    if fmt in ("urdf", "mjcf"):
        return _model_zip(robot, fmt), filename, media
    if isinstance(robot, ParallelRobot):
        from acdm.report.parallel_report import parallel_model_report

        text = parallel_model_report(robot, "markdown")
    else:
        text = model_report(robot, "markdown")
    return text.encode("utf-8"), filename, media
