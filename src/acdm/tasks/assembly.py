"""A CoBRA assembly (module IDs of a module database and their connections) as an acdm
robot.

The module database is read as an acdm catalog (:func:`acdm.load_catalog`; acdm names a
type after its module's header ``name``, a solution names modules by header ``ID``: the
map between them is read from the same file). The instances must form one chain from
the base: instance ``i``'s connector joined to instance ``j``'s *mount* connector (the
connector acdm mounts a module by, :mod:`acdm.catalog.cobra`); the expression written is
``L1_y · N2_y · … · L7_y`` with ``y`` the surface code of each joining connector and,
on the last module, of its end-effector connector (type ``eef``, where Timor puts the
tool; the module's default surface if it has none) (term letters by kind: ``L`` links,
``R``/``D`` one joint, ``N`` several). Branching
assemblies and modules mounted by another connector are refused (the error names the
connection). The robot is built in metres, CoBRA's unit, so q, poses, speeds and
torques need no conversion; its base frame is the first module's mount connector,
which the solution's base pose places in the world (as Timor's base placement).
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from functools import lru_cache
from pathlib import Path

from acdm.catalog.portable import COBRA_NAMES, SETS, catalog_source
from acdm.catalog.types import Catalog, ModuleType
from acdm.errors import TaskFileError, quote
from acdm.robots.serial import Robot
from acdm.tasks.solution import Assembly

__all__ = ["KNOWN_SETS", "ModuleSet", "assembly_expression", "build_robot", "load_module_set",
           "set_name"]

#: Module sets that ship with acdm: the name CoBRA and Timor know each by → its folder
#: under ``acdm/catalog/sets/`` (:mod:`acdm.catalog.portable`; ``examples/modules/``
#: in a source checkout).
KNOWN_SETS = {cobra: SETS[name] for name, cobra in COBRA_NAMES.items()}


def set_name(path: str | os.PathLike[str]) -> str:
    """The name a solution gives the module database at ``path`` (``moduleSet``): the
    CoBRA name of a shipped set (by its folder), else the folder's name."""
    folder = Path(path).resolve().parent.name
    return next((name for name, f in KNOWN_SETS.items() if f == folder), folder)


class ModuleSet:
    """A module database as a catalog, with its module IDs.

    Attributes:
        path: The database file.
        catalog: Its types (not merged over the built-in ones).
        names: Module ID → type name.
    """

    def __init__(self, path: str, catalog: Catalog, names: Mapping[str, str]) -> None:
        self.path = path
        self.catalog = catalog
        self.names = dict(names)

    def type_of(self, module_id: str, key_path: tuple[str | int, ...]) -> ModuleType:
        """The type of module ``module_id`` (TaskFileError at ``key_path`` if unknown)."""
        if module_id not in self.names:
            known = ", ".join(sorted(self.names, key=lambda s: (len(s), s)))
            raise TaskFileError(f"module {quote(module_id)} is not in the module set "
                                f"{quote(self.path)}; its modules: {known}", key_path=key_path)
        return self.catalog[self.names[module_id]]


@lru_cache(maxsize=8)
def _load(path: str, mtime: float) -> ModuleSet:
    from acdm.catalog.loader import is_cobra
    from acdm.catalog.user import load_catalog
    from acdm.documents import load_document
    from acdm.errors import CatalogError

    doc = load_document(path, error=CatalogError, infinite_keys=frozenset({
        "positionLower", "positionUpper", "peakTorque", "velocity", "acceleration"}))
    if not is_cobra(doc.data):
        raise CatalogError("not a CoBRA module database (a 'modules' list whose entries "
                           "have a 'header' with ID and name): CoBRA solutions and tasks "
                           "are made of a CoBRA module set's modules", path=path)
    assert isinstance(doc.data, Mapping)
    catalog = load_catalog(path, base=Catalog())
    names = {str(mod["header"]["ID"]): str(mod["header"]["name"])
             for mod in doc.data["modules"]}
    return ModuleSet(path, catalog, names)


def load_module_set(path: str | os.PathLike[str]) -> ModuleSet:
    """Read a CoBRA module database (``modules.json``, or a shipped set by its portable
    name, ``acdm:improv``), once per file version.

    Raises:
        CatalogError: An invalid database, with the key path, a file that is not a
            CoBRA database (an acdm catalog), an unknown portable name or a file that
            cannot be read.
    """
    resolved = str(catalog_source(path).resolve())
    return _load(resolved, os.path.getmtime(resolved))


def _chain(assembly: Assembly, modules: ModuleSet) -> list[tuple[int, int | None]]:
    """``(instance, surface code it carries the next one on)`` from the base out."""
    n = len(assembly.module_order)
    types = [modules.type_of(mid, ("moduleOrder", i))
             for i, mid in enumerate(assembly.module_order)]
    first = 0
    if assembly.base_connection:
        if len(assembly.base_connection) > 1:
            raise TaskFileError("an assembly with several bases is not supported",
                                key_path=("baseConnection",))
        first, connector, _ = assembly.base_connection[0]
        mount = types[first].connectors[0].id if types[first].connectors else None
        if not 0 <= first < n or connector != mount:
            raise TaskFileError(f"the base must carry instance {first}'s mount connector "
                                f"({quote(mount)}); got {quote(connector)}",
                                key_path=("baseConnection", 0))
    if assembly.module_connection is None:
        return [(i, None) for i in range(n)]
    nxt: dict[int, tuple[int, int | None]] = {}
    for k, (i, ci, j, cj) in enumerate(assembly.module_connection):
        at = ("moduleConnection", k)
        if not (0 <= i < n and 0 <= j < n):
            raise TaskFileError(f"instance index out of range 0…{n - 1}", key_path=at)
        for parent, cp, child, cc in ((i, ci, j, cj), (j, cj, i, ci)):
            mount = types[child].connectors[0].id if types[child].connectors else None
            if cc == mount:
                code = next((c.code for c in types[parent].connectors if c.id == cp), -1)
                if code is None or code == -1:
                    raise TaskFileError(f"instance {parent} ({types[parent].name}) has no "
                                        f"free connector {quote(cp)}", key_path=at)
                if parent in nxt:
                    raise TaskFileError("branching assemblies are not supported (instance "
                                        f"{parent} carries two modules)", key_path=at)
                nxt[parent] = (child, code)
                break
        else:
            raise TaskFileError(f"neither {quote(ci)} nor {quote(cj)} is the mount connector of "
                                "the "
                                "other instance; acdm mounts a module by its mount "
                                "connector only", key_path=at)
    chain: list[tuple[int, int | None]] = []
    here: int | None = first
    while here is not None:
        if any(here == c for c, _ in chain):
            raise TaskFileError("the connections form a loop", key_path=("moduleConnection",))
        link = nxt.get(here)
        chain.append((here, None if link is None else link[1]))
        here = None if link is None else link[0]
    if len(chain) != n:
        raise TaskFileError(f"the connections join {len(chain)} of the {n} instances into "
                            "one chain from the base; acdm needs all", key_path=(
                                "moduleConnection",))
    return chain


def assembly_expression(assembly: Assembly, modules: ModuleSet
                        ) -> tuple[str, dict[str, str]]:
    """The acdm expression of ``assembly`` and its bindings ``{term: type name}``."""
    terms, bindings = [], {}
    for pos, (i, code) in enumerate(_chain(assembly, modules), start=1):
        t = modules.type_of(assembly.module_order[i], ("moduleOrder", i))
        letter = str(t.kind.value if hasattr(t.kind, "value") else t.kind)
        name = f"{letter}{pos}"
        bindings[name] = t.name
        if code is None:  # the last module carries the tool on its end effector, if any
            code = next((c.code for c in t.connectors if c.type == "eef"), None)
        terms.append(name if code is None else f"{name}_{code}")
    return " · ".join(terms), bindings


def build_robot(assembly: Assembly, modules: ModuleSet) -> Robot:
    """The acdm robot (serial, metres) of ``assembly``.

    Raises:
        TaskFileError: An unknown module, or an assembly acdm cannot build (see the
            module docstring), with the key path in the solution.
    """
    from acdm.algebra.parser import parse
    from acdm.description.bind import describe
    from acdm.description.types import Binding, Units
    from acdm.errors import AcdmError

    expression, bindings = assembly_expression(assembly, modules)
    try:
        description = describe("cobra-assembly", parse(expression),
                               {k: Binding(type=v) for k, v in bindings.items()},
                               modules.catalog, units=Units(length="m"))
    except AcdmError as exc:
        raise TaskFileError(f"the assembly {expression} cannot be built: {exc}",
                            key_path=("moduleOrder",)) from None
    return Robot(description)
