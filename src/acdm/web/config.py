"""The web configurator's configuration, and the robots requests build from it.

``acdm serve`` starts with a :class:`WebConfig` (user catalogs, the first robot, request
:class:`Limits`, the examples). A request sends a robot-file mapping; it may name only
the catalogs the server offers (:func:`catalog_files`), and the robot it builds is
checked against the limits (:func:`any_robot_from`) and kept for the next request.
The computations over that robot are in :mod:`acdm.web.api`.
"""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
from typing import Any

from acdm.catalog import builtin_catalog, load_catalog
from acdm.catalog.portable import LEGACY_NAMES, shipped_sets
from acdm.catalog.records import type_record
from acdm.catalog.types import Catalog
from acdm.errors import ModelError, NotSupportedError, RobotFileError
from acdm.robots.closed import ParallelRobot
from acdm.robots.dispatch import load
from acdm.robots.serial import Robot

__all__ = ["Limits", "WebConfig", "any_robot_from", "catalog_data", "catalog_files",
           "end_effector_of", "portable_catalogs", "robot_from", "user_catalog"]


@dataclass(frozen=True)
class Limits:
    """Bounds on what one request may ask for (DoS protection).

    Attributes:
        body_bytes: Largest request body.
        expression_chars: Longest expression text.
        modules: Most module bindings in a robot.
        dof: Most joints of a robot.
        symbolic_dof: Most joints for the symbolic model (``T`` is factored, at a cost
            about linear in the joints: any robot within ``dof``; ``seconds`` bounds it).
        joints: Most joints of a closed chain, passive ones included (a Stewart platform
            has 36 for its 6 actuated ones).
        seconds: Longest computation of one request (its worker process is then killed).
        json_depth: Deepest nesting of a request body (a robot file may nest 64 levels;
            the body's ``robot`` is one level down).
        json_keys: Most keys in a request body, all objects together.
        header_seconds: Longest wait for a request's headers (from the connection, or
            from the previous response on a kept-alive one): then 408 and closed.
        body_seconds: Longest wait for a request's whole body: then 408.
        connections_per_client: Most connections open from one IP address (the next is
            answered 503 and closed).
        connections: Most connections open in all.
        queue_seconds: Longest wait of a heavy request for a worker: then 503 with
            ``Retry-After``.
        quick_seconds: Time limit of the quick endpoints (parse, FK, catalog,
            examples), which run in a lane of their own.
    """

    body_bytes: int = 64 * 1024
    expression_chars: int = 2000
    modules: int = 64
    dof: int = 32
    symbolic_dof: int = 32
    joints: int = 64
    seconds: float = 20.0
    json_depth: int = 65
    json_keys: int = 10_000
    header_seconds: float = 10.0
    body_seconds: float = 10.0
    connections_per_client: int = 32
    connections: int = 1000
    queue_seconds: float = 5.0
    quick_seconds: float = 5.0


@dataclass(frozen=True)
class WebConfig:
    """What ``acdm serve`` was started with.

    Attributes:
        catalogs: User catalog files (absolute), merged over the built-in catalog for
            every robot.
        initial: The robot file content shown first (a robot-file mapping).
        limits: Request bounds.
        examples: The folder of the example robot files the page offers (``None``: none).
        known_catalogs: The catalog files a robot sent by the page may name in its
            ``catalogs`` (name → file): the examples' own catalogs. Any other name is
            refused (the page cannot make the server read files).
        initial_q: Joint values to show the first robot at (``None``: zeros).
        hosts: Host names the server answers to (the ``Host`` header): localhost
            names and the bound address.
        workers: Worker processes kept ready for the computations.
    """

    catalogs: tuple[Path, ...] = ()
    initial: Mapping[str, Any] = field(default_factory=dict)
    limits: Limits = field(default_factory=Limits)
    examples: Path | None = None
    known_catalogs: Mapping[str, Path] = field(default_factory=dict)
    initial_q: tuple[float, ...] | None = None
    hosts: tuple[str, ...] = ("localhost", "127.0.0.1", "::1")
    workers: int = 2


def portable_catalogs(config: WebConfig) -> dict[str, Path]:
    """Every catalog the server offers by the name a downloaded robot file gives it:
    the module sets that ship with acdm by their portable names (``acdm:improv``,
    :mod:`acdm.catalog.portable`; they open on any machine with acdm), the other
    catalogs of the examples by their names in the examples folder
    (:attr:`WebConfig.known_catalogs`), each ``--catalog`` file that is none of them
    by its file name (by its last two path parts when two share a name)."""
    out = shipped_sets()
    taken = {p.resolve() for p in out.values()}
    for name, path in config.known_catalogs.items():
        if path.resolve() not in taken:
            out[name] = path
            taken.add(path.resolve())
    for path in config.catalogs:
        if path.resolve() in taken:
            continue
        name = path.name if path.name not in out else "/".join(path.parts[-2:])
        out.setdefault(name, path)
        taken.add(path.resolve())
    return out


def catalog_files(config: WebConfig, names: Sequence[object] = ()) -> list[Path]:
    """The server's catalog files, then those of ``names`` (a robot's ``catalogs``),
    each of which must be one of :func:`portable_catalogs`, or a name files written
    before the portable names gave a shipped set (``modules/improv/modules.json``,
    :data:`~acdm.catalog.portable.LEGACY_NAMES`): an alias of that set.

    Raises:
        RobotFileError: A name the server does not offer (with the key path).
    """
    files = list(config.catalogs)
    offered = portable_catalogs(config)
    for i, given in enumerate(names):
        name = LEGACY_NAMES.get(given, given) if isinstance(given, str) else given
        if not isinstance(name, str) or name not in offered:
            known = ", ".join(sorted(offered)) or "none"
            raise RobotFileError(
                f"the page cannot name the catalog file {str(name)[:80]!r}; it may name the "
                f"catalogs the server offers ({known}); for another, start the server with "
                "'acdm serve --catalog FILE'", key_path=("catalogs", i))
        if offered[name].resolve() not in {f.resolve() for f in files}:
            files.append(offered[name])
    return files


def user_catalog(config: WebConfig, names: Sequence[object] = ()) -> Catalog:
    """The built-in catalog with the user's catalogs (and those ``names`` offers)
    merged over it (read again only when a file changed)."""
    files = tuple(catalog_files(config, names))
    return _merged(files, tuple(f.stat().st_mtime_ns if f.is_file() else 0 for f in files))


@lru_cache(maxsize=8)
def _merged(files: tuple[Path, ...], stamps: tuple[int, ...]) -> Catalog:
    catalog = builtin_catalog()
    for file in files:
        catalog = load_catalog(file, base=catalog)
    return catalog


def catalog_data(config: WebConfig, names: Sequence[object] = ()) -> dict[str, Any]:
    """Every module type (built-in, the user's and those of the example catalogs
    ``names``) as :func:`type_record` dicts."""
    builtin = {t.name: t for t in builtin_catalog().types}
    types = []
    for mt in user_catalog(config, names).types:
        record = type_record(mt)
        record["builtin"] = builtin.get(mt.name) == mt
        types.append(record)
    return {"types": types, "catalogs": [str(f) for f in config.catalogs] + list(names)}


@lru_cache(maxsize=32)
def _robot(key: str) -> Robot | ParallelRobot:
    return load(json.loads(key))


def any_robot_from(mapping: Mapping[str, Any], config: WebConfig, edited: bool = True
                   ) -> Robot | ParallelRobot:
    """Build (or reuse) the robot of a robot-file mapping sent by the page: a serial
    robot, a tree or a closed chain.

    The page cannot name files: ``catalogs`` is set here to the server's own list and
    the example catalogs the mapping names (:func:`catalog_files`). ``edited``: the
    mapping is the page's edit of a robot, so entries naming instances its expression
    no longer has are dropped (:func:`acdm.web.edits.drop_removed`); ``False`` reads
    it strictly, as a file.

    Raises:
        RobotFileError: For a bad mapping (with the key path), an unknown catalog or
            one over the request limits.
    """
    if edited:
        from acdm.web.edits import drop_removed

        mapping = drop_removed(mapping)[0]
    names = mapping.get("catalogs", [])
    if not isinstance(names, list):
        raise RobotFileError("catalogs must be a list of catalog names",
                             key_path=("catalogs",))
    files = catalog_files(config, names)
    text = mapping.get("expression")
    if isinstance(text, str) and len(text) > config.limits.expression_chars:
        raise RobotFileError(f"the expression is {len(text)} characters long; at most "
                             f"{config.limits.expression_chars} are accepted",
                             key_path=("expression",))
    modules = mapping.get("modules")
    if isinstance(modules, Mapping) and len(modules) > config.limits.modules:
        raise RobotFileError(f"{len(modules)} module bindings; at most "
                             f"{config.limits.modules} are accepted", key_path=("modules",))
    full = {k: v for k, v in mapping.items() if k != "catalogs"}
    if files:
        full["catalogs"] = [str(f) for f in files]
    robot = _robot(json.dumps(full, sort_keys=True))
    if isinstance(robot, ParallelRobot):
        joints = len(robot.joint_names)
        if joints > config.limits.joints:
            raise RobotFileError(f"{joints} joints; the web configurator takes closed chains "
                                 f"of at most {config.limits.joints}", key_path=("expression",))
    elif robot.dof > config.limits.dof:
        raise RobotFileError(f"{robot.dof} joints; the web configurator takes at most "
                             f"{config.limits.dof}", key_path=("expression",))
    return robot


def robot_from(mapping: Mapping[str, Any], config: WebConfig) -> Robot:
    """:func:`any_robot_from` for what only serial robots and trees have.

    Raises:
        RobotFileError: As :func:`any_robot_from`.
        NotSupportedError: For a closed chain.
    """
    robot = any_robot_from(mapping, config)
    if isinstance(robot, ParallelRobot):
        raise NotSupportedError(f"{robot.name} is a closed chain: this is offered for "
                                "serial robots and trees only")
    return robot


def end_effector_of(robot: Robot | ParallelRobot, name: str | None) -> str | None:
    """The end effector a request names (``None``: the first), checked; ``None`` for a
    robot with one.

    Raises:
        ModelError: A name that is not one of the robot's end effectors.
    """
    ees = robot.end_effectors
    if name is not None and name not in ees:
        raise ModelError(f"{name[:40]!r} is not an end effector of {robot.name}; its end "
                         f"effectors are {', '.join(ees)}")
    if len(ees) == 1:
        return None
    return name or ees[0]
